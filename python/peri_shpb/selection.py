"""The statistics of ``diagnose``, free of LAMMPS: misfit of features against measured ones,
the one-parameter search, leave-one-out prediction and the selection rule.

Every test k has a vector of measured features y_k with standard deviations s_k (the
measurement noise, estimated from the data) and, for each parameter value u of an
extension, simulated features f_k(u). The misfit is

    chi2_k(u) = sum_j ((f_kj(u) - y_kj) / sigma_kj)^2,  sigma_kj^2 = s_kj^2 + (m_j y_kj)^2

with m_j a floor for the simulation's own discretisation scatter (MODEL_FLOOR). An
extension is fitted by minimising sum_k chi2_k(u) over its coordinate u (the logarithm of a
positive scale parameter, or the parameter itself), by parabolic steps through the three
best evaluations; the estimate is the minimum of chi2 with every feature a quadratic in u
through the best evaluation and its neighbours (fitted_coordinate). Its held-out misfit
comes from leave-one-out fits: each test predicted at the u fitted to the others, with its
features interpolated between evaluations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

# chi-square of one degree of freedom at p = 0.001: the misfit drop an extension of one
# parameter must give to be counted as real against the noise
SIGNIFICANT_DELTA_CHI2 = 10.83


def feature_weights(measured, sigma) -> tuple[np.ndarray, np.ndarray]:
    """(which features count: measured, with a finite positive sigma; their weights
    1 / sigma^2, 0 for the others), of the same shape as `measured`."""
    measured, sigma = np.asarray(measured, dtype=float), np.asarray(sigma, dtype=float)
    known = np.isfinite(measured) & np.isfinite(sigma) & (sigma > 0)
    return known, np.where(known, 1.0 / np.where(known, sigma, 1.0) ** 2, 0.0)


def misfit(simulated: np.ndarray, measured: np.ndarray, sigma: np.ndarray) -> float:
    """chi^2 of simulated features against measured ones; a feature the simulation lost
    (NaN where the measurement has a value) counts as 25 (five standard deviations)."""
    simulated, measured, sigma = (np.asarray(a, dtype=float) for a in (simulated, measured,
                                                                         sigma))
    known, _ = feature_weights(measured, sigma)
    terms = ((simulated - measured) / np.where(known, sigma, 1.0)) ** 2
    terms = np.where(np.isfinite(terms), terms, 25.0)
    return float(np.sum(terms[known]))


def combined_sigma(noise: np.ndarray, measured: np.ndarray, floor: np.ndarray) -> np.ndarray:
    noise, measured, floor = (np.asarray(a, dtype=float) for a in (noise, measured, floor))
    return np.sqrt(np.nan_to_num(noise) ** 2 + (floor * np.abs(measured)) ** 2)


def parabola_vertex(u: np.ndarray, c: np.ndarray):
    """Vertex (u*, c*, curvature a of c = a u^2 + b u + c0) of the parabola through three
    points; None when they are collinear or the parabola opens downwards."""
    u, c = np.asarray(u, dtype=float), np.asarray(c, dtype=float)
    if len(set(np.round(u, 12))) < 3:
        return None
    a, b, c0 = np.polyfit(u, c, 2)
    if not a > 0:
        return None
    vertex = -b / (2 * a)
    return float(vertex), float(c0 - b * b / (4 * a)), float(a)


def next_point(evaluated: dict, bounds: tuple, step: float, tolerance: float):
    """The next coordinate to evaluate in a one-dimensional minimisation of the total misfit
    `evaluated` ({u: chi2}), or None when converged. A parabola through the three best
    points gives the step; it is held within two steps of the best point and within
    bounds; without a usable parabola the search walks downhill by two steps."""
    lo, hi = bounds
    us = np.array(sorted(evaluated))
    cs = np.array([evaluated[u] for u in us])
    best = int(np.argmin(cs))
    u_best = us[best]
    if best == 0 and u_best <= lo + 1e-12 or best == len(us) - 1 and u_best >= hi - 1e-12:
        return None                                  # the best point is on a bound
    if best == 0 or best == len(us) - 1:
        # not bracketed: go further the way the misfit falls
        direction = -1.0 if best == 0 else 1.0
        candidate = u_best + direction * 2 * step
    else:
        three = [best - 1, best, best + 1]
        vertex = parabola_vertex(us[three], cs[three])
        if vertex is None:
            return None
        candidate = float(np.clip(vertex[0], us[best - 1], us[best + 1]))
    candidate = float(np.clip(candidate, lo, hi))
    if np.min(np.abs(us - candidate)) < tolerance:
        return None
    return candidate


def minimise(evaluate_many, u0: float, step: float, bounds: tuple, max_evaluations: int,
             tolerance: float = 0.02, give_up=None) -> tuple[dict, str]:
    """One-dimensional minimisation: `evaluate_many(list of u)` returns their misfits (the
    first bracket is u0, then u0 - step and u0 + step at once); then one point at a time
    from next_point, the step halving once the minimum is bracketed and growing by half
    while the search walks towards it. `give_up(totals)` may end the search early with a
    reason. Returns ({u: misfit}, why the search stopped)."""
    lo, hi = bounds
    u0 = float(np.clip(u0, lo + step, hi - step))
    # the start first, then its two neighbours at once: a simulator that tunes each run (a
    # summary row's pulse) starts the neighbours from the start's tuned runs; the parallel
    # runs are few enough (diagnose: 2 at a time) that the other searches fill them meanwhile
    totals = {u0: evaluate_many([u0])[0]}
    sides = [u0 - step, u0 + step]
    totals.update(zip(sides, evaluate_many(sides)))
    while len(totals) < max_evaluations:
        reason = give_up(totals) if give_up is not None else None
        if reason:
            return totals, reason
        u = next_point(totals, bounds, step, tolerance)
        if u is None:
            best = min(totals, key=totals.get)
            on_bound = abs(best - lo) < 1e-12 or abs(best - hi) < 1e-12
            return totals, "the best point is on a bound" if on_bound else "converged"
        totals[u] = evaluate_many([u])[0]
        best = min(totals, key=totals.get)
        step = max(step / 2, tolerance) if min(totals) < best < max(totals) else step * 1.5
    return totals, f"{max_evaluations} evaluations"


def out_of_reach(totals: dict, chi2_baseline: float, dof: int, evaluations_left: int):
    """Why a search cannot make its extension significant with the evaluations it has left,
    or None. Its misfit is projected generously: when bracketed, to the vertex of the
    parabola through the best point and its neighbours; otherwise the last improvement,
    doubled at every evaluation left, is taken off the best point. If even that leaves a
    scaled drop (the significance test's, chi2 / dof as the scale) below half of
    SIGNIFICANT_DELTA_CHI2, the search cannot compete and may stop."""
    us = np.array(sorted(totals))
    cs = np.array([totals[u] for u in us])
    best = int(np.argmin(cs))
    if 0 < best < len(us) - 1:
        vertex = parabola_vertex(us[best - 1:best + 2], cs[best - 1:best + 2])
        projected = min(cs[best], vertex[1]) if vertex is not None else cs[best]
    else:
        neighbour = cs[1] if best == 0 else cs[-2]
        improvement = max(neighbour - cs[best], 0.0)
        projected = cs[best] - improvement * sum(2.0 ** k for k in range(1, evaluations_left + 1))
    projected = max(float(projected), 0.0)
    scaled_drop = (chi2_baseline - projected) / max(1.0, projected / max(dof, 1))
    if scaled_drop < SIGNIFICANT_DELTA_CHI2 / 2:
        return (f"not significant within reach: even a projected misfit of {projected:.1f} "
                f"would drop the baseline's {chi2_baseline:.1f} by {scaled_drop:.1f} scaled, "
                f"under half of {SIGNIFICANT_DELTA_CHI2}")
    return None


def interpolate_features(us: np.ndarray, features: np.ndarray, u: float) -> np.ndarray:
    """Features at u, linear between the evaluations (rows of `features` at sorted `us`),
    constant beyond them."""
    order = np.argsort(us)
    us, features = np.asarray(us)[order], np.asarray(features)[order]
    return np.array([np.interp(u, us, features[:, j]) for j in range(features.shape[1])])


def best_coordinate(us: np.ndarray, total: np.ndarray) -> tuple[float, float | None]:
    """Minimum of the total misfit: the vertex of the parabola through the best evaluation
    and its neighbours, if it lies between them, else the best evaluation. Returns (u,
    curvature of chi2 in u or None)."""
    order = np.argsort(us)
    us, total = np.asarray(us, dtype=float)[order], np.asarray(total, dtype=float)[order]
    best = int(np.argmin(total))
    if 0 < best < len(us) - 1:
        vertex = parabola_vertex(us[best - 1:best + 2], total[best - 1:best + 2])
        if vertex is not None and us[best - 1] <= vertex[0] <= us[best + 1]:
            return vertex[0], vertex[2]
    return float(us[best]), None


def feature_quadratic_minimum(us, features, measured, sigma, u_best: float
                              ) -> tuple[float, float] | None:
    """Minimum of the misfit modelled feature by feature: each simulated feature (per test)
    a quadratic in u through the evaluation at u_best and its two neighbours (`features`
    [evaluation, test, feature] at `us`), so chi2(u) = sum w (q(u) - y)^2 is a quartic,
    minimised exactly over the span of those three. Why: chi2 itself is not quadratic over
    evaluations 10-20% apart in u, so the vertex of a parabola through its values errs by
    several sigma, while each feature is close to quadratic there (doc/peri_shpb_diagnose.rst,
    the coverage benchmark). A feature not finite in one of the three (a lost feature) is
    left out: it adds the same to chi2 at every u. Returns (u*, half the model's chi2'' at u*, the
    curvature `a` of best_coordinate), or None without three distinct points or when the
    model's minimum has no positive curvature."""
    us = np.asarray(us, dtype=float)
    feats = np.asarray(features, dtype=float)
    if us.size < 3:
        return None
    # its neighbours in u, one on each side (three at the end when it is the first or last):
    # not the three nearest, which may all lie on one side of it
    order = np.argsort(us)
    at = int(np.clip(np.argmin(np.abs(us[order] - u_best)), 1, us.size - 2))
    nearest = order[at - 1:at + 2]
    x = us[nearest] - u_best
    if len(set(np.round(x, 12))) < 3:
        return None
    y = feats[nearest].reshape(3, -1)
    known, w = (a.ravel() for a in feature_weights(measured, sigma))
    known &= np.all(np.isfinite(y), axis=0)
    if not np.any(known):
        return None
    # q(x) = c2 x^2 + c1 x + c0 through the three points, every feature at once
    c2, c1, c0 = np.linalg.solve(np.vander(x, 3), y[:, known])
    d = c0 - np.asarray(measured, dtype=float).ravel()[known]
    w = w[known]
    quartic = np.array([np.sum(w * c2 * c2), np.sum(w * 2 * c2 * c1),
                        np.sum(w * (c1 * c1 + 2 * c2 * d)), np.sum(w * 2 * c1 * d),
                        np.sum(w * d * d)])
    lo, hi = float(x.min()), float(x.max())
    roots = np.roots(np.polyder(quartic))
    inside = [r.real for r in roots if abs(r.imag) < 1e-9 * max(1.0, abs(r))
              and lo <= r.real <= hi]
    candidates = np.array([lo, hi, *inside])
    x_min = float(candidates[np.argmin(np.polyval(quartic, candidates))])
    a = 0.5 * float(np.polyval(np.polyder(quartic, 2), x_min))
    if not a > 0:
        return None
    return u_best + x_min, a


def fitted_coordinate(us, features, measured, sigma, total) -> tuple[float, float | None]:
    """The fit's coordinate and the misfit's curvature there (None when not bracketed):
    when best_coordinate brackets the best evaluation, the feature-by-feature quadratic's
    minimum (feature_quadratic_minimum) around it; otherwise, or when that model has no
    minimum, best_coordinate's answer."""
    u_vertex, curvature = best_coordinate(us, total)
    if curvature is None:
        return u_vertex, None
    us = np.asarray(us, dtype=float)
    u_best = float(us[int(np.argmin(np.asarray(total, dtype=float)))])
    model = feature_quadratic_minimum(us, features, measured, sigma, u_best)
    return model if model is not None else (u_vertex, curvature)


def feature_slope(us, features, u0: float) -> np.ndarray:
    """The features' derivative in the coordinate at u0 [test, feature]: the least-squares
    line through the three evaluations nearest u0 (`features` [evaluation, test, feature] at
    `us`), per test and feature; 0 where one of them is not finite, or with fewer than two
    distinct points."""
    us = np.asarray(us, dtype=float)
    feats = np.asarray(features, dtype=float)
    nearest = np.argsort(np.abs(us - u0))[:3]
    x = us[nearest] - u0
    if len(nearest) < 2 or np.ptp(x) <= 0:
        return np.zeros(feats.shape[1:])
    y = feats[nearest]
    good = np.all(np.isfinite(y), axis=0)
    xm = x - x.mean()
    slope = np.tensordot(xm, np.nan_to_num(y - y.mean(axis=0)), axes=1) / np.sum(xm ** 2)
    return np.where(good, slope, 0.0)


def gauss_newton_covariance(slopes: list, measured, sigma, scale: float = 1.0
                            ) -> np.ndarray | None:
    """Covariance of several coordinates fitted together by least squares, from the
    features' derivatives in each (`slopes`, each [test, feature]):
    scale * (J^T W J)^-1 with W = 1 / sigma^2 over the measured features. None when the
    derivatives cannot tell the coordinates apart (a singular J^T W J)."""
    known, w = feature_weights(measured, sigma)
    w = w.ravel()
    j = np.stack([np.where(known, s, 0.0).ravel() for s in slopes])   # [coordinate, feature]
    fisher = (j * w) @ j.T
    if not np.all(np.isfinite(fisher)) or np.linalg.cond(fisher) > 1e12:
        return None
    return scale * np.linalg.inv(fisher)


class FirstOrderRefit:
    """A held cause re-fitted to first order while another effect is searched beside it.
    Its features' derivative in its coordinate comes from the evaluations it was fitted on
    (a straight line through the three nearest its best, per test and feature); at each
    evaluation of the other effect, the shift of the held coordinate that minimises the
    misfit of the linearised features is closed-form (weighted least squares in one
    unknown), kept within the evaluated span. Held at its fit without this, a cause that
    absorbed part of a second effect hides it: the second's conditional profile is flat."""

    def __init__(self, us, features, u_held: float, measured, sigma):
        us = np.asarray(us, dtype=float)
        self.span = (float(us.min() - u_held), float(us.max() - u_held))
        self.slope = feature_slope(us, features, u_held)
        self.measured = np.asarray(measured, dtype=float)
        self.sigma = np.asarray(sigma, dtype=float)

    def shift(self, features) -> float:
        """The held coordinate's best shift for these features [test, feature]."""
        f = np.asarray(features, dtype=float)
        known, w = feature_weights(self.measured, self.sigma)
        known &= np.isfinite(f)
        w = np.where(known, w, 0.0)
        j = self.slope
        denominator = float(np.sum(w * j * j))
        if denominator <= 0:
            return 0.0
        residual = np.where(known, f - self.measured, 0.0)
        delta = -float(np.sum(w * j * residual)) / denominator
        return float(np.clip(delta, *self.span))

    def apply(self, features) -> tuple[np.ndarray, float]:
        """(features with the held cause re-fitted, its shift)."""
        delta = self.shift(features)
        return np.asarray(features, dtype=float) + self.slope * delta, delta


@dataclass
class ExtensionFit:
    """The outcome of fitting one extension to every test."""
    name: str
    coordinate: np.ndarray           # evaluated u
    per_test_chi2: np.ndarray        # [evaluation, test]
    u_fit: float
    curvature: float | None
    chi2_baseline: float
    chi2_fit: float
    heldout_chi2: float
    heldout_u: list = field(default_factory=list)
    dof: int = 1
    stopped: str = ""                 # why the search ended
    # beside a held cause re-fitted to first order (FirstOrderRefit): its shift at each
    # evaluated u
    held_shift: dict = field(default_factory=dict)

    @property
    def delta_chi2(self) -> float:
        return self.chi2_baseline - self.chi2_fit

    @property
    def scale(self) -> float:
        """Noise underestimated by the data when the best fit's chi2 per degree of freedom
        exceeds 1: uncertainties and the significance test are scaled by it."""
        return max(1.0, self.chi2_fit / max(self.dof, 1))

    @property
    def scaled_delta_chi2(self) -> float:
        return self.delta_chi2 / self.scale

    @property
    def heldout_gain(self) -> float:
        """Drop of the held-out misfit against the baseline's, as a fraction of it."""
        return (self.chi2_baseline - self.heldout_chi2) / max(self.chi2_baseline, 1e-300)

    @property
    def significant(self) -> bool:
        return self.scaled_delta_chi2 >= SIGNIFICANT_DELTA_CHI2 and self.heldout_gain > 0

    @property
    def best_run(self) -> int:
        """Index (into `coordinate`) of the evaluation with the lowest misfit."""
        return int(np.argmin(self.per_test_chi2.sum(axis=1)))

    @property
    def best_u(self) -> float:
        """The coordinate of that evaluation: the key of its run among the evaluations."""
        return float(self.coordinate[self.best_run])

    @property
    def u_sigma_curvature(self) -> float | None:
        """From the curvature c of the misfit: sqrt(scale / c). It trusts the sigmas, and the
        simulation's own scatter between neighbouring runs is in them only as a floor."""
        if not self.curvature:
            return None
        return math.sqrt(self.scale / self.curvature)

    @property
    def u_sigma_jackknife(self) -> float | None:
        """Jackknife standard error over the tests, from the leave-one-out fits:
        sqrt((n-1)/n sum (u_k - mean u_k)^2). It sees what the sigmas miss (each test's
        runs scatter on their own), but rests on n tests only. None for a fit that is not
        bracketed (on a bound, say): the leave-one-out fits would sit there too."""
        u = np.asarray(self.heldout_u, dtype=float)
        if not self.curvature or u.size < 2 or not np.all(np.isfinite(u)):
            return None
        return math.sqrt((u.size - 1) / u.size * float(np.sum((u - u.mean()) ** 2)))

    @property
    def u_sigma(self) -> float | None:
        """The quoted uncertainty: the larger of the two estimates; None if not bracketed."""
        curvature = self.u_sigma_curvature
        if curvature is None:
            return None
        return max(curvature, self.u_sigma_jackknife or 0.0)


def fit_extension(name: str, coordinate, features, measured, sigma, chi2_baseline_per_test,
                  dof: int) -> ExtensionFit:
    """Fit from evaluations: `features` [evaluation, test, feature] at `coordinate`
    [evaluation]; measured and sigma [test, feature]; the baseline's misfit per test."""
    u = np.asarray(coordinate, dtype=float)
    feats = np.asarray(features, dtype=float)
    measured, sigma = np.asarray(measured, dtype=float), np.asarray(sigma, dtype=float)
    ntests = feats.shape[1]
    chi2 = np.array([[misfit(feats[e, k], measured[k], sigma[k]) for k in range(ntests)]
                     for e in range(len(u))])
    u_fit, curvature = fitted_coordinate(u, feats, measured, sigma, chi2.sum(axis=1))
    chi2_fit = float(sum(misfit(interpolate_features(u, feats[:, k], u_fit), measured[k],
                                sigma[k]) for k in range(ntests)))
    # every evaluation is a real run: never report a fit worse than the best of them
    chi2_fit = min(chi2_fit, float(chi2.sum(axis=1).min()))
    heldout, heldout_u = 0.0, []
    for k in range(ntests):
        others = [j for j in range(ntests) if j != k]
        if others:
            u_k, _ = fitted_coordinate(u, feats[:, others], measured[others], sigma[others],
                                       chi2[:, others].sum(axis=1))
        else:
            u_k = u_fit
        heldout_u.append(u_k)
        heldout += misfit(interpolate_features(u, feats[:, k], u_k), measured[k], sigma[k])
    return ExtensionFit(name, u, chi2, u_fit, curvature, float(np.sum(chi2_baseline_per_test)),
                        chi2_fit, float(heldout), heldout_u, dof)


def select_cause(fits: list[ExtensionFit]) -> tuple[str, str]:
    """The cause: of the significant extensions, the one with the largest held-out gain;
    'none' if none is significant. Returns (cause, the reason in one sentence)."""
    significant = [f for f in fits if f.significant]
    if not significant:
        best = max(fits, key=lambda f: f.scaled_delta_chi2, default=None)
        if best is None:
            return "none", "no extension was tried"
        return "none", (f"no extension is significant: the largest misfit drop, "
                        f"{best.name}'s, is {best.scaled_delta_chi2:.1f} (needs "
                        f"{SIGNIFICANT_DELTA_CHI2} and a held-out gain > 0; its held-out gain "
                        f"is {100 * best.heldout_gain:.1f}%)")
    best = max(significant, key=lambda f: f.heldout_gain)
    rest = ", ".join(f"{f.name} {100 * f.heldout_gain:.1f}%" for f in significant if f is not best)
    return best.name, (f"{best.name} explains the discrepancy with the largest held-out gain, "
                       f"{100 * best.heldout_gain:.1f}% of the baseline misfit (misfit drop "
                       f"{best.scaled_delta_chi2:.1f} >= {SIGNIFICANT_DELTA_CHI2})"
                       + (f"; other significant extensions: {rest}" if rest else ""))


def relative_scatter_about_line(x: np.ndarray, y: np.ndarray) -> float | None:
    """RMS relative residual of y about a straight line in x (n - 2 degrees of freedom):
    the noise of a summary table's peaks, estimated from the table itself; None for fewer
    than four rows. It presupposes a trend that is a line over the whole table, which is
    the linear rate law's own shape."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size < 4:
        return None
    coeffs = np.polyfit(x, y, 1)
    rel = (y - np.polyval(coeffs, x)) / np.abs(y)
    return float(np.sqrt(np.sum(rel ** 2) / (x.size - 2)))


def relative_scatter_local(x: np.ndarray, y: np.ndarray) -> float | None:
    """Relative noise of y without a model of its trend: the pseudo-residuals of Gasser,
    Sroka and Jennen-Steinmetz (Biometrika 73, 1986), each point of ln y against the straight
    line through its two neighbours in x, scaled to the noise's variance,
    sigma^2 = sum c_i^2 e_i^2 / (n - 2). Only a trend that is smooth on the scale of
    neighbouring rows is assumed, so no rate law is favoured; rows at one rate (replicates)
    enter as plain differences. None for fewer than four rows."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size < 4:
        return None
    order = np.argsort(x, kind="stable")
    x, z = x[order], np.log(np.abs(y[order]))
    span = x[2:] - x[:-2]
    # three rows at one rate: the middle one against the mean of the other two
    a = np.divide(x[2:] - x[1:-1], span, out=np.full(span.shape, 0.5), where=span > 0)
    b = 1.0 - a
    e = a * z[:-2] + b * z[2:] - z[1:-1]
    c2 = 1.0 / (a ** 2 + b ** 2 + 1.0)
    return float(np.sqrt(np.sum(c2 * e ** 2) / (x.size - 2)))


# how diagnose estimates the noise of a summary table's peaks, by name (--summary-noise)
SUMMARY_NOISE = {"line": relative_scatter_about_line, "local": relative_scatter_local}
SUMMARY_NOISE_HOW = {
    "line": "scatter of the {n} peaks about a straight line in the strain rate",
    "local": "scatter of the {n} peaks about the line through each one's neighbours in the "
             "strain rate (no rate law assumed)"}


def effective_number(correlation) -> float:
    """How many independent features a set of correlated ones is worth: the participation
    ratio (tr C)^2 / tr(C^2) of their correlation matrix C; n for independent features, 1
    for features that all move together."""
    c = np.asarray(correlation, dtype=float)
    return float(np.trace(c) ** 2 / np.sum(c * c))
