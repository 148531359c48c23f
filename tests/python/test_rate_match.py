"""A simulated peak read at a summary row's strain rate (rate_match, issue 15): when tuning may
stop, the sensitivity of the peak to the rate from a model's runs, and the carried peak."""

import json
import math
import types

import numpy as np
import pytest

from peri_shpb import rate_match as rm
from peri_shpb.diagnose import MeasuredTest, SearchesLeft, Simulator


def law(s, c=100.0):
    """Runs of a model whose peak goes as c rate^s."""
    return lambda rate: rm.RatePoint(rate, c * rate ** s)


def test_the_sensitivity_is_the_slope_in_log_log():
    run = law(0.4)
    assert rm.sensitivity([run(20.0), run(25.0), run(31.0)], 25.0) == pytest.approx(0.4)


def test_runs_too_close_in_rate_measure_no_sensitivity():
    run = law(0.4)
    # 3% apart: below MIN_SPREAD (5%), where the peaks' own scatter swamps the slope
    assert rm.sensitivity([run(25.0), run(25.75)], 25.0) is None
    assert rm.sensitivity([run(25.0)], 25.0) is None


def test_implausible_runs_are_left_out():
    run = law(0.2)
    cracked = rm.RatePoint(1500.0, 80.0)        # a gauge crossed by a crack
    failed = rm.RatePoint(math.nan, math.nan)
    assert rm.sensitivity([run(20.0), cracked, failed, run(24.0)], 22.0) == pytest.approx(0.2)
    assert rm.closest([cracked, failed], 22.0) is None
    assert rm.carried([cracked, failed], 22.0) is None


def test_tuning_stops_within_the_tolerance_whatever_is_known():
    assert rm.accepted([rm.RatePoint(30.6, 300.0)], 30.0, None)        # 2% off


def test_a_wider_miss_needs_a_measured_sensitivity():
    near = rm.RatePoint(31.5, 300.0)                                   # 5% off
    assert not rm.accepted([near], 30.0, None)
    assert rm.accepted([near], 30.0, 0.3)
    # or the evaluation's own runs measuring one
    assert rm.accepted([rm.RatePoint(40.0, 330.0), near], 30.0, None)
    # never beyond RATE_ACCEPT
    assert not rm.accepted([rm.RatePoint(32.4, 300.0)], 30.0, 0.3)   # 8% off


def test_the_carried_peak_lands_on_the_model_at_the_target():
    run = law(0.9)                      # a dispersive bar: the peak nearly follows the rate
    points = [run(40.0), run(31.5)]
    got = rm.carried(points, 30.0)
    assert got.sensitivity == pytest.approx(0.9)
    assert got.source == "this evaluation's runs"
    assert got.peak == pytest.approx(run(30.0).peak)
    assert got.miss == pytest.approx(math.log(31.5 / 30.0))
    # taken as it is, the 5% miss would read the peak 4.5% high
    assert run(31.5).peak / run(30.0).peak - 1 == pytest.approx(0.045, abs=1e-3)


def test_one_run_is_carried_along_a_known_sensitivity_or_not_at_all():
    run = law(0.5)
    got = rm.carried([run(31.5)], 30.0, 0.5, "earlier")
    assert got.peak == pytest.approx(run(30.0).peak)
    assert (got.sensitivity, got.source) == (0.5, "earlier")
    raw = rm.carried([run(30.6)], 30.0)
    assert raw.peak == run(30.6).peak and raw.sensitivity is None and raw.source == "none"


def test_points_of_a_summary_json_runs_list():
    runs = [{"strain_rate_per_s": 20.0, "peak_stress_MPa": 200.0},
            {"strain_rate_per_s": None, "peak_stress_MPa": None}, {}]
    points = rm.points_of(runs)
    assert points[0] == rm.RatePoint(20.0, 200.0)
    assert all(math.isnan(p.rate) for p in points[1:])


# --------------------------------------------------------------- the simulator's memory


def row(rate=30.0):
    one = np.array([300.0])
    return MeasuredTest("row_30", "summary", rate, one, one * 0.05, one * 0.05)


def finished(sim, test, effects, runs, tmp_path):
    where = tmp_path / f"run{len(list(tmp_path.iterdir()))}"
    where.mkdir()
    best = min(runs, key=lambda r: abs(math.log(r[0] / test.rate)))
    (where / "summary.json").write_text(json.dumps({
        "pulse_amplitude_Pa": 1e8, "strain_rate_per_s": best[0],
        "runs": [{"strain_rate_per_s": r, "peak_stress_MPa": p} for r, p in runs]}))
    sim.remember_pulse(test, effects, where)


