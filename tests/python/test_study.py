"""The study's numerical parts without LAMMPS: the tests.csv reader, the linear fit and its
standard errors, the data's own scatter, and the (pulse, G_c) inversion on a synthetic
response with the run-to-run noise LAMMPS shows."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from peri_shpb import study as S
from peri_shpb.errors import PeriShpbError


def test_table_2_loads_with_the_papers_simulated_peaks():
    tests = S.load_study_tests(S.DEFAULT_DATA)
    assert [t.rate for t in tests] == [13.48, 17.91, 24.47, 29.96, 30.45, 35.17, 45.17, 53.61]
    assert tests[0].peak_MPa == 230.85 and tests[-1].paper_peak_MPa == 503.83
    chosen = S.load_study_tests(S.DEFAULT_DATA, [53.61, 13.48])
    assert [t.rate for t in chosen] == [13.48, 53.61]
    with pytest.raises(PeriShpbError, match="no test at 20 1/s"):
        S.load_study_tests(S.DEFAULT_DATA, [20.0])


def test_linear_fit_recovers_a_line_and_its_standard_errors():
    rng = np.random.default_rng(3)
    rates = np.linspace(10, 55, 8)
    a_true, b_true, noise = 27.13, 43.80, 20.0
    slopes, fits = [], []
    for _ in range(400):
        fit = S.fit_linear(rates, a_true * rates + b_true + rng.normal(0, noise, rates.size))
        slopes.append(fit.a)
        fits.append(fit)
    # the reported standard error is the scatter of the slope over repeated experiments
    assert np.std(slopes) == pytest.approx(np.mean([f.sigma_a for f in fits]), rel=0.12)
    assert np.mean(slopes) == pytest.approx(a_true, abs=3 * np.std(slopes) / 20)
    exact = S.fit_linear(rates, 2 * rates + 1)
    assert (exact.a, exact.b) == pytest.approx((2.0, 1.0)) and exact.r_squared == pytest.approx(1)


def test_straight_line_through_table_2_misses_24_47_by_about_14_percent():
    line = S.line_through_data(S.load_study_tests(S.DEFAULT_DATA))
    errors = dict(zip([13.48, 17.91, 24.47, 29.96, 30.45, 35.17, 45.17, 53.61],
                      line["errors_percent"]))
    assert errors[24.47] == pytest.approx(14.4, abs=0.1)       # the "14%"
    assert line["fit"]["max_percent"] == pytest.approx(abs(errors[24.47]))
    assert line["leave_one_out"]["max_percent"] > line["fit"]["max_percent"]
    assert S.error_summary([0.03, -0.04])["rms_percent"] == pytest.approx(
        100 * math.sqrt((0.03 ** 2 + 0.04 ** 2) / 2))


class FakeCache:
    """Stands in for LAMMPS: rate ~ pulse (1 + small G_c term), peak ~ G_c^0.5 pulse^0.2,
    each with the multiplicative noise the simulated gauge and peak show."""

    def __init__(self, rate_scale, peak_scale, noise, seed):
        self.resolution, self.dx, self.horizon = "default", 4e-4, 1.2e-3
        self.rate_scale, self.peak_scale, self.noise = rate_scale, peak_scale, noise
        self.rng = np.random.default_rng(seed)
        self.calls = 0

    def run(self, test, stage, amplitude, gc, dumps=False):
        self.calls += 1
        e1, e2 = self.rng.normal(0, self.noise, 2)
        rate = self.rate_scale * amplitude / 6e6 * (gc / 1000) ** 0.05 * (1 + e1)
        peak = self.peak_scale * math.sqrt(gc / 1000) * (amplitude / 2e8) ** 0.2 * (1 + e2)
        return S.Run(rate=test.rate, amplitude_Pa=amplitude, gc=gc, stage=stage, directory="",
                     strain_rate_per_s=rate, peak_stress_MPa=peak, time_to_peak_s=None,
                     equilibrium_ratio_at_peak=None, particles=1, bonds=1, wall_s=0.0,
                     steps=1, failed=True)


@pytest.mark.parametrize("seed", range(6))
def test_inversion_reaches_both_targets_through_noise(seed):
    test = S.StudyTest(rate=30.0, peak_MPa=360.0, label="30")
    # a response the start guess is 40% off in peak and 25% in rate
    cache = FakeCache(rate_scale=0.8, peak_scale=300.0 / math.sqrt(1.4), noise=0.007,
                      seed=seed)
    runs = S.inversion_stage(cache, test)
    best = S.best_run(runs, test)
    d_rate, d_peak = best.errors(test)
    assert abs(d_rate) <= S.RATE_TOL and abs(d_peak) <= S.PEAK_TOL
    assert len(runs) <= S.MAX_RUNS


def test_the_inversion_starts_a_resolution_without_its_own_start_by_the_horizon():
    """A spacing (or paper) starts from the default study's G_c scaled as the horizon (the
    critical-stretch rule); a named resolution keeps its own start."""
    test = S.StudyTest(rate=13.48, peak_MPa=230.85, label="13.48")
    g_default, pulse_default = S.STARTS["default"]
    g_quick, pulse_quick = S.STARTS["quick"]
    assert S.inversion_start(test, "quick", 0.6e-3) == (pulse_quick * 13.48, g_quick)
    pulse, gc = S.inversion_start(test, "2e-4", 0.8e-3)
    assert pulse == pytest.approx(pulse_default * 13.48)
    assert gc == pytest.approx(g_default * 0.8e-3 / 1.2e-3)
    assert S.inversion_start(test, "3e-4", None)[1] == pytest.approx(g_default)


@pytest.mark.parametrize("seed", range(4))
def test_a_law_is_run_at_its_g_c_with_the_pulse_tuned_to_each_rate(seed):
    """law_stage tunes only the pulse: G_c stays the law's, the rate reaches the test's within
    RATE_TOL through the run-to-run noise, and law_predictions reports the peak against the
    measured and the paper's."""
    tests = [S.StudyTest(rate=13.48, peak_MPa=230.85, label="13.48", paper_peak_MPa=226.29),
             S.StudyTest(rate=53.61, peak_MPa=498.14, label="53.61", paper_peak_MPa=503.83)]
    cache = FakeCache(rate_scale=0.6, peak_scale=300.0, noise=0.007, seed=seed)
    law = lambda rate: 27.13 * rate + 43.80   # noqa: E731
    rows = S.law_predictions(cache, tests, law)
    for row, test in zip(rows, tests):
        assert row["gc"] == pytest.approx(law(test.rate))
        assert row["rate_converged"] and abs(row["strain_rate"] / test.rate - 1) <= S.RATE_TOL
        assert 1 < row["runs"] <= S.LAW_MAX_RUNS
        assert row["error_vs_measured"] == pytest.approx(row["peak_MPa"] / test.peak_MPa - 1)
        assert row["error_vs_paper"] == pytest.approx(row["peak_MPa"] / test.paper_peak_MPa - 1)


