"""Pochhammer-Chree dispersion of the first longitudinal mode of a round elastic bar, and the
propagation of a sampled bar record over a distance by a per-frequency phase shift.

The one Python implementation of this physics in the project: ``reduce --dispersion``
corrects the bar records with it, ``synthetic`` disperses synthetic records with it and the
deck tests (tests/decks/pochhammer.py) check fix shpb/bar against it. It follows the C++
kernel of fix shpb/bar (src/PERI-SHPB/shpb_dispersion.{h,cpp}) convention for convention, so
that the two agree to round-off (tests/python/test_reduce_dispersion.py compiles the kernel
and compares):

* the frequency equation (Graff, Wave Motion in Elastic Solids, 8.2), divided by beta so
  that it is real on both sides of cT and cL, at a = 1:
  (2 alpha/a)(beta^2+k^2) J1(alpha a) J1(beta a) - (beta^2-k^2)^2 J0(alpha a) J1(beta a)
  - 4 k^2 alpha beta J1(alpha a) J0(beta a) = 0;
* a table of c/c0 on evenly spaced a/Lambda in [0, 5] (2000 intervals), the group velocity
  at its nodes by implicit differentiation, C1 cubic Hermite interpolation between nodes
  and, beyond the table, continuation along the last tangent (c tends to the last group
  velocity, ~ the Rayleigh speed);
* propagation relative to the 1D transit z/c0 (a non-dispersive wave comes out unchanged):
  each Fourier component gets exp(-/+ i omega z (1/c - 1/c0)) (forward/backward), on an
  odd 3-5-7-smooth FFT length padded by the largest dispersive shift (nothing wraps round,
  no Nyquist bin: backward undoes forward to round-off);
* a finite record that goes on past its end is continued by holding its last value and
  then a raised-cosine taper to zero, each over the largest shift plus 16 samples.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy.special import i0, i1, j0, j1

FORWARD = "forward"     # add the dispersion of a travel over the distance
BACKWARD = "backward"   # remove it (undo a travel)
DIRECTIONS = (FORWARD, BACKWARD)

MAX_SUPPORTED_A_OVER_LAMBDA = 50.0   # beyond, the unscaled I0, I1 overflow (as in C++)
DEFAULT_MAX_A_OVER_LAMBDA = 5.0
DEFAULT_TABLE_INTERVALS = 2000


def _check_poisson(poisson: float):
    if not (math.isfinite(poisson) and -1.0 < poisson < 0.5):
        raise ValueError(f"Poisson's ratio must lie in (-1, 0.5), got {poisson!r}")


# Even functions of alpha, with q = alpha^2 of either sign (J_n(i y) = i^n I_n(y)); np.where
# evaluates both branches, so the unused one may overflow harmlessly.
def _alpha_j1(q):
    root = np.sqrt(np.abs(q))
    return np.where(q > 0.0, root * j1(root), np.where(q < 0.0, -root * i1(root), 0.0))


def _j0_even(q):
    root = np.sqrt(np.abs(q))
    return np.where(q > 0.0, j0(root), np.where(q < 0.0, i0(root), 1.0))


def _j1_over_argument(q):
    root = np.sqrt(np.abs(q))
    safe = np.where(root < 1e-4, 1.0, root)
    ratio = np.where(q > 0.0, j1(safe), i1(safe)) / safe
    return np.where(root < 1e-4, 0.5 - q / 16.0, ratio)   # series where 0/0 threatens


def frequency_function(poisson, a_over_lambda, velocity_ratio):
    """The Pochhammer frequency function (divided by beta, a = 1) at a/Lambda and c/c0;
    broadcasts over its array arguments."""
    ka = 2.0 * math.pi * np.asarray(a_over_lambda, dtype=float)
    k2 = ka * ka
    r2 = np.asarray(velocity_ratio, dtype=float) ** 2
    alpha2 = k2 * (r2 * (1.0 + poisson) * (1.0 - 2.0 * poisson) / (1.0 - poisson) - 1.0)
    beta2 = k2 * (r2 * 2.0 * (1.0 + poisson) - 1.0)
    with np.errstate(over="ignore", invalid="ignore"):
        a_j1 = _alpha_j1(alpha2)
        shear = beta2 - k2
        return (2.0 * (beta2 + k2) * a_j1 * _j1_over_argument(beta2)
                - shear * shear * _j0_even(alpha2) * _j1_over_argument(beta2)
                - 4.0 * k2 * a_j1 * _j0_even(beta2))


def _refine_roots(f, lo, f_lo, hi, f_hi):
    """Illinois (modified regula falsi) on brackets with f(lo), f(hi) of opposite sign, all at
    once; bisection wherever the secant point is not strictly inside its bracket."""
    lo, f_lo, hi, f_hi = (np.array(v, dtype=float) for v in (lo, f_lo, hi, f_hi))
    side = np.zeros(lo.shape, dtype=int)
    done = f_lo == 0.0
    root = np.where(done, lo, np.nan)
    for _ in range(300):
        active = ~done & (hi - lo > 2e-16 * np.maximum(1.0, np.abs(lo)))
        if not active.any():
            break
        with np.errstate(invalid="ignore", divide="ignore"):
            x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        x = np.where((x > lo) & (x < hi), x, 0.5 * (lo + hi))
        f_x = np.where(active, f(x), 1.0)
        hit = active & (f_x == 0.0)
        root[hit] = x[hit]
        done |= hit
        active &= ~hit
        same_as_hi = active & ((f_x > 0.0) == (f_hi > 0.0))
        other = active & ~same_as_hi
        f_lo = np.where(same_as_hi & (side == 1), 0.5 * f_lo, f_lo)
        hi = np.where(same_as_hi, x, hi)
        f_hi = np.where(same_as_hi, f_x, f_hi)
        f_hi = np.where(other & (side == -1), 0.5 * f_hi, f_hi)
        lo = np.where(other, x, lo)
        f_lo = np.where(other, f_x, f_lo)
        side = np.where(same_as_hi, 1, np.where(other, -1, side))
    closest = np.where(np.abs(f_lo) < np.abs(f_hi), lo, hi)
    return np.where(done, root, closest)


def rayleigh_surface_wave_ratio(poisson: float) -> float:
    """Rayleigh surface-wave speed cR/c0, the large a/Lambda limit of the first mode."""
    _check_poisson(poisson)
    shear_over_longitudinal = (1.0 - 2.0 * poisson) / (2.0 * (1.0 - poisson))

    def f(x):
        x2 = x * x
        return ((2.0 - x2) ** 2
                - 4.0 * np.sqrt(1.0 - x2) * np.sqrt(1.0 - x2 * shear_over_longitudinal))
    x = _refine_roots(f, [0.5], f(np.array([0.5])), [1.0], f(np.array([1.0])))[0]
    return float(x / math.sqrt(2.0 * (1.0 + poisson)))   # cT/c0 = 1/sqrt(2(1+nu))


def first_mode_velocity_ratio(poisson: float, a_over_lambda):
    """c/c0 of the first longitudinal mode at each a/Lambda (0 <= a/Lambda <= 50): the lowest
    root of the frequency equation, bracketed by a scan upward from 0.95 cR in steps of 1e-3
    c0 and refined to round-off."""
    _check_poisson(poisson)
    x = np.atleast_1d(np.asarray(a_over_lambda, dtype=float))
    if not np.all(np.isfinite(x)) or np.any(x < 0.0):
        raise ValueError("a/Lambda must be finite and >= 0")
    if np.any(x > MAX_SUPPORTED_A_OVER_LAMBDA):
        raise ValueError("a/Lambda above 50 is not supported")
    result = np.ones_like(x)
    positive = x > 0.0
    if positive.any():
        xs = x[positive]
        step = 1e-3
        start = 0.95 * rayleigh_surface_wave_ratio(poisson)
        grid = start + step * np.arange(int(math.ceil((1.0 + 2.0 * step - start) / step)))
        values = frequency_function(poisson, xs[:, None], grid[None, :])
        change = np.sign(values[:, 1:]) != np.sign(values[:, :-1])
        if not change.any(axis=1).all():
            bad = xs[~change.any(axis=1)][0]
            raise RuntimeError(f"no first-mode root found at a/Lambda = {bad:g}")
        first = np.argmax(change, axis=1)
        rows = np.arange(xs.size)
        result[positive] = _refine_roots(
            lambda r: frequency_function(poisson, xs, r), grid[first], values[rows, first],
            grid[first + 1], values[rows, first + 1])
    return result if np.ndim(a_over_lambda) else float(result[0])


def _odd_smooth_length(minimum: int) -> int:
    """Smallest odd n >= minimum with prime factors 3, 5, 7 only (as the C++ kernel's FFT)."""
    n = minimum | 1
    while True:
        rest = n
        for factor in (3, 5, 7):
            while rest % factor == 0:
                rest //= factor
        if rest == 1:
            return n
        n += 2


def _hermite(x, x0, x1, y0, y1, slope0, slope1):
    """C1 cubic Hermite interpolation on [x0, x1] with nodal slopes; (value, derivative)."""
    h = x1 - x0
    t = (x - x0) / h
    t2, t3 = t * t, t * t * t
    value = ((2.0 * t3 - 3.0 * t2 + 1.0) * y0 + (t3 - 2.0 * t2 + t) * h * slope0
             + (3.0 * t2 - 2.0 * t3) * y1 + (t3 - t2) * h * slope1)
    derivative = ((6.0 * t2 - 6.0 * t) * y0 + (3.0 * t2 - 4.0 * t + 1.0) * h * slope0
                  + (6.0 * t - 6.0 * t2) * y1 + (3.0 * t2 - 2.0 * t) * h * slope1) / h
    return value, derivative


@lru_cache(maxsize=16)
def _table(poisson: float, max_a_over_lambda: float, table_intervals: int):
    """(a/Lambda, c/c0, f a/c0, c_g/c0) at the nodes; dimensionless, so one table per nu."""
    x = max_a_over_lambda / table_intervals * np.arange(table_intervals + 1)
    ratio = first_mode_velocity_ratio(poisson, x)
    frequency = x * ratio
    group = np.ones_like(x)
    # c_g/c0 = r - x F_x/F_r at each root (implicit differentiation), with the C++ kernel's
    # central differences so that the two tables agree to round-off.
    xi, ri = x[1:], ratio[1:]
    dx, dr = 1e-6 * xi, 1e-7
    f_x = (frequency_function(poisson, xi + dx, ri) - frequency_function(poisson, xi - dx, ri)) \
        / (2.0 * dx)
    f_r = (frequency_function(poisson, xi, ri + dr) - frequency_function(poisson, xi, ri - dr)) \
        / (2.0 * dr)
    group[1:] = ri - xi * f_x / f_r
    if not (np.all(np.diff(frequency) > 0.0) and np.all(group > 0.0)):
        raise RuntimeError("tabulated first-mode frequency is not increasing")
    for array in (x, ratio, frequency, group):
        array.setflags(write=False)
    return x, ratio, frequency, group


class PochhammerChreeDispersion:
    """First-mode dispersion of one bar (Poisson's ratio, radius in m, c0 in m/s)."""

    def __init__(self, poisson: float, radius: float, bar_wave_speed: float,
                 max_a_over_lambda: float = DEFAULT_MAX_A_OVER_LAMBDA,
                 table_intervals: int = DEFAULT_TABLE_INTERVALS):
        _check_poisson(poisson)
        if not (math.isfinite(radius) and radius > 0.0 and math.isfinite(bar_wave_speed)
                and bar_wave_speed > 0.0):
            raise ValueError("radius and bar wave speed must be positive")
        if not (math.isfinite(max_a_over_lambda) and 0.0 < max_a_over_lambda
                <= MAX_SUPPORTED_A_OVER_LAMBDA and table_intervals >= 2):
            raise ValueError("table needs 0 < max a/Lambda <= 50 and at least 2 intervals")
        self.poisson, self.radius, self.bar_wave_speed = float(poisson), float(radius), \
            float(bar_wave_speed)
        (self.table_a_over_lambda, self.table_velocity_ratio, self.table_normalised_frequency,
         self.table_group_velocity_ratio) = _table(self.poisson, float(max_a_over_lambda),
                                                   int(table_intervals))

    # -- interpolation in the table (C1 Hermite; linear along the last tangent beyond it)
    def _frequency_at_wavenumber(self, a_over_lambda):
        x, f, g = (self.table_a_over_lambda, self.table_normalised_frequency,
                   self.table_group_velocity_ratio)
        q = np.asarray(a_over_lambda, dtype=float)
        last = x.size - 1
        i = np.minimum(last - 1, np.maximum(0.0, q / x[1]).astype(int))
        inside, _ = _hermite(q, x[i], x[i + 1], f[i], f[i + 1], g[i], g[i + 1])
        return np.where(q >= x[last], f[last] + g[last] * (q - x[last]), inside)

    def _wavenumber_at_frequency(self, frequency):
        """a/Lambda and c_g/c0 at a normalised frequency f a/c0."""
        x, f, g = (self.table_a_over_lambda, self.table_normalised_frequency,
                   self.table_group_velocity_ratio)
        q = np.asarray(frequency, dtype=float)
        last = f.size - 1
        i = np.clip(np.searchsorted(f, q, side="right") - 1, 0, last - 1)
        inside, slowness_derivative = _hermite(q, f[i], f[i + 1], x[i], x[i + 1], 1.0 / g[i],
                                               1.0 / g[i + 1])
        beyond = q >= f[last]
        wavenumber = np.where(beyond, x[last] + (q - f[last]) / g[last], inside)
        with np.errstate(divide="ignore"):
            group = np.where(beyond, g[last], 1.0 / slowness_derivative)
        return wavenumber, group

    def velocity_ratio_at_a_over_lambda(self, a_over_lambda):
        q = np.asarray(a_over_lambda, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(q > 0.0, self._frequency_at_wavenumber(q) / np.where(q > 0, q, 1),
                            1.0)

    def velocity_ratio_at_normalised_frequency(self, frequency_radius_over_c0):
        q = np.asarray(frequency_radius_over_c0, dtype=float)
        wavenumber, _ = self._wavenumber_at_frequency(q)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(q > 0.0, q / np.where(q > 0, wavenumber, 1), 1.0)

    def group_velocity_ratio_at_normalised_frequency(self, frequency_radius_over_c0):
        q = np.asarray(frequency_radius_over_c0, dtype=float)
        return np.where(q > 0.0, self._wavenumber_at_frequency(q)[1], 1.0)

    def phase_velocity(self, frequency_Hz):
        """First-mode phase velocity (m/s) at a frequency (Hz)."""
        return self.bar_wave_speed * self.velocity_ratio_at_normalised_frequency(
            np.abs(frequency_Hz) * self.radius / self.bar_wave_speed)

    def group_velocity(self, frequency_Hz):
        return self.bar_wave_speed * self.group_velocity_ratio_at_normalised_frequency(
            np.abs(frequency_Hz) * self.radius / self.bar_wave_speed)

    def max_dispersive_shift(self, distance: float) -> float:
        """Largest time shift of any component over the distance, against z/c0 (s)."""
        slowest = self.bar_wave_speed * min(float(self.table_group_velocity_ratio.min()),
                                            float(self.table_velocity_ratio.min()))
        return distance * (1.0 / slowest - 1.0 / self.bar_wave_speed)

    # -- propagation
    @staticmethod
    def _check(sample_interval, distance, direction):
        if not (math.isfinite(sample_interval) and sample_interval > 0.0):
            raise ValueError("sample interval must be positive")
        if not (math.isfinite(distance) and distance >= 0.0):
            raise ValueError("propagation distance must be >= 0")
        if direction not in DIRECTIONS:
            raise ValueError(f"direction must be one of {DIRECTIONS}, got {direction!r}")

    def propagate(self, signal, sample_interval: float, distance: float,
                  direction: str = FORWARD) -> np.ndarray:
        """The signal after (forward) or before (backward) a travel over ``distance``, with
        the 1D transit distance/c0 left out; zero after its last sample."""
        self._check(sample_interval, distance, direction)
        signal = np.asarray(signal, dtype=float)
        if signal.size == 0 or distance == 0.0:
            return signal.copy()
        pad = int(math.ceil(self.max_dispersive_shift(distance) / sample_interval))
        length = _odd_smooth_length(signal.size + pad + signal.size // 8 + 16)
        spectrum = np.fft.rfft(signal, length)
        normalised = (np.arange(1, spectrum.size) / (length * sample_interval)
                      * self.radius / self.bar_wave_speed)
        wavenumber, _ = self._wavenumber_at_frequency(normalised)
        # z (k - omega/c0) in table units; a forward travel multiplies by exp(-i phase)
        sign = -1.0 if direction == FORWARD else 1.0
        phase = sign * 2.0 * math.pi * (distance / self.radius) * (wavenumber - normalised)
        spectrum[1:] *= np.exp(1j * phase)
        return np.fft.irfft(spectrum, length)[:signal.size]

    def propagate_record(self, record, sample_interval: float, distance: float,
                         direction: str = FORWARD) -> np.ndarray:
        """propagate() of a record that goes on past its end: continued by holding its last
        value, then a raised-cosine taper to 0, each over the largest shift + 16 samples."""
        self._check(sample_interval, distance, direction)
        record = np.asarray(record, dtype=float)
        if record.size == 0 or distance == 0.0:
            return record.copy()
        span = int(math.ceil(self.max_dispersive_shift(distance) / sample_interval)) + 16
        last = record[-1]
        taper = last * 0.5 * (1.0 + np.cos(math.pi * np.arange(1, span + 1) / (span + 1)))
        continued = np.concatenate([record, np.full(span, last), taper])
        return self.propagate(continued, sample_interval, distance, direction)[:record.size]

    def continuation_reach(self, sample_interval: float, distance: float,
                           direction: str = FORWARD, tolerance: float = 1e-3) -> float:
        """How long before a record's end propagate_record()'s output still depends (by more
        than ``tolerance`` of a step) on what the record does after its end (s)."""
        if not (math.isfinite(tolerance) and tolerance > 0.0):
            raise ValueError("tolerance must be positive")
        self._check(sample_interval, distance, direction)
        if distance == 0.0:
            return 0.0
        span = int(math.ceil(self.max_dispersive_shift(distance) / sample_interval)) + 64
        step = np.concatenate([np.zeros(span), np.ones(span)])
        response = self.propagate_record(step, sample_interval, distance, direction)
        over = np.nonzero(np.abs(response[:span]) > tolerance)[0]
        first = int(over[0]) if over.size else span
        return (span - first) * sample_interval
