"""The arithmetic of bench/bench_diagnose_coverage.py: pulls in the search's coordinate,
the coverage fractions and the nulls' false-positive rate."""

import importlib.util
import math
from pathlib import Path

import pytest

PATH = Path(__file__).resolve().parents[2] / "bench" / "bench_diagnose_coverage.py"
spec = importlib.util.spec_from_file_location("bench_diagnose_coverage", PATH)
coverage = importlib.util.module_from_spec(spec)
spec.loader.exec_module(coverage)


def test_pull_is_in_the_search_coordinate():
    # specimen_modulus is searched on ln E: a 10% uncertainty is 0.1 in u
    entry = {"value": 400.0, "uncertainty": 40.0}
    assert coverage.pull("specimen_modulus", 350.0, entry) == pytest.approx(
        (math.log(400.0) - math.log(350.0)) / 0.1)
    # rate_gc_power is searched on n itself
    assert coverage.pull("rate_gc_power", 1.0, {"value": 1.3, "uncertainty": 0.2}) == \
        pytest.approx(1.5)
    assert coverage.pull("rate_gc_power", 1.0, {"value": 1.3, "uncertainty": None}) is None


def test_summary_counts_what_it_should():
    rows = [{"pull": p, "named": True} for p in (0.5, -0.8, 1.5, -2.5)] + \
        [{"pull": None, "named": False}]
    nulls = [{"cause": "none", "largest_scaled_drop": 3.0},
             {"cause": "bar_dispersion", "largest_scaled_drop": 14.0}]
    s = coverage.summarise(rows, nulls)
    assert s["cases"] == 5 and s["named"] == 4 and s["with_uncertainty"] == 4
    assert s["inside_1_sigma"] == 0.5 and s["inside_2_sigma"] == 0.75
    assert s["mean_pull"] == pytest.approx(-0.325)
    assert s["false_positives"] == 1 and s["false_positive_rate"] == 0.5
    assert s["null_largest_scaled_drops"] == [3.0, 14.0]
    assert s["threshold_at_5_percent"] is None           # 20 nulls needed


def test_cases_cycle_through_the_effects_and_draw_inside_their_blind_ranges():
    from peri_shpb.effects import EFFECTS
    todo = coverage.cases(12, 10, 0, list(EFFECTS))
    planted = [c for c in todo if c[1] is not None]
    assert len(planted) == 12 and len([c for c in todo if c[1] is None]) == 10
    assert {c[1] for c in planted} == set(EFFECTS)
    for _, name, value, _ in planted:
        assert any(lo <= value <= hi for lo, hi in EFFECTS[name].blind_ranges)
    assert len({c[3] for c in todo}) == len(todo)          # a seed each
    assert coverage.cases(12, 10, 0, list(EFFECTS)) == todo  # from the seed alone


@pytest.mark.parametrize("kind", ["null", "case"])
def test_an_offset_continues_the_same_sets(kind):
    """Two calls that split the nulls or the planted cases (one on each core) make the sets
    one call would: same effects, values and seeds, labelled on from the offset."""
    from peri_shpb.effects import EFFECTS

    def make(count, offset=0):
        counts = (0, count) if kind == "null" else (count, 0)
        return coverage.cases(*counts, 0, list(EFFECTS), **{f"{kind}_offset": offset})
    whole, first, second = make(10), make(5), make(5, offset=5)
    assert first + second == whole
    assert [c[0] for c in second] == [f"{kind}-{k}" for k in range(6, 11)]
    assert all((c[1] is None) == (kind == "null") for c in second)


@pytest.mark.parametrize("footing", ["bootstrap", "simulated"])
def test_a_case_is_diagnosed_with_the_footing_asked_for(tmp_path, monkeypatch, footing):
    calls = []

    def fake_run(*args):
        calls.append([str(a) for a in args])
        if args[0] == "diagnose":
            report = tmp_path / "case" / "diagnosis" / "report.json"
            report.parent.mkdir(parents=True)
            report.write_text('{"cause": "none"}')

    monkeypatch.setattr(coverage, "run", fake_run)
    report = coverage.diagnose_case(tmp_path / "case", None, None, 7, 0.01, 3, None,
                                    noise_bias=footing)
    assert report == {"cause": "none"}
    assert [c[0] for c in calls] == ["plant", "plant", "diagnose"]
    diagnose = calls[-1]
    assert diagnose[diagnose.index("--noise-bias") + 1] == footing
    # made once: a second call reads the report and runs nothing
    coverage.diagnose_case(tmp_path / "case", None, None, 7, 0.01, 3, None,
                           noise_bias=footing)
    assert len(calls) == 3


@pytest.mark.parametrize("option", ["--null-offset", "--case-offset"])
def test_a_negative_offset_is_refused_before_anything_runs(tmp_path, option, monkeypatch,
                                                           capsys):
    monkeypatch.setattr(coverage, "run", lambda *args: pytest.fail("nothing may run"))
    monkeypatch.setattr("sys.argv", [str(PATH), "--out", str(tmp_path / "out"), option, "-1"])
    with pytest.raises(SystemExit) as stop:
        coverage.main()
    assert stop.value.code == 2
    assert f"{option} must be 0 or more, not -1" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()               # bad input leaves nothing behind


def test_only_an_unknown_effect_is_refused(tmp_path):
    import subprocess
    import sys
    proc = subprocess.run([sys.executable, str(PATH), "--out", str(tmp_path / "cov"),
                           "--only", "rate_gc_linear,no_such_effect"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "unknown effect(s) no_such_effect" in proc.stderr
    assert not (tmp_path / "cov").exists()         # refused before anything is made
