"""bin/peri-shpb compare: a test set of two 'measured' tests (simulations with a planted
contact compliance, and without, 0.2% gauge noise, only what a lab writes) and a one-row
tests.csv, against the baseline model. The test made by the baseline model comes back
within its noise; the planted one shows the discrepancy a compliant contact leaves: a
slower loading rate, not a different apparent modulus."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from lmprun import ENV, ROOT

sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.data import load_test, write_summary, write_test  # noqa: E402
from peri_shpb.reduce import reduce_test  # noqa: E402
from peri_shpb.simulate import RESOLUTIONS, parse_effects, run_once  # noqa: E402


def lab_test(workdir, destination, *effects, seed=0):
    # 120 MPa: the weak disc (G_c = 43.80) loads slowly enough for its loading branch to hold
    # the samples its apparent modulus needs (at 300 MPa with the Hertz contact it read 64%
    # off from a noisy copy of itself)
    run_once(120e6, RESOLUTIONS["quick"], 30.0, workdir, 1, 100e-6, 30e-6, "ZrB2-SiC-static",
             True, parse_effects(effects))
    test = load_test(workdir)
    # 0.2% of each signal: P1 = AE (eps_i + eps_r) nearly cancels for this weak disc, so 1% of
    # the incident wave would be a quarter of its load and its peak a noise spike
    # The specimen gauge reads the crack opening after the split, far above what it reads
    # while the disc loads: its noise is 1% of its reading at the peak stress.
    truth = reduce_test(test)
    at_peak = abs(np.interp(truth.peak_time_s, test.time_s, test.specimen_strain))
    rng = np.random.default_rng(seed)
    for name in ("incident_bar_strain", "transmitted_bar_strain", "specimen_strain"):
        signal = getattr(test, name)
        level = 0.01 * at_peak if name == "specimen_strain" else 0.002 * np.max(np.abs(signal))
        setattr(test, name, signal + rng.normal(0, level, signal.size))
    test.setup = dataclasses.replace(test.setup, strain_rate_per_s=None)  # known from reduction
    write_test(destination, test)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    root = tmp_path_factory.mktemp("compare")
    data = root / "data"
    lab_test(root / "truth_a", data / "a_baseline", seed=1)
    lab_test(root / "truth_b", data / "b_compliant", "contact_compliance=2", seed=2)
    write_summary(data / "tests.csv", [30.0], [361.34])
    out = root / "out"
    proc = subprocess.run([str(ROOT / "bin" / "peri-shpb"), "compare", str(data), "--out",
                           str(out)], env=ENV, capture_output=True, text=True, timeout=1200)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return out, json.loads((out / "compare.json").read_text())


def test_every_test_is_compared_and_drawn(report):
    out, rep = report
    assert [r["test"] for r in rep["tests"]] == ["a_baseline", "b_compliant", "summary_1"]
    assert rep["baseline"]["gc_J_m2"] == 43.80
    for name in ("a_baseline.png", "b_compliant.png", "peaks.png"):
        assert (out / "figures" / name).stat().st_size > 10000
    text = (out / "compare.md").read_text()
    assert "| a_baseline |" in text and "| summary_1 |" in text


def test_the_baseline_test_comes_back_and_the_planted_one_does_not(report):
    _, rep = report
    rows = {r["test"]: r for r in rep["tests"]}
    same, planted = rows["a_baseline"], rows["b_compliant"]
    assert abs(same["differences"]["loading_rate_MPa_per_us"]) < 0.05
    # a weak disc has few loading samples: its apparent modulus is good to a few percent
    assert abs(same["differences"]["stress_strain_slope_GPa"]) < 0.1
    # the baseline's Hertz contact alone loads the disc faster than with the interface
    assert planted["differences"]["loading_rate_MPa_per_us"] > 0.3
    # the disc itself is the same: its apparent modulus is not what is wrong
    assert abs(planted["differences"]["stress_strain_slope_GPa"]) < 0.1
    assert planted["residuals"]["reflected_rms_rel"] > 2 * same["residuals"]["reflected_rms_rel"]


def test_a_summary_row_compares_the_peak_at_its_rate(report):
    _, rep = report
    row = {r["test"]: r for r in rep["tests"]}["summary_1"]
    assert row["simulated"]["strain_rate_per_s"] == pytest.approx(30.0, rel=0.02)
    # the rate-independent baseline splits the disc far below the measured 361 MPa
    assert row["differences"]["peak_stress_MPa"] < -0.5
    assert rep["summary"]["peak_stress_MPa"]["tests"] == 3
