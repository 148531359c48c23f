"""The statistics of diagnose (selection.py), on features whose dependence on the parameter
is known in closed form."""

import math

import numpy as np
import pytest

from peri_shpb.selection import (SIGNIFICANT_DELTA_CHI2, best_coordinate,
                                 feature_quadratic_minimum, fit_extension, fitted_coordinate,
                                 interpolate_features, minimise, misfit, parabola_vertex,
                                 relative_scatter_about_line, select_cause)


def test_misfit_counts_known_features_and_penalises_lost_ones():
    assert misfit([1.0, 2.0], [1.0, 1.0], [1.0, 0.5]) == pytest.approx(4.0)
    # a measured NaN is not a feature; a simulated NaN where there is a measurement is 25
    assert misfit([1.0, 5.0], [1.0, np.nan], [1.0, 1.0]) == 0.0
    assert misfit([np.nan, 1.0], [1.0, 1.0], [1.0, 1.0]) == 25.0


def test_parabola_vertex_and_its_refusals():
    u = np.array([0.0, 1.0, 3.0])
    vertex, value, curvature = parabola_vertex(u, 2 * (u - 1.2) ** 2 + 5)
    assert (vertex, value, curvature) == pytest.approx((1.2, 5.0, 2.0))
    assert parabola_vertex(u, -(u - 1.2) ** 2) is None       # a maximum
    assert parabola_vertex([0.0, 0.0, 1.0], [1.0, 2.0, 3.0]) is None


def search(f, u0, step, bounds, evaluations=8):
    return minimise(lambda us: [f(u) for u in us], u0, step, bounds, evaluations, 1e-3)[0]


def test_the_search_walks_to_an_unbracketed_minimum_and_stops_on_it():
    totals = search(lambda u: (u - 2.3) ** 2 + 1, 0.0, 0.3, (-5.0, 5.0))
    assert min(totals, key=totals.get) == pytest.approx(2.3, abs=0.01)
    # a minimum on the bound ends the search there
    totals = search(lambda u: u, 0.0, 0.3, (-1.0, 1.0))
    assert min(totals) == -1.0


def test_fit_recovers_the_parameter_its_uncertainty_and_the_heldout_misfit():
    truth = 0.7
    us = np.array([0.2, 0.5, 0.8, 1.1])
    # two tests, two features each, linear in u; sigma 0.01
    slopes = np.array([[1.0, 0.5], [2.0, -1.0]])
    measured = truth * slopes
    features = np.array([[u * s for s in slopes] for u in us])
    sigma = np.full_like(measured, 0.01)
    base = np.array([misfit(0 * s, m, g) for s, m, g in zip(slopes, measured, sigma)])
    fit = fit_extension("x", us, features, measured, sigma, base, dof=3)
    assert fit.u_fit == pytest.approx(truth, abs=0.02)
    assert fit.chi2_fit < 5
    # chi2 = sum(slope^2) (u - truth)^2 / sigma^2: curvature 1.25e4 + 5e4
    assert fit.u_sigma_curvature == pytest.approx(1 / math.sqrt(6.25e4), rel=0.2)
    assert fit.heldout_u == pytest.approx([truth, truth], abs=0.03)
    assert fit.significant and fit.heldout_gain > 0.99
    # the best real run is the evaluation closest to the truth (0.8), not the interpolation
    assert us[fit.best_run] == 0.8
    assert fit.best_u == 0.8


def test_an_extension_that_does_not_help_is_not_significant_and_none_is_the_cause():
    us = np.array([0.1, 0.2, 0.3])
    measured = np.array([[1.0, 1.0]])
    sigma = np.array([[0.1, 0.1]])
    # the extension moves the features away from the data; the baseline already fits
    features = np.array([[[1.0 + u, 1.0 - u]] for u in us])
    fit = fit_extension("useless", us, features, measured, sigma, np.array([0.5]), dof=1)
    assert not fit.significant
    cause, reason = select_cause([fit])
    assert cause == "none" and "useless" in reason


