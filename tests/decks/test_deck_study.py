"""bin/peri-shpb study at the quick resolution on three of the paper's rates (issue 5): every
stage writes its outputs, the inversion hits every measured peak within 1% (and the strain
rate within its tolerance), the fit and the error tables agree with the per-rate numbers,
the fracture measures see the split the paper sees, and a second call resumes from the
finished runs instead of redoing them."""

import json
import math
import re
import struct
import subprocess

import pytest

from lmprun import ENV, ROOT

RATES = (13.48, 24.47, 53.61)
STUDY = [str(ROOT / "bin" / "peri-shpb"), "study", "--resolution", "quick",
         "--rates", ",".join(f"{r:g}" for r in RATES)]


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    proc = subprocess.run(STUDY + ["--out", str(out)], env=ENV, capture_output=True, text=True,
                          timeout=1500)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return out, proc.stdout


def load(out):
    return json.loads((out / "study.json").read_text())


def test_every_stage_reports_progress_and_timing(study_dir):
    out, stdout = study_dir
    for stage in ("== inversion", "== baseline", "== fit", "== fitted law and leave-one-out",
                  "== fracture measures and figures", "study done"):
        assert stage in stdout, stage
    timings = load(out)["timings_s"]
    assert set(timings) >= {"inversion", "baseline", "fit", "fitted law and leave-one-out"}
    assert all(v >= 0 for v in timings.values())


def test_inversion_hits_every_measured_peak_within_one_percent(study_dir):
    out, _ = study_dir
    study = load(out)
    assert [r["strain_rate_per_s"] for r in study["per_rate"]] == list(RATES)
    for row in study["per_rate"]:
        assert row["inversion_within_tolerance"], row
        assert row["inverted_peak_MPa"] == pytest.approx(row["measured_peak_MPa"], rel=0.01)
        assert row["inverted_strain_rate_per_s"] == pytest.approx(row["strain_rate_per_s"],
                                                                  rel=study["tolerances"]
                                                                  ["strain_rate"])
        # the baseline is far weaker than the test: the rate effect needs a tougher disc
        assert row["baseline_peak_MPa"] < 0.5 * row["measured_peak_MPa"]
        assert row["inverted_gc_J_m2"] > 10 * 43.80


def test_fit_and_error_tables_follow_from_the_per_rate_numbers(study_dir):
    out, _ = study_dir
    study = load(out)
    rows = study["per_rate"]
    rates = [r["strain_rate_per_s"] for r in rows]
    gcs = [r["inverted_gc_J_m2"] for r in rows]
    n = len(rates)
    mr, mg = sum(rates) / n, sum(gcs) / n
    slope = sum((r - mr) * (g - mg) for r, g in zip(rates, gcs)) / sum((r - mr) ** 2 for r in rates)
    assert study["fit"]["a_J_m2_s"] == pytest.approx(slope, rel=1e-9)
    assert study["fit"]["b_J_m2"] == pytest.approx(mg - slope * mr, rel=1e-9, abs=1e-6)
    assert math.isfinite(study["fit"]["sigma_a"]) and study["fit"]["sigma_a"] > 0
    for row in rows:
        assert row["fitted_gc_J_m2"] == pytest.approx(
            max(study["fit"]["a_J_m2_s"] * row["strain_rate_per_s"] + study["fit"]["b_J_m2"],
                1.0), rel=1e-5)
        assert row["loo_gc_J_m2"] is not None and row["loo_peak_MPa"] > 0
    fitted = [abs(r["fitted_peak_MPa"] / r["measured_peak_MPa"] - 1) for r in rows]
    assert study["errors"]["fitted_law"]["max_percent"] == pytest.approx(100 * max(fitted))
    paper = [abs(r["paper_simulated_peak_MPa"] / r["measured_peak_MPa"] - 1) for r in rows]
    assert study["errors"]["paper_table_2"]["max_percent"] == pytest.approx(100 * max(paper))


def png_size(path):
    header = path.read_bytes()[:24]
    assert header[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", header[16:24])


def test_report_holds_every_table_and_figure(study_dir):
    out, _ = study_dir
    report = (out / "report.md").read_text()
    for heading in ("## 1. Baseline", "## 2. Per-test inversion", "## 3. Fit",
                    "## 4. Re-simulation", "## 5. Figures", "## 6. Fracture measures",
                    "## 7. Time taken"):
        assert heading in report, heading
    figures = load(out)["figures"]
    assert set(figures) == {"peaks", "gdc", "stress_time", "waves", "strain", "damage_low",
                            "damage_high", "crack_growth"}
    for name in figures.values():
        assert f"]({name})" in report
        width, height = png_size(out / name)
        assert width >= 500 and height >= 300


def test_fracture_measures_see_a_split_along_the_loading_direction(study_dir):
    out, _ = study_dir
    for row in load(out)["per_rate"]:
        frac = row["fracture"]
        assert frac["large_fragments"] >= 1 and frac["fragments"] >= frac["large_fragments"]
        assert 0.01 < frac["damaged_fraction"] < 0.6
        assert frac["crack_angle_deg"] < 15.0
        assert frac["damage_onset_at"] == "contact ends"


def test_a_second_call_resumes_from_the_finished_runs(study_dir):
    out, _ = study_dir
    runs_before = sorted(p.name for p in out.glob("runs/*/*/*"))
    proc = subprocess.run(STUDY + ["--out", str(out)], env=ENV, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert sorted(p.name for p in out.glob("runs/*/*/*")) == runs_before
    last = [l for l in proc.stdout.splitlines() if "runs," in l][-1]
    done, reused = [int(w) for w in
                    re.search(r"(\d+) runs, (\d+) reused", last).groups()]
    assert done == reused >= len(runs_before)      # every run of the call was reused


def test_bad_rates_give_a_clear_error(tmp_path):
    proc = subprocess.run(STUDY[:4] + ["--rates", "99.9", "--out", str(tmp_path)], env=ENV,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert "no test at 99.9 1/s" in proc.stderr
    proc = subprocess.run(STUDY[:4] + ["--rates", "fast", "--out", str(tmp_path)], env=ENV,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "not a list of strain rates" in proc.stderr
