"""Where an evaluation of a summary row starts its pulse tuning (diagnose.Simulator): from the
pulses already tuned for that row, so that most evaluations need one LAMMPS run (issue 15)."""

import json
import math

import numpy as np
import pytest

from peri_shpb.diagnose import MeasuredTest, Simulator


def row(rate=30.0):
    one = np.array([300.0])
    return MeasuredTest("row_30", "summary", rate, one, one * 0.05, one * 0.05)


def tuned(sim, test, effects, amplitude, rate_reached, tmp_path):
    """What a finished evaluation leaves behind: its summary.json, read by remember_pulse."""
    where = tmp_path / f"run{len(list(tmp_path.iterdir()))}"
    where.mkdir()
    (where / "summary.json").write_text(json.dumps(
        {"pulse_amplitude_Pa": amplitude, "strain_rate_per_s": rate_reached}))
    sim.remember_pulse(test, effects, where)


def test_nothing_tuned_yet_leaves_the_start_to_simulate(simulator):
    assert simulator.start_amplitude(row(), {}) is None


def test_the_baseline_pulse_scaled_to_the_target_rate(simulator, tmp_path):
    test = row()
    tuned(simulator, test, {}, 150e6, 29.4, tmp_path)
    # the rate is nearly proportional to the pulse: 29.4 -> 30 asks for 2% more
    assert simulator.start_amplitude(test, {"rate_gc_linear": 5.0}) == pytest.approx(
        150e6 * 30.0 / 29.4)
    # two effects at once: the baseline's pulse
    assert simulator.start_amplitude(test, {"rate_gc_linear": 5.0, "bar_dispersion": 19}) \
        == pytest.approx(150e6 * 30.0 / 29.4)


def test_interpolated_in_log_value_between_the_nearest_of_the_same_effect(simulator, tmp_path):
    test = row()
    tuned(simulator, test, {}, 150e6, 30.0, tmp_path)
    tuned(simulator, test, {"rate_gc_linear": 10.0}, 160e6, 30.0, tmp_path)
    tuned(simulator, test, {"rate_gc_linear": 100.0}, 200e6, 30.0, tmp_path)
    tuned(simulator, test, {"specimen_modulus": 400.0}, 90e6, 30.0, tmp_path)
    # one evaluation of the effect: its pulse, not the other effect's or the baseline's
    assert simulator.start_amplitude(test, {"specimen_modulus": 420.0}) == pytest.approx(90e6)
    # between 10 and 100, halfway in ln: the geometric mean of the two pulses
    got = simulator.start_amplitude(test, {"rate_gc_linear": math.sqrt(1000.0)})
    assert got == pytest.approx(math.sqrt(160e6 * 200e6))
    # extrapolation goes no further than one spread past the nearest point
    far = simulator.start_amplitude(test, {"rate_gc_linear": 1e6})
    assert far == pytest.approx(math.exp(math.log(160e6) + 2 * math.log(200e6 / 160e6)))


def test_an_unreadable_summary_is_ignored(simulator, tmp_path):
    test = row()
    where = tmp_path / "broken"
    where.mkdir()
    (where / "summary.json").write_text(json.dumps({"pulse_amplitude_Pa": None}))
    simulator.remember_pulse(test, {}, where)
    simulator.remember_pulse(test, {}, tmp_path / "missing")
    assert simulator.start_amplitude(test, {}) is None


def test_a_first_evaluation_follows_the_shift_of_the_rows_already_done(simulator, tmp_path):
    """No evaluation of this effect for this row yet: its baseline pulse, moved by the
    median shift (in ln) that the other rows' pulses made from their baselines."""
    slow, fast, other = row(13.48), row(53.61), row(30.0)
    fast = MeasuredTest("row_53", "summary", 53.61, fast.values, fast.noise, fast.sigma)
    slow = MeasuredTest("row_13", "summary", 13.48, slow.values, slow.noise, slow.sigma)
    for test, base in ((slow, 80e6), (fast, 340e6), (other, 180e6)):
        tuned(simulator, test, {}, base, test.rate, tmp_path)
    tuned(simulator, slow, {"rate_gc_linear": 100.0}, 1.2 * 80e6, 13.48, tmp_path)
    tuned(simulator, fast, {"rate_gc_linear": 100.0}, 1.4 * 340e6, 53.61, tmp_path)
    got = simulator.start_amplitude(other, {"rate_gc_linear": 100.0})
    assert got == pytest.approx(180e6 * math.exp(np.median([math.log(1.2), math.log(1.4)])))
    # its own evaluation, once there, wins over the other rows'
    tuned(simulator, other, {"rate_gc_linear": 100.0}, 190e6, 30.0, tmp_path)
    assert simulator.start_amplitude(other, {"rate_gc_linear": 100.0}) == pytest.approx(190e6)


def test_a_baseline_starts_from_a_power_law_through_the_rows_done(simulator, tmp_path):
    a, b = row(10.0), MeasuredTest("row_40", "summary", 40.0, *(row().values,) * 3)
    tuned(simulator, a, {}, 100e6, 10.0, tmp_path)       # 10 MPa per 1/s
    tuned(simulator, b, {}, 480e6, 40.0, tmp_path)       # 12 MPa per 1/s
    new = MeasuredTest("row_20", "summary", 20.0, *(row().values,) * 3)
    # ln(pulse) linear in ln(rate) through (10, 100 MPa) and (40, 480 MPa)
    slope = math.log(4.8) / math.log(4.0)
    assert simulator.start_amplitude(new, {}) == pytest.approx(100e6 * 2.0 ** slope)
    # one row only: in proportion to the rate
    alone = Simulator(tmp_path / "alone", "quick", 1, 1, True)
    tuned(alone, a, {}, 100e6, 10.0, tmp_path)
    assert alone.start_amplitude(new, {}) == pytest.approx(200e6)
    alone.pool.shutdown()
    # an effect on a row without its baseline: nothing to shift, simulate's own start
    assert simulator.start_amplitude(new, {"rate_gc_linear": 3.0}) is None
