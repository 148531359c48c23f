"""plant's rate for a rate_gc law (planting.law_rate_fixed_point): the rate the law is
evaluated at must be the one the planted record shows, since diagnose, as a lab, evaluates
the law there; three passes of plain substitution stopped 2.2% short of it."""

import pytest

from peri_shpb.planting import LAW_RATE_TOLERANCE, law_rate_fixed_point


def replayed_run(law_rate):
    """A run's measured rate against its law's rate, close to a replay of plant at 250 MPa:
    fixed point 48.7 1/s, contracting by about 0.42 a pass."""
    return 48.7 + 0.42 * (law_rate - 48.7) + 0.002 * (law_rate - 48.7) ** 2


def test_the_law_rate_reaches_the_measured_rate_in_few_runs():
    runs = []

    def measure(law):
        runs.append(law)
        return f"run {len(runs)}", replayed_run(law)

    result, law, measured, made = law_rate_fixed_point(measure, 30.0)
    assert abs(measured / law - 1) < LAW_RATE_TOLERANCE
    assert law == pytest.approx(48.7, rel=LAW_RATE_TOLERANCE)
    assert result == f"run {made}" and made == len(runs) <= 4
    # plain substitution from the same start is still 0.9% off after four runs
    law = 30.0
    for _ in range(4):
        law_next = replayed_run(law)
        law, gap = law_next, abs(replayed_run(law_next) / law_next - 1)
    assert gap > 0.005


def test_out_of_passes_it_returns_the_last_run_as_it_ran():
    def measure(law):
        return law, law * 1.1 + 1.0          # no fixed point near: never agrees

    result, law, measured, made = law_rate_fixed_point(measure, 30.0, passes=3)
    assert made == 3 and result == law and measured == pytest.approx(law * 1.1 + 1.0)


def test_a_run_that_already_agrees_is_the_only_run():
    calls = []

    def measure(law):
        calls.append(law)
        return "once", law * (1 + LAW_RATE_TOLERANCE / 2)

    assert law_rate_fixed_point(measure, 30.0)[0] == "once" and calls == [30.0]
