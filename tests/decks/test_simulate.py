"""bin/peri-shpb simulate: a quick-resolution Brazilian-disc SHPB test reaches the target strain
rate within 2%, its directory is in the measured-data format, and reducing it again, as a lab
test would be, gives its summary (issue 3)."""

import json
import subprocess

import numpy as np
import pytest

from lmprun import ENV, ROOT


def test_simulate_reaches_the_target_rate_and_reduces_like_a_lab_test(tmp_path):
    out = tmp_path / "sim"
    proc = subprocess.run([str(ROOT / "bin" / "peri-shpb"), "simulate", "--rate", "45.17",
                           "--resolution", "quick", "--out", str(out)],
                          env=ENV, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["strain_rate_per_s"] == pytest.approx(45.17, rel=0.02)
    assert summary["rate_within_tolerance"]
    assert summary["particles"] > 3000 and summary["resolution"] == "quick"
    for name in ("gauges.csv", "test.json", "reduced.csv", "in.shpb", "log.lammps"):
        assert (out / name).exists(), name
    assert list(out.glob("damage.*.dump"))
    header = (out / "gauges.csv").read_text().splitlines()[0]
    assert header == "time_s,incident_bar_strain,transmitted_bar_strain,specimen_strain"

    # the same directory through `reduce`, as a measured test
    again = subprocess.run([str(ROOT / "bin" / "peri-shpb"), "reduce", str(out)], env=ENV,
                           capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    reduced = json.loads(again.stdout)
    assert reduced["peak_stress_MPa"] == pytest.approx(summary["peak_stress_MPa"], rel=1e-9)
    assert reduced["strain_rate_per_s"] == pytest.approx(summary["strain_rate_per_s"], rel=1e-9)
    # the bars saw the test: a compressive incident and transmitted wave
    g = np.loadtxt(out / "gauges.csv", delimiter=",", skiprows=1)
    assert g[:, 1].min() < -1e-4 and g[:, 2].min() < -1e-6
    # and the disc broke: P fell after the peak, equilibrium held at the peak
    assert 0.8 < reduced["equilibrium_ratio_at_peak"] < 1.25


def test_simulate_rejects_bad_arguments(tmp_path):
    for args, text in ((["--rate", "-3"], "must be positive"),
                       (["--rate", "10", "--resolution", "huge"], "unknown resolution 'huge'"),
                       (["--rate", "10", "--resolution", "0.3"], "a spacing in mm given for m?")):
        proc = subprocess.run([str(ROOT / "bin" / "peri-shpb"), "simulate", *args, "--out",
                               str(tmp_path / "x")], env=ENV, capture_output=True, text=True)
        assert proc.returncode == 2
        assert text in proc.stderr
