"""diagnose's start values (issue 16): every candidate effect has its own rule, and an effect
without one is an error instead of the bar diameter it used to fall back to."""

import numpy as np
import pytest

from peri_shpb.diagnose import CANDIDATES, MeasuredTest, safe_start, start_value
from peri_shpb.effects.bar_dispersion import DECK_BAR_DIAMETER_MM
from peri_shpb.errors import PeriShpbError


def rows():
    """Two summary rows whose measured peaks are 6 and 8 times the baseline's."""
    tests = [MeasuredTest(f"summary_{k}", "summary", rate, np.array([peak]),
                          np.array([0.05 * peak]), np.array([0.05 * peak]))
             for k, (rate, peak) in enumerate([(13.48, 230.0), (53.61, 480.0)])]
    baseline = np.array([[230.0 / 6], [480.0 / 8]])
    return tests, baseline


@pytest.mark.parametrize("name", sorted(CANDIDATES))
def test_every_candidate_starts_inside_its_bounds(name):
    tests, baseline = rows()
    value = safe_start(CANDIDATES[name], start_value(name, tests, baseline))
    lo, hi = CANDIDATES[name].bounds
    assert lo <= value <= hi


def test_the_rate_law_starts_from_the_g_c_the_peaks_call_for():
    # peak ~ sqrt(G_c): 36 and 64 times the baseline G_c, a = (G_c - G_0) / rate
    tests, baseline = rows()
    a = start_value("rate_gc_linear", tests, baseline)
    expected = np.exp(np.mean(np.log([35 * 43.80 / 13.48, 63 * 43.80 / 53.61])))
    assert a == pytest.approx(expected, rel=1e-9)


def test_dispersion_starts_from_the_decks_bar():
    tests, baseline = rows()
    assert start_value("bar_dispersion", tests, baseline) == DECK_BAR_DIAMETER_MM == 19.0


def test_an_effect_without_a_start_rule_is_an_error():
    tests, baseline = rows()
    with pytest.raises(PeriShpbError, match="no start rule for effect 'interface_friction'"):
        start_value("interface_friction", tests, baseline)