def test_a_sensitivity_is_remembered_per_row_and_model(simulator, tmp_path):
    test = row()
    finished(simulator, test, {}, [(24.0, 50.0), (30.2, 50.0 * (30.2 / 24.0) ** 0.1)],
             tmp_path)
    finished(simulator, test, {"bar_dispersion": 20.0},
             [(40.0, 400.0), (30.5, 400.0 * (30.5 / 40.0) ** 0.9)], tmp_path)
    finished(simulator, test, {"rate_gc_linear": 50.0}, [(30.3, 250.0)], tmp_path)  # one run
    s, source = simulator.known_sensitivity(test, {})
    assert s == pytest.approx(0.1) and "baseline" in source
    s, source = simulator.known_sensitivity(test, {"bar_dispersion": 25.0})
    assert s == pytest.approx(0.9) and "bar_dispersion = 20" in source
    # too far in value, another effect, two effects at once: nothing known
    assert simulator.known_sensitivity(test, {"bar_dispersion": 40.0}) == (None, "")
    assert simulator.known_sensitivity(test, {"rate_gc_linear": 50.0}) == (None, "")
    assert simulator.known_sensitivity(
        test, {"bar_dispersion": 20.0, "rate_gc_linear": 5.0}) == (None, "")
    # another row knows nothing of this one's
    assert simulator.known_sensitivity(MeasuredTest("other", "summary", 30.0, *[
        np.array([1.0])] * 3), {}) == (None, "")


# --------------------------------------------------------------- the progress estimate


def test_what_is_left_is_bounded_by_the_evaluations_not_yet_reported():
    now = [100.0]
    left = SearchesLeft(["a", "b"], 5, 8, made_before=8, clock=lambda: now[0])
    assert left.runs_left() == 80 and left.seconds_left(8) is None
    now[0] = 140.0
    left.evaluated("a", 1)
    left.evaluated("b", 1)
    # 16 test runs in 40 s; 8 evaluations of 8 tests left
    assert left.runs_left() == 64
    assert left.seconds_left(8 + 16) == pytest.approx(64 / (16 / 40.0))
    left.finished("b")                  # converged after one evaluation
    assert left.runs_left() == 32
    left.evaluated("a", 3)
    left.evaluated("a", 2)              # reports may arrive out of order
    assert left.runs_left() == 16
    assert "at most 16 test runs left" in left.describe(8 + 16)


# --------------------------------------------------------------- simulate's accept hook


@pytest.fixture
def fake_runs(monkeypatch):
    """simulate with its LAMMPS runs replaced: the rate is 0.8 / (5 MPa s) of the pulse."""
    from peri_shpb import simulate as sim
    pulses = []

    def run_once(amplitude, dx, rate, workdir, *args, **kwargs):
        workdir.mkdir(parents=True)
        pulses.append(amplitude)
        summary = {"strain_rate_per_s": 0.8 * amplitude / 5e6, "peak_stress_MPa": 300.0}
        return sim.RunResult(amplitude, workdir, summary, 1, 1, 0.0)

    monkeypatch.setattr(sim, "run_once", run_once)
    monkeypatch.setattr(sim, "write_test", lambda *args: None)
    monkeypatch.setattr(sim, "load_run", lambda *args: None)
    return sim, pulses


def test_simulate_tunes_until_accept_says_stop(fake_runs, tmp_path):
    sim, pulses = fake_runs
    seen = []

    def accept(history):
        seen.append(len(history))
        return len(history) == 3

    sim.simulate(30.0, tmp_path / "a", resolution="quick", tolerance=0.06, accept=accept)
    # the second run hits 30 1/s exactly; accept, not the tolerance, ends the tuning
    assert seen == [1, 2, 3] and len(pulses) == 3
    info = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert len(info["runs"]) == 3 and info["rate_within_tolerance"]


def test_simulate_refuses_a_closest_run_beyond_the_tolerance(fake_runs, tmp_path):
    sim, pulses = fake_runs
    with pytest.raises(sim.PeriShpbError, match="within 6%"):
        sim.simulate(30.0, tmp_path / "b", resolution="quick", tolerance=0.06,
                     accept=lambda history: True)       # stops on the 20%-low first run
    assert len(pulses) == 1


def test_a_first_evaluation_of_an_effect_runs_the_middle_row_first(tmp_path):
    """The leader's tuned pulse guides the other rows (start_amplitude's shift); once the
    effect is known, every row starts at once."""
    order = []

    class Recording(Simulator):
        def one(self, test, effects):
            order.append((test.name, len(order)))
            with self.lock:
                self.tuned.setdefault(test.name, []).append((dict(effects), 1e8, test.rate))
            return np.array([1.0])

    sim = Recording(tmp_path, "quick", 1, 1, True)      # one at a time: the order is the queue's
    rows = [MeasuredTest(f"r{k}", "summary", rate, *[np.array([1.0])] * 3)
            for k, rate in enumerate((50.0, 10.0, 30.0, 20.0, 40.0))]
    try:
        sim.evaluate(rows, {"bar_dispersion": 20.0})
        # 30 1/s, the middle of the five rates, then the rest in their order
        assert [name for name, _ in order] == ["r2", "r0", "r1", "r3", "r4"]
        assert sim.knows({"bar_dispersion": 5.0}) and not sim.knows({"specimen_modulus": 1.0})
        order.clear()
        sim.evaluate(rows, {"bar_dispersion": 30.0})
        assert [name for name, _ in order] == ["r0", "r1", "r2", "r3", "r4"]   # no leader
    finally:
        sim.pool.shutdown()