def test_the_cause_is_the_significant_extension_with_the_largest_heldout_gain():
    us = np.array([0.0, 1.0, 2.0])
    measured = np.array([[1.0], [1.0]])
    sigma = np.array([[0.01], [0.01]])
    base = np.array([100.0, 100.0])
    good = fit_extension("good", us, np.array([[[u], [u]] for u in us]) * 0.5, measured, sigma,
                         base, dof=1)
    partial = fit_extension("partial", us, np.array([[[0.9]], [[0.95]], [[0.9]]]).repeat(2, 1),
                            measured, sigma, base, dof=1)
    assert good.heldout_gain > partial.heldout_gain > 0
    assert select_cause([partial, good])[0] == "good"
    assert good.scaled_delta_chi2 >= SIGNIFICANT_DELTA_CHI2


def test_best_coordinate_and_interpolation():
    us = np.array([3.0, 1.0, 2.0])
    u, curvature = best_coordinate(us, (us - 1.8) ** 2)
    assert u == pytest.approx(1.8) and curvature == pytest.approx(1.0)
    assert best_coordinate(us, us)[0] == 1.0          # not bracketed: the best evaluation
    values = interpolate_features(us, np.array([[30.0], [10.0], [20.0]]), 1.5)
    assert values == pytest.approx([15.0])


def exponential_features(truth, us, rates, sigma=0.01):
    """Features exp(rate u) [evaluation, test, feature], measured at `truth`, and the
    total misfit of each evaluation."""
    rates = np.asarray(rates, dtype=float)
    measured = np.exp(rates * truth)
    sigma = np.full_like(measured, sigma)
    features = np.array([np.exp(rates * u) for u in us])
    total = np.array([sum(misfit(f[k], measured[k], sigma[k]) for k in range(len(f)))
                      for f in features])
    return features, measured, sigma, total


def test_the_feature_quadratic_finds_the_minimum_the_misfit_parabola_misses():
    # features curved in u, evaluations 0.2-0.25 apart (as a search's are): chi2 is far
    # from a parabola over them, each feature is close to one
    truth, us = 0.7, np.array([0.4, 0.6, 0.85, 1.1])
    rates = [[3.0, -2.0, 1.0], [2.5, 1.5, -3.0]]
    features, measured, sigma, total = exponential_features(truth, us, rates)
    vertex, _ = best_coordinate(us, total)
    u_fit, curvature = feature_quadratic_minimum(us, features, measured, sigma, 0.6)
    assert abs(vertex - truth) > 0.05                    # the parabola's vertex: 0.636
    assert u_fit == pytest.approx(truth, abs=0.01)
    # near its minimum chi2 = a (u - truth)^2 with a = sum (rate exp(rate truth) / sigma)^2
    exact = float(np.sum((np.asarray(rates) * measured / sigma) ** 2))
    assert curvature == pytest.approx(exact, rel=0.1)
    assert fitted_coordinate(us, features, measured, sigma, total) == (u_fit, curvature)
    fit = fit_extension("x", us, features, measured, sigma, total * 0 + 1e6, dof=4)
    assert fit.u_fit == u_fit and fit.curvature == curvature
    assert fit.heldout_u == pytest.approx([truth, truth], abs=0.01)


def test_the_feature_quadratic_takes_a_neighbour_on_each_side_of_the_best_run():
    # evaluations 1.2 below and 0.8, 1.2 above the best (a search's halved steps, a tie in
    # distance): the three nearest could all lie above it and put the minimum on the best
    # run; its neighbours bracket the truth, 0.2 below it (a case of the coverage benchmark)
    truth, us = 1.63, np.array([0.63, 1.83, 2.63, 3.03, 3.43])
    features, measured, sigma, total = exponential_features(truth, us, [[0.8, -0.5, 0.4]],
                                                            sigma=0.05)
    assert int(np.argmin(total)) == 1
    u_fit, _ = feature_quadratic_minimum(us, features, measured, sigma, 1.83)
    assert u_fit == pytest.approx(truth, abs=0.03)                 # 1.650
    assert best_coordinate(us, total)[0] < truth - 0.25            # the vertex: 1.347
    assert feature_quadratic_minimum(us[::-1], features[::-1], measured, sigma,
                                     1.83)[0] == u_fit
    # the three above it alone put the minimum on the best run, the end of their span
    assert feature_quadratic_minimum(us[1:], features[1:], measured, sigma,
                                     1.83)[0] == pytest.approx(1.83)


