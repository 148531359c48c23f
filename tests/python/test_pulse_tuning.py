"""simulate's pulse tuning (next_amplitude): a secant on ln(rate) against ln(pulse), limited to
a factor of two per run and deaf to absurd rates, which a specimen gauge crossed by a crack
reads (a diagnosis once sent the pulse from 549 to 8.8 MPa after a reading of 1 536 1/s)."""

import math
from pathlib import Path

import pytest

from peri_shpb.simulate import STEP_LIMIT, RunResult, next_amplitude


def run(amplitude, rate):
    return RunResult(amplitude, Path("."), {"strain_rate_per_s": rate}, 0, 0, 0.0)


def test_the_first_step_is_proportional():
    assert next_amplitude([run(100e6, 20.0)], 24.0) == pytest.approx(120e6)


def test_a_secant_through_two_plausible_runs():
    # rate = c amp^2: the secant finds the exponent and lands on the target
    history = [run(100e6, 10.0), run(120e6, 14.4)]
    assert next_amplitude(history, 16.9) == pytest.approx(130e6, rel=1e-9)


def test_an_absurd_rate_moves_the_pulse_by_the_step_limit_only():
    # the case of the diagnosis: 549 MPa read 1 535.7 1/s against a target of 24.47
    got = next_amplitude([run(549.2e6, 1535.66)], 24.47)
    assert got == pytest.approx(549.2e6 / STEP_LIMIT)
    # and it does not set the secant's slope for the next step either
    history = [run(549.2e6, 1535.66), run(274.6e6, 14.99)]
    assert next_amplitude(history, 24.47) == pytest.approx(274.6e6 * 24.47 / 14.99)


@pytest.mark.parametrize("rate", [0.0, -3.0, math.nan, math.inf])
def test_no_rate_doubles_the_pulse(rate):
    assert next_amplitude([run(50e6, rate)], 20.0) == pytest.approx(50e6 * STEP_LIMIT)


def test_every_step_stays_within_the_limit():
    for rate in (1e-3, 0.5, 3.0, 20.0, 2e3):
        for prev in (None, 5.0, 40.0):
            history = ([run(90e6, prev)] if prev else []) + [run(100e6, rate)]
            factor = next_amplitude(history, 20.0) / 100e6
            assert 1 / STEP_LIMIT - 1e-12 <= factor <= STEP_LIMIT + 1e-12, (rate, prev)