def test_a_summary_row_reads_its_peak_at_the_row_rate(monkeypatch, tmp_path):
    """Simulator.one on a summary row, simulate replaced: the runs of a model whose peak goes
    as rate^0.5 and whose rate is 0.9 / (5 MPa s) of the pulse. The tuning stops 6% short
    of the rate (its two runs measure s), features.json holds the carried peak, and a
    second call reuses it."""
    from peri_shpb import diagnose

    model = law(0.5)
    calls = []

    def fake_simulate(rate, out, amplitude=None, accept=None, tolerance=None, **kwargs):
        calls.append(amplitude)
        history, amp = [], amplitude or 5e6 * rate
        for pulse in (amp, amp * 1.12):
            got = 0.9 * pulse / 5e6
            history.append(types.SimpleNamespace(
                amplitude_Pa=pulse, summary={"strain_rate_per_s": got,
                                             "peak_stress_MPa": model(got).peak}))
            if accept(history):
                break
        out.mkdir(parents=True)
        best = history[-1]
        (out / "summary.json").write_text(json.dumps({
            "pulse_amplitude_Pa": best.amplitude_Pa, **best.summary,
            "runs": [dict(amplitude_Pa=h.amplitude_Pa, **h.summary) for h in history]}))

    monkeypatch.setattr(diagnose, "simulate", fake_simulate)
    sim = Simulator(tmp_path, "quick", 1, 1, True)
    try:
        test = row(30.0)
        first = sim.one(test, {})
        # runs at 27.0 and 30.24 1/s: the second is within 3%, and carried along s = 0.5
        assert first[0] == pytest.approx(model(30.0).peak, rel=1e-9)
        record = json.loads((sim.directory(test, {}) / "features.json").read_text())
        assert record["rate_match"]["sensitivity"] == pytest.approx(0.5)
        assert record["rate_match"]["source"] == "this evaluation's runs"
        assert record["rate_match"]["simulated_rate_per_s"] == pytest.approx(30.24)
        assert sim.lammps_runs == 2
        again = sim.one(test, {})
        assert again[0] == first[0] and sim.reused == 1 and len(calls) == 1
    finally:
        sim.pool.shutdown()


def test_the_thorough_search_takes_the_tuned_peak_as_it_is(monkeypatch, tmp_path):
    from peri_shpb import diagnose

    model = law(0.5)

    def fake_simulate(rate, out, amplitude=None, accept=None, tolerance=None, **kwargs):
        assert accept is None and tolerance == rm.RATE_TOLERANCE
        out.mkdir(parents=True)
        got = 30.6                                  # 2% off: within the tolerance
        (out / "summary.json").write_text(json.dumps({
            "pulse_amplitude_Pa": 1.5e8, "strain_rate_per_s": got,
            "peak_stress_MPa": model(got).peak,
            "runs": [{"amplitude_Pa": 1.2e8, "strain_rate_per_s": 25.0,
                      "peak_stress_MPa": model(25.0).peak},
                     {"amplitude_Pa": 1.5e8, "strain_rate_per_s": got,
                      "peak_stress_MPa": model(got).peak}]}))

    monkeypatch.setattr(diagnose, "simulate", fake_simulate)
    sim = Simulator(tmp_path, "quick", 1, 1, True, thorough=True)
    try:
        peak = sim.one(row(30.0), {})[0]
        assert peak == model(30.6).peak                 # not carried to 30 1/s
        assert sim.directory(row(30.0), {}).parts[-3].endswith("-thorough")
    finally:
        sim.pool.shutdown()


def test_the_surrogate_estimate_prices_an_evaluation_at_its_runs_so_far():
    now = [100.0]
    left = SearchesLeft(["a", "b"], 5, 8, made_before=6, clock=lambda: now[0],
                        per_evaluation=True)
    assert left.describe(6) == ""
    now[0] = 160.0
    left.evaluated("a", 1)
    left.evaluated("b", 1)
    # 12 runs in 60 s over 2 evaluations: 6 runs each; 8 evaluations left, 48 runs, 240 s
    text = left.describe(6 + 12)
    assert "at most 8 evaluations left, 6.0 LAMMPS runs each so far: about 4 min" in text

