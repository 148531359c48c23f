"""bench/bench_study_surface.py on a made-up study directory: surrogate runs of the G_c family
on a known surface and study runs 10% above it (a pulse that cut the diagnosis's peaks short)
or on it; the bench must report the offset, and no offset where there is none."""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("sklearn")
ROOT = Path(__file__).resolve().parents[2]


def peak(rate, gc):
    return 20.0 * gc ** 0.39 * rate ** 0.05


def write(path: Path, record: dict):
    path.mkdir(parents=True)
    (path / "result.json").write_text(json.dumps(record))


def study_dir(tmp_path: Path, study_offset: float) -> Path:
    rng = np.random.default_rng(5)
    study = tmp_path / "study"
    for k, (rate, gc) in enumerate((r, g) for r in (13.48, 30.45, 53.61)
                                   for g in np.geomspace(800, 6000, 6)):
        reached = rate * (1 + 0.02 * rng.standard_normal())
        write(study / "diagnosis" / "runs" / "quick" / "surrogate-pulse200us" / "gc" / f"r{k}",
              {"z": math.log(gc), "pulse_amplitude_Pa": 5e6 * rate,
               "target_strain_rate_per_s": rate, "strain_rate_per_s": reached,
               "peak_stress_MPa": peak(reached, gc)})
    for k, (rate, gc) in enumerate([(13.48, 1100.0), (30.45, 2500.0), (53.61, 4200.0)]):
        write(study / "runs" / "quick" / f"{rate:g}" / f"inversion-{k}",
              {"rate": rate, "stage": "inversion", "gc": gc, "strain_rate_per_s": rate,
               "peak_stress_MPa": peak(rate, gc) * math.exp(study_offset)})
    return study


@pytest.mark.parametrize("offset", [0.0, 0.1])
def test_the_bench_reads_the_offset_of_the_study_from_the_surface(tmp_path, offset):
    out = subprocess.run([sys.executable, str(ROOT / "bench" / "bench_study_surface.py"),
                          str(study_dir(tmp_path, offset))], capture_output=True, text=True,
                         check=True).stdout
    assert "18 surrogate runs of the G_c family; 3 study runs" in out
    mean = float(re.search(r"ln\(peak\) mean ([-+0-9.]+)", out).group(1))
    assert mean == pytest.approx(offset, abs=0.02), out


def test_a_study_without_a_surrogate_diagnosis_is_refused(tmp_path):
    (tmp_path / "study").mkdir()
    proc = subprocess.run([sys.executable, str(ROOT / "bench" / "bench_study_surface.py"),
                           str(tmp_path / "study")], capture_output=True, text=True)
    assert proc.returncode == 2
    assert "run the study with --diagnose quick --surrogate first" in proc.stderr
