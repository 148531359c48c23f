"""bin/peri-shpb simulate --incident: a measured test driven by its own incident wave. The
'measured' test is a simulation with 1% noise on every gauge, written as a lab writes it
(gauges.csv + test.json only); run again from its incident wave with the same model, the
waves and the peak come back within the noise and the run-to-run scatter."""

import json
import subprocess
import sys

import numpy as np
import pytest

from lmprun import ENV, ROOT

sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.data import load_test, write_test  # noqa: E402
from peri_shpb.features import features  # noqa: E402
from peri_shpb.reduce import reduce_test  # noqa: E402
from peri_shpb.simulate import RESOLUTIONS, run_once  # noqa: E402


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    run_dir = tmp_path_factory.mktemp("truth")
    run_once(300e6, RESOLUTIONS["quick"], 30.0, run_dir, 1, 100e-6, 30e-6, "ZrB2-SiC-static",
             True)
    test = load_test(run_dir)
    truth = reduce_test(test)
    rng = np.random.default_rng(11)
    for name in ("incident_bar_strain", "transmitted_bar_strain", "specimen_strain"):
        signal = getattr(test, name)
        setattr(test, name, signal + rng.normal(0, 0.01 * np.max(np.abs(signal)), signal.size))
    lab = tmp_path_factory.mktemp("lab")
    write_test(lab, test)
    return lab, truth


def test_a_measured_test_is_reproduced_from_its_incident_wave(measured, tmp_path):
    measured, truth = measured
    out = tmp_path / "sim"
    proc = subprocess.run([str(ROOT / "bin" / "peri-shpb"), "simulate", "--incident",
                           str(measured), "--resolution", "quick", "--out", str(out)],
                          env=ENV, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    comparison = json.loads((out / "comparison.json").read_text())
    assert comparison["material"] == "ZrB2-SiC-static"
    # against the noise-free truth: the peak of a noisy record is biased up by its noise
    # (1% of the incident wave is a large share of this weak disc's load)
    s = comparison["simulated"]
    assert s["peak_stress_MPa"] == pytest.approx(truth.peak_stress_MPa, rel=0.04)
    assert s["strain_rate_per_s"] == pytest.approx(truth.strain_rate_per_s, rel=0.05)
    assert comparison["measured"]["peak_stress_MPa"] > truth.peak_stress_MPa
    # the disc's apparent modulus and loading rate come back as the model made them
    sim_f, true_f = comparison["features"]["simulated"], features(truth)
    for key in ("stress_strain_slope_GPa", "loading_rate_MPa_per_us"):
        assert sim_f[key] == pytest.approx(true_f[key], rel=0.05), key
    residuals = comparison["residuals"]
    assert residuals["incident_rms_rel"] < 0.02          # the pulse is the measured wave
    assert residuals["reflected_rms_rel"] < 0.03
    assert residuals["transmitted_rms_rel"] < 0.03
    pulse = np.loadtxt(out / "run" / "pulse.txt")
    assert pulse[:, 1].max() == pytest.approx(300e6, rel=0.05)   # -E eps of the incident wave
    assert (out / "gauges.csv").exists() and (out / "reduced.csv").exists()


def test_a_planted_effect_shows_in_the_residuals(measured, tmp_path):
    """The same measured test against a model with a compliant contact: the splitting stress
    no longer matches, by far more than it misses with the model that made the data."""
    measured, _ = measured
    residual = {}
    for name, extra in (("same", []), ("soft", ["--effect", "contact_compliance=2"])):
        out = tmp_path / name
        proc = subprocess.run([str(ROOT / "bin" / "peri-shpb"), "simulate", "--incident",
                               str(measured), "--resolution", "quick", "--out", str(out),
                               *extra], env=ENV, capture_output=True, text=True, timeout=600)
        assert proc.returncode == 0, proc.stderr[-2000:]
        residual[name] = json.loads((out / "comparison.json").read_text())["residuals"]
    assert residual["soft"]["stress_rms_rel"] > 2 * residual["same"]["stress_rms_rel"]
    assert residual["soft"]["reflected_rms_rel"] > residual["same"]["reflected_rms_rel"]


def test_a_test_on_other_bars_is_refused(measured, tmp_path):
    measured, _ = measured
    setup = json.loads((measured / "test.json").read_text())
    other = tmp_path / "other"
    other.mkdir()
    (other / "gauges.csv").write_text((measured / "gauges.csv").read_text())
    setup["bar_diameter_m"] = 0.025
    (other / "test.json").write_text(json.dumps(setup))
    proc = subprocess.run([str(ROOT / "bin" / "peri-shpb"), "simulate", "--incident",
                           str(other), "--out", str(tmp_path / "x")], env=ENV,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert "bar_diameter_m is 0.025" in proc.stderr