def test_quadratic_features_give_the_exact_minimum_and_curvature():
    # features exactly quadratic in u: the model is exact, so is its minimum
    us = np.array([-1.0, 0.0, 0.5, 2.0])
    c = np.array([[0.5, -1.0], [2.0, 0.3]])
    features = np.array([c * (u * u + u) for u in us])
    truth = 0.25
    measured = c * (truth * truth + truth)
    sigma = np.full_like(measured, 0.1)
    u_fit, a = feature_quadratic_minimum(us, features, measured, sigma, 0.0)
    assert u_fit == pytest.approx(truth, abs=1e-9)
    # chi2 = sum (c / sigma)^2 (u^2 + u - truth^2 - truth)^2; half its second derivative at
    # the truth is sum (c / sigma)^2 (2 truth + 1)^2
    assert a == pytest.approx(np.sum((c / sigma) ** 2) * (2 * truth + 1) ** 2, rel=1e-9)


def test_the_feature_quadratic_leaves_out_lost_features_and_refuses_too_few_points():
    truth, us = 0.7, np.array([0.4, 0.6, 0.85, 1.1])
    features, measured, sigma, total = exponential_features(truth, us, [[3.0, -2.0, 1.0]])
    whole = feature_quadratic_minimum(us, features, measured, sigma, 0.6)
    lost = features.copy()
    lost[1, 0, 2] = np.nan                   # one run lost a third feature
    partial = feature_quadratic_minimum(us, lost, measured, sigma, 0.6)
    assert partial[0] == pytest.approx(truth, abs=0.01) and partial[1] < whole[1]
    assert feature_quadratic_minimum(us[:2], features[:2], measured, sigma, 0.6) is None
    # an unbracketed best (the misfit still falling at the end): best_coordinate's answer,
    # the best evaluation with no curvature
    far = us + 1.0
    features, measured, sigma, total = exponential_features(truth, far, [[3.0, -2.0, 1.0]])
    assert fitted_coordinate(far, features, measured, sigma, total) == (1.4, None)


def test_summary_noise_is_the_scatter_about_a_line():
    x = np.arange(8.0)
    y = 100 + 10 * x
    rng = np.random.default_rng(3)
    noisy = y * (1 + 0.04 * rng.standard_normal(x.size))
    assert 0.015 < relative_scatter_about_line(x, noisy) < 0.07
    assert relative_scatter_about_line(x, y) == pytest.approx(0.0, abs=1e-12)
    assert relative_scatter_about_line(x[:3], y[:3]) is None


def test_the_search_says_why_it_stopped():
    f = lambda us: [(u - 0.4) ** 2 for u in us]                      # noqa: E731
    assert minimise(f, 0.0, 0.3, (-2.0, 2.0), 12, 1e-3)[1] == "converged"
    assert minimise(f, 0.0, 0.3, (-2.0, 2.0), 3, 1e-3)[1] == "3 evaluations"
    assert minimise(lambda us: list(us), 0.0, 0.3, (-1.0, 1.0), 12, 1e-3)[1] == \
        "the best point is on a bound"
    assert minimise(f, 0.0, 0.3, (-2.0, 2.0), 12, 1e-3, give_up=lambda t: "enough")[1] == "enough"


