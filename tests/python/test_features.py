"""Features of python/peri_shpb/features.py on analytic synthetic tests, whose load rises as
a quarter sine and whose centre strain grows linearly: every feature has a value computed
here independently from those closed forms."""

import math

import numpy as np
import pytest

from peri_shpb.data import load_test
from peri_shpb.features import FEATURES, features
from peri_shpb.reduce import reduce_test


def expected_loading_slopes(peak_MPa, time_to_peak_s, rate):
    """Least-squares slopes of sigma = peak sin(pi t / (2 tp)) on 10-90% of the peak."""
    t0 = 2 * time_to_peak_s / math.pi * math.asin(0.1)
    t1 = 2 * time_to_peak_s / math.pi * math.asin(0.9)
    t = np.linspace(t0, t1, 20001)
    stress = peak_MPa * np.sin(0.5 * math.pi * t / time_to_peak_s)
    per_us = np.polyfit(t * 1e6, stress, 1)[0]
    return per_us, np.polyfit(rate * t, stress, 1)[0] / 1e3


@pytest.mark.parametrize("peak, tp, rate", [(400.0, 30e-6, 50.0), (230.0, 60e-6, 13.48)])
def test_features_of_an_analytic_test(make_test_dir, peak, tp, rate):
    directory, _ = make_test_dir(peak_stress_MPa=peak, time_to_peak_s=tp,
                                 strain_rate_per_s=rate, sample_interval_s=2e-8)
    f = features(reduce_test(load_test(directory)))
    assert set(f) == set(FEATURES)
    per_us, modulus = expected_loading_slopes(peak, tp, rate)
    assert f["peak_stress_MPa"] == pytest.approx(peak, rel=1e-3)
    assert f["time_to_peak_s"] == pytest.approx(tp, rel=1e-2)
    assert f["loading_rate_MPa_per_us"] == pytest.approx(per_us, rel=5e-3)
    assert f["stress_strain_slope_GPa"] == pytest.approx(modulus, rel=5e-3)
    assert f["equilibrium_ratio_at_peak"] == pytest.approx(1.0, abs=1e-3)


def test_the_apparent_modulus_follows_the_strain_not_the_load(make_test_dir):
    """Half the strain rate at the same load: twice the stress-strain slope, the same
    loading rate."""
    a, _ = make_test_dir("a", strain_rate_per_s=50.0)
    b, _ = make_test_dir("b", strain_rate_per_s=25.0)
    fa, fb = (features(reduce_test(load_test(d))) for d in (a, b))
    assert fb["stress_strain_slope_GPa"] == pytest.approx(2 * fa["stress_strain_slope_GPa"],
                                                          rel=1e-3)
    assert fb["loading_rate_MPa_per_us"] == pytest.approx(fa["loading_rate_MPa_per_us"],
                                                          rel=1e-6)