def test_the_nearest_run_in_rate_ignores_a_gauge_that_read_nothing():
    test = S.StudyTest(rate=30.0, peak_MPa=360.0, label="30")

    def run(rate):
        return S.Run(rate=30.0, amplitude_Pa=1e8, gc=1e3, stage="law", directory="",
                     strain_rate_per_s=rate, peak_stress_MPa=300.0, time_to_peak_s=None,
                     equilibrium_ratio_at_peak=None, particles=1, bonds=1, wall_s=0.0, steps=1,
                     failed=True)
    runs = [run(float("nan")), run(25.0), run(33.0)]
    assert S.nearest_in_rate(runs, test) is runs[2]


# ------------------------------------------------------------------ study.json is JSON


def strict_loads(text):
    """A strict JSON parser: NaN, Infinity and -Infinity are not JSON."""
    def refuse(name):
        raise ValueError(f"{name} is not JSON")
    return json.loads(text, parse_constant=refuse)


def fake_dump(path, step=100):
    """A damage dump of a disc split along y: the band |x| < 0.5 mm broken."""
    xs = np.arange(-4.75e-3, 4.8e-3, 5e-4)
    points = [(x, y) for x in xs for y in xs if x * x + y * y < 0.005 ** 2]
    rows = [f"{k + 1} {x:.6g} {y:.6g} 0.0025 {1.0 if abs(x) < 5e-4 else 0.0} "
            f"{1 if x < 0 else 2}" for k, (x, y) in enumerate(points)]
    path.write_text("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ss ss ss\n"
                    "-0.005 0.005\n-0.005 0.005\n0 0.005\nITEM: ATOMS id x y z f_PD[1] c_frag\n"
                    .format(step, len(rows)) + "\n".join(rows) + "\n")