def test_a_start_guess_from_noisy_features_stays_inside_the_bounds():
    from peri_shpb.diagnose import CANDIDATES, safe_start

    modulus = CANDIDATES["specimen_modulus"]
    assert safe_start(modulus, -120.0) == pytest.approx(math.sqrt(100.0 * 2000.0))
    assert safe_start(modulus, float("nan")) == pytest.approx(math.sqrt(100.0 * 2000.0))
    assert safe_start(modulus, 1e5) == 2000.0 and safe_start(modulus, 420.0) == 420.0
    assert safe_start(CANDIDATES["rate_gc_power"], -1.0) == 0.05


def test_max_and_rms_of_relative_errors():
    from peri_shpb.compare import max_rms_percent, summarise
    assert max_rms_percent([]) is None
    entry = max_rms_percent([0.03, -0.04])
    assert entry["max_percent"] == pytest.approx(4.0)
    assert entry["rms_percent"] == pytest.approx(100 * math.sqrt((0.03 ** 2 + 0.04 ** 2) / 2))
    rows = [{"differences": {"peak": -0.1}}, {"differences": {"peak": None}}]
    assert summarise(rows, "peak") == {"max_percent": pytest.approx(10.0),
                                       "rms_percent": pytest.approx(10.0), "tests": 1}


def test_the_quoted_uncertainty_is_the_larger_of_curvature_and_jackknife():
    # two tests that agree with each other: the curvature decides; that disagree: the
    # jackknife (|u_1 - u_2| / 2 for two tests) does
    us = np.array([0.2, 0.5, 0.8, 1.1])
    slopes = np.array([[1.0, 0.5], [2.0, -1.0]])
    sigma = np.full((2, 2), 0.01)
    features = np.array([[u * s for s in slopes] for u in us])
    for truths, jack in (((0.7, 0.7), 0.0), ((0.6, 0.8), 0.1)):
        measured = np.array([t * s for t, s in zip(truths, slopes)])
        base = np.array([misfit(0 * s, m, g) for s, m, g in zip(slopes, measured, sigma)])
        fit = fit_extension("x", us, features, measured, sigma, base, dof=3)
        assert fit.u_sigma_jackknife == pytest.approx(jack, abs=0.02)
        assert fit.u_sigma == max(fit.u_sigma_curvature, fit.u_sigma_jackknife)
    assert fit.u_sigma == fit.u_sigma_jackknife > fit.u_sigma_curvature
    one = fit_extension("x", us, features[:, :1], measured[:1], sigma[:1], base[:1], dof=1)
    assert one.u_sigma_jackknife is None and one.u_sigma == one.u_sigma_curvature
    # a fit on a bound has no uncertainty at all, whatever its leave-one-out fits say
    edge = fit_extension("x", us[:2], features[:2], measured, sigma, base, dof=3)
    assert edge.curvature is None and edge.u_sigma is None and edge.u_sigma_jackknife is None


def test_a_waveform_run_covers_the_feature_window_and_no_more():
    from peri_shpb.diagnose import run_window
    # failure does not end it before the window is covered, nothing runs past the window
    assert run_window(27e-6, {}) == {"tmax": pytest.approx(32e-6), "tmin": pytest.approx(32e-6),
                                     "tpost": 0.0}
    assert run_window(27e-6, {"specimen_modulus": 400.0})["tpost"] == 0.0
    # dispersed gauge records lose their end to the FFT continuation: the long tail stays
    long = run_window(27e-6, {"bar_dispersion": 19.0})
    assert long == {"tmax": pytest.approx(32e-6), "tpost": pytest.approx(27e-6)}


