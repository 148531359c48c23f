"""A long record (issue 17, item 13): diagnose's pre-processing shows progress, reads
gauges.csv in memory proportional to its samples, and reduces its noisy copies over the part
of the record the reduction reads, with the features and noise of the whole record."""

import os
import subprocess
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from peri_shpb import diagnose as D
from peri_shpb.data import load_test
from peri_shpb.synthetic import SyntheticSpec, write_synthetic_test

LAUNCHER = Path(__file__).resolve().parents[2] / "bin" / "peri-shpb"
# 100 MS/s for 2 ms: 200 001 samples, of which the first passage is about a quarter
LONG = dict(sample_interval_s=1e-8, record_duration_s=2e-3, noise_std=2e-6)


@pytest.fixture(scope="module")
def long_test(tmp_path_factory):
    directory = tmp_path_factory.mktemp("long") / "t1"
    write_synthetic_test(directory, SyntheticSpec(**LONG))
    return directory


def test_gauges_csv_is_read_in_memory_proportional_to_its_samples(long_test):
    tracemalloc.start()
    try:
        test = load_test(long_test)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    arrays = 4 * 8 * test.time_s.size                # the four float64 columns
    assert test.time_s.size == 200_001
    # numpy's reader holds the table once more while it splits it into columns; the reader
    # of Python strings it replaces held about 30 times the arrays
    assert peak < 2.5 * arrays, peak / arrays


def test_noisy_copies_are_reduced_over_the_part_the_reduction_reads(long_test, monkeypatch):
    test = load_test(long_test)
    seen, lines = [], []
    reduce = D.reduce_smoothed

    def recording(t):
        seen.append(t.time_s.size)
        return reduce(t)

    monkeypatch.setattr(D, "reduce_smoothed", recording)
    cut = D.measure_waveform_test(test, seed=3, say=lines.append)
    full_size = test.time_s.size
    assert seen[0] == full_size                          # the test itself
    window = seen[1]                                     # the cut, checked once
    assert window < 0.4 * full_size
    assert seen[2:] == [window] * D.BOOTSTRAP            # every noisy copy on the cut
    assert lines == [f"  t1: {full_size} samples; noise from {D.BOOTSTRAP} noisy copies of "
                     f"the {window} the reduction reads", "  t1: noisy copy 8/24",
                     "  t1: noisy copy 16/24"]

    # the same features and noise as the copies of the whole record
    monkeypatch.setattr(D, "cropped", lambda t, end: t)
    whole = D.measure_waveform_test(test, seed=3)
    assert np.allclose(cut.values, whole.values, rtol=1e-9, equal_nan=True)
    assert np.allclose(cut.noise, whole.noise, rtol=1e-6, equal_nan=True)
    assert np.allclose(cut.sigma, whole.sigma, rtol=1e-6, equal_nan=True)


def test_diagnose_shows_progress_before_its_first_run(long_test, tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    for name in ("a", "b"):
        (data / name).symlink_to(long_test)
    env = dict(os.environ, PERI_SHPB_LMP="/bin/false")      # the first run fails at once
    proc = subprocess.run([str(LAUNCHER), "diagnose", str(data), "--out", str(tmp_path / "o")],
                          env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 2
    lines = proc.stdout.splitlines()
    megabytes = sum(f.stat().st_size for f in long_test.iterdir()) / 1e6
    assert any(l.endswith(f"reading test 1/2, a ({megabytes:.0f} MB)") for l in lines), lines
    assert any(l.endswith("reading test 2/2, b ({:.0f} MB)".format(megabytes)) for l in lines)
    assert any("noisy copy 16/24" in l for l in lines)
    assert proc.stderr.strip().startswith("peri-shpb: error: LAMMPS failed in")
