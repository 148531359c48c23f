"""The noise of a summary table's peaks (selection.SUMMARY_NOISE, diagnose --summary-noise):
the scatter about a straight line in the rate, which presupposes the linear rate law's
shape, and the local estimate about each peak's neighbours, which assumes only a smooth
trend; and what diagnose reports of both."""

import csv
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
import peri_shpb.diagnose as diagnose_module  # noqa: E402
from peri_shpb.data import write_summary  # noqa: E402
from peri_shpb.errors import PeriShpbError  # noqa: E402
from peri_shpb.selection import (SUMMARY_NOISE, relative_scatter_about_line,  # noqa: E402
                                 relative_scatter_local)

TABLE2_RATES = np.array([13.48, 17.91, 24.47, 29.96, 30.45, 35.17, 45.17, 53.61])


def mean_variance(estimator, trend, noise, rates, draws=4000, seed=1):
    rng = np.random.default_rng(seed)
    y = trend(rates) * (1 + noise * rng.standard_normal((draws, rates.size)))
    return np.mean([estimator(rates, row) ** 2 for row in y])


def test_the_local_estimate_is_unbiased_where_the_line_is_not():
    # a peak that grows faster than linearly with the rate (the shape of a power law of
    # G_c with n > 1): curved over the table, smooth between neighbours
    trend = lambda r: 100.0 + 0.1 * r ** 2  # noqa: E731
    noise = 0.02
    local = mean_variance(relative_scatter_local, trend, noise, TABLE2_RATES)
    line = mean_variance(relative_scatter_about_line, trend, noise, TABLE2_RATES)
    assert local == pytest.approx(noise ** 2, rel=0.08)
    # the line's residuals carry the curvature: it reads the noise several times too high
    assert line > 10 * noise ** 2


def test_the_local_estimate_of_plain_noise_on_a_line_is_the_line_estimate_on_average():
    trend = lambda r: 100.0 + 5.0 * r  # noqa: E731
    local = mean_variance(relative_scatter_local, trend, 0.03, TABLE2_RATES)
    line = mean_variance(relative_scatter_about_line, trend, 0.03, TABLE2_RATES)
    assert local == pytest.approx(0.03 ** 2, rel=0.08)
    assert line == pytest.approx(0.03 ** 2, rel=0.08)


def test_an_exponential_trend_has_no_local_scatter_and_replicates_are_differences():
    x = np.array([1.0, 3.0, 4.0, 8.0, 9.5])
    assert relative_scatter_local(x, 7.0 * np.exp(0.3 * x)) == pytest.approx(0.0, abs=1e-12)
    # rows at one rate: a pair is a plain difference of ln y, three the middle one against
    # the mean of the others; nothing divides by zero
    x = np.array([1.0, 2.0, 2.0, 3.0])
    y = np.exp(np.array([0.0, 0.1, 0.3, 0.4]))
    # the first x = 2 row between x = 1 and its twin (a = 0, b = 1), the second between its
    # twin and x = 3 (a = 1, b = 0): each pseudo-residual a difference, c^2 = 1/2
    e = np.array([0.3 - 0.1, 0.1 - 0.3])
    expected = np.sqrt(np.sum(e ** 2 / 2.0) / 2)
    assert relative_scatter_local(x, y) == pytest.approx(expected)
    three = relative_scatter_local(np.array([1.0, 2.0, 2.0, 2.0, 3.0]),
                                   np.array([1.0, 1.1, 1.2, 1.3, 1.4]))
    assert np.isfinite(three) and three > 0
    assert relative_scatter_local(x[:3], y[:3]) is None


def test_table_2_reads_about_the_same_noise_either_way():
    with open(ROOT / "examples" / "brazil" / "data" / "tests.csv") as f:
        rows = list(csv.DictReader(f))
    rates = np.array([float(r["strain_rate_per_s"]) for r in rows])
    peaks = np.array([float(r["peak_stress_MPa"]) for r in rows])
    # doc/peri_shpb_diagnose.rst quotes these: 7.6% about the line, 8.0% locally
    assert relative_scatter_about_line(rates, peaks) == pytest.approx(0.0760, abs=5e-4)
    assert relative_scatter_local(rates, peaks) == pytest.approx(0.0803, abs=5e-4)


class OneFeatureSimulator:
    """Peaks on a curved trend of the rate, whatever the effects: enough for diagnose to
    estimate the noise and report it without LAMMPS."""

    def __init__(self, *args, **kwargs):
        self.made = self.reused = self.lammps_runs = 0
        self.surfaces = None
        self.surrogate_std = []
        self.pool = type("Pool", (), {"shutdown": lambda self: None})()

    def evaluate(self, tests, effects):
        self.made += len(tests)
        return np.array([np.array([20.0 * np.sqrt(t.rate)]) for t in tests], dtype=object)

    read = evaluate


@pytest.mark.parametrize("estimator", list(SUMMARY_NOISE))
def test_diagnose_uses_the_chosen_estimate_and_reports_both(estimator, tmp_path, monkeypatch):
    monkeypatch.setattr(diagnose_module, "Simulator", OneFeatureSimulator)
    rng = np.random.default_rng(5)
    peaks = 20.0 * np.sqrt(TABLE2_RATES) * (1 + 0.03 * rng.standard_normal(TABLE2_RATES.size))
    data = tmp_path / "table"
    data.mkdir()
    write_summary(data / "tests.csv", TABLE2_RATES, peaks)
    report = diagnose_module.diagnose(data, tmp_path / "out", effects=["specimen_modulus"],
                                      max_evaluations=3, quiet=True, max_causes=1,
                                      summary_noise=estimator)
    noise = report["evidence"]["noise"]["summary"]
    assert noise["estimator"] == estimator
    assert set(noise["estimates"]) == set(SUMMARY_NOISE)
    assert noise["relative_noise_of_peaks"] == pytest.approx(
        SUMMARY_NOISE[estimator](TABLE2_RATES, peaks))
    text = (tmp_path / "out" / "report.md").read_text()
    other = next(n for n in SUMMARY_NOISE if n != estimator)
    assert f"Estimated otherwise (`--summary-noise`): {other} " in text


def test_an_unknown_estimator_is_refused_before_anything_is_written(tmp_path):
    with pytest.raises(PeriShpbError, match="--summary-noise must be one of line, local"):
        diagnose_module.diagnose(tmp_path, tmp_path / "out", summary_noise="median")
    assert not (tmp_path / "out").exists()


def test_the_study_passes_its_choice_to_its_diagnosis(tmp_path, monkeypatch):
    from types import SimpleNamespace

    import peri_shpb.study as study

    seen = {}

    def fake_diagnose(data, out, **kwargs):
        seen.update(kwargs)
        raise RuntimeError("stop here")

    monkeypatch.setattr(diagnose_module, "diagnose", fake_diagnose)
    tests = [SimpleNamespace(rate=r, peak_MPa=300.0) for r in TABLE2_RATES]
    options = study.StudyOptions(out=tmp_path, diagnose="quick", summary_noise="local")
    with pytest.raises(RuntimeError, match="stop here"):
        study.diagnose_data(tmp_path, tests, options, jobs=1)
    assert seen["summary_noise"] == "local"