def test_a_two_test_study_writes_strict_json(tmp_path, monkeypatch):
    """Two tests fit a line exactly: its standard errors cannot be computed. study.json
    says so with null, and a strict parser reads it (issue 17, item 10)."""
    class DumpingCache(FakeCache):
        def __init__(self, out, *args, **kwargs):
            super().__init__(rate_scale=0.8, peak_scale=300.0, noise=0.0, seed=1)
            self.out = out

        def run(self, test, stage, amplitude, gc, dumps=False):
            run = super().run(test, stage, amplitude, gc, dumps)
            run.directory = f"runs/{test.label}/{stage}-{self.calls}"
            (self.out / run.directory).mkdir(parents=True)
            fake_dump(self.out / run.directory / "damage.final.dump")
            fake_dump(self.out / run.directory / "damage.100.dump")
            return run

    monkeypatch.setattr(S, "RunCache", lambda out, *a, **k: DumpingCache(Path(out)))
    data = tmp_path / "tests.csv"
    data.write_text("strain_rate_per_s,peak_stress_MPa\n20,300\n40,400\n")
    study = S.run_study(S.StudyOptions(out=tmp_path / "out", data=data, quiet=True,
                                       figures=False, jobs=1))
    text = (tmp_path / "out" / "study.json").read_text()
    parsed = strict_loads(text)
    assert parsed["fit"]["sigma_a"] is None and parsed["fit"]["sigma_b"] is None
    assert math.isnan(study["fit"]["sigma_a"])            # what the code computed
    rates = [row["strain_rate_per_s"] for row in parsed["per_rate"]]
    gcs = [row["inverted_gc_J_m2"] for row in parsed["per_rate"]]
    assert rates == [20.0, 40.0]
    assert parsed["fit"]["a_J_m2_s"] == pytest.approx((gcs[1] - gcs[0]) / 20.0, rel=1e-9)


def test_every_json_writer_turns_what_cannot_be_computed_into_null():
    from peri_shpb import jsonio

    value = {"nan": float("nan"), "inf": np.float64("inf"), "list": [1.0, -math.inf],
             "array": np.array([0.5, np.nan]), "int": np.int64(3), "flag": np.bool_(True)}
    text = jsonio.dumps(value)
    assert strict_loads(text) == {"nan": None, "inf": None, "list": [1.0, None],
                                  "array": [0.5, None], "int": 3, "flag": True}


def test_a_law_at_fixed_pulses_is_one_run_each_at_the_pulse_given():
    """--pulses-from with --max-runs 1: the comparison of two configurations at the same pulse
    and G_c runs each test once, at that pulse, whatever rate it then reaches."""
    tests = [S.StudyTest(rate=13.48, peak_MPa=230.85, label="13.48", paper_peak_MPa=226.29)]
    cache = FakeCache(rate_scale=0.6, peak_scale=300.0, noise=0.0, seed=0)
    rows = S.law_predictions(cache, tests, lambda rate: 400.0, start_pulses={13.48: 97e6},
                             max_runs=1)
    assert cache.calls == 1 and rows[0]["runs"] == 1
    assert rows[0]["pulse_Pa"] == 97e6 and rows[0]["gc"] == 400.0
    assert not rows[0]["rate_converged"]          # 0.6 of the start's rate: not tuned