def test_a_search_out_of_reach_of_significance_may_stop():
    from peri_shpb.selection import SIGNIFICANT_DELTA_CHI2, out_of_reach
    # Table 2's dispersion: 929-947 against a baseline of 988 over 8 features (7 degrees of
    # freedom): a drop of 59 scaled by 929 / 7 is 0.4, and two more evaluations improving
    # as fast as the last (15, then doubled) leave it under half the threshold
    reason = out_of_reach({-0.4: 947.5, 0.0: 944.7, 0.4: 929.1}, 988.4, 7, 2)
    assert reason and "not significant within reach" in reason
    # the linear rate law at 23-28: a scaled drop of about 300
    assert out_of_reach({0.0: 28.2, 0.3: 22.8, 0.6: 25.0}, 988.4, 7, 2) is None
    # bracketed: the parabola's vertex decides
    far = {-0.1: 900.0, 0.0: 899.0, 0.1: 900.0}
    assert out_of_reach(far, 988.4, 7, 2) is not None
    # a steep walk that has not bracketed yet keeps going: 500 -> 300 could reach far lower
    assert out_of_reach({0.0: 700.0, 0.3: 500.0, 0.6: 300.0}, 988.4, 7, 2) is None
    # fitted to its noise (scale 1): the raw drop decides, and a search below the threshold
    # but above half of it goes on
    baseline = 30.0
    assert out_of_reach({0.0: 28.0, 0.3: 27.5, 0.6: 27.0}, baseline, 40, 0) is not None
    assert out_of_reach({0.0: 24.0, 0.3: 23.0, 0.6: 22.0}, baseline, 40, 0) is None
    assert baseline - 22.0 < SIGNIFICANT_DELTA_CHI2


def test_a_held_cause_refitted_to_first_order_recovers_the_shift_of_a_linear_model():
    from peri_shpb.selection import FirstOrderRefit
    # features linear in the held coordinate u: f = a + b u; measured at u = 0.3
    a = np.array([[1.0, 2.0, np.nan], [0.5, -1.0, 3.0]])
    b = np.array([[2.0, -1.0, 0.0], [1.0, 4.0, 0.5]])
    measured, sigma = a + 0.3 * b, np.full(a.shape, 0.1)
    us = [-0.4, 0.0, 0.4]
    refit = FirstOrderRefit(us, [a + u * b for u in us], 0.0, measured, sigma)
    features, shift = refit.apply(a)           # held at u = 0
    assert shift == pytest.approx(0.3)
    assert np.allclose(np.nan_to_num(features), np.nan_to_num(measured))
    # never beyond the evaluated span: the derivative is not known there
    far = FirstOrderRefit(us, [a + u * b for u in us], 0.0, a + 5.0 * b, sigma)
    assert far.shift(a) == pytest.approx(0.4)
    # a held cause the features do not move cannot shift
    flat = FirstOrderRefit(us, [a for _ in us], 0.0, measured, sigma)
    assert flat.shift(a) == 0.0


def test_feature_slopes_and_the_gauss_newton_covariance_of_a_linear_model():
    from peri_shpb.selection import feature_slope, gauss_newton_covariance
    rng = np.random.default_rng(7)
    jacobian = rng.normal(size=(2, 3, 4))          # [coordinate, test, feature]
    us = np.array([-0.3, 0.1, 0.2, 0.9])
    for k in range(2):
        feats = [5.0 + u * jacobian[k] for u in us]
        assert np.allclose(feature_slope(us, feats, 0.15), jacobian[k])
    measured = np.ones((3, 4))
    sigma = rng.uniform(0.5, 2.0, size=(3, 4))
    sigma[1, 2] = np.nan                            # an unmeasured feature weighs nothing
    w = np.where(np.isfinite(sigma), 1 / np.nan_to_num(sigma, nan=1.0) ** 2, 0.0).ravel()
    j = jacobian.reshape(2, -1)
    expected = 2.5 * np.linalg.inv((j * w) @ j.T)
    assert np.allclose(gauss_newton_covariance(list(jacobian), measured, sigma, 2.5), expected)
    # two coordinates with parallel derivatives cannot be told apart
    assert gauss_newton_covariance([jacobian[0], 2 * jacobian[0]], measured, sigma) is None


def test_the_effective_number_of_features():
    from peri_shpb.selection import effective_number
    assert effective_number(np.eye(7)) == pytest.approx(7.0)
    assert effective_number(np.ones((7, 7))) == pytest.approx(1.0)
    # two blocks of perfectly correlated features are worth two
    block = np.kron(np.eye(2), np.ones((3, 3)))
    assert effective_number(block) == pytest.approx(2.0)
