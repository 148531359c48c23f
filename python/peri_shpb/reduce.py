"""SHPB data reduction of a Brazilian-disc splitting test (Eqs. 2.1-2.3 of the study).

    P1 = A E (eps_i + eps_r),  P2 = A E eps_t,  P = (P1 + P2)/2,  sigma_ST = 2P/(pi D B)

with all three strains evaluated at the bar ends that touch the specimen. Strains are
tension positive, so a compressive load gives negative bar strains; forces are reported
with the opposite sign so that the loading of the specimen is a positive P. See
doc/peri_shpb_reduce.rst for the full description of each step.
"""

from __future__ import annotations

import dataclasses
import math
import subprocess
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Optional, Tuple

import numpy as np

from . import jsonio
from .data import ShpbTest, TestSet, TestSummary, is_test_directory, load_test
from .errors import DataFormatError, PeriShpbError, ReductionError
from .waves import (WaveSeparation, detect_pulse_foot, early_baseline, lowpass, moving_average,
                    record_baseline, separate_incident_reflected, shift_wave, uniform_interval)

REDUCED_FILE = "reduced.csv"
SUMMARY_JSON = "summary.json"
REDUCED_COLUMNS = ("time_s", "P1_N", "P2_N", "stress_MPa", "specimen_strain")
BATCH_SUMMARY_FILE = "tests.csv"
BATCH_REPORT_FILE = "batch.json"
# One line per test in a batch's tests.csv: the two columns of the summary format first.
BATCH_COLUMNS = ("test", "strain_rate_per_s", "peak_stress_MPa", "strain_rate_stderr_per_s",
                 "time_to_peak_s", "equilibrium_ratio_at_peak", "loading_rate_MPa_per_us",
                 "force_imbalance_rms", "transmitted_lag_s", "nominal_strain_rate_per_s")


LOADS = ("mean", "transmitted", "incident")
ALIGNMENTS = ("nominal", "measured")
# Bumped whenever a change of the method changes results; summary.json records it.
REDUCTION_VERSION = "2"


@dataclass(frozen=True)
class ReductionOptions:
    """Tunable choices of the reduction; the defaults are those documented."""

    threshold_fraction: float = 0.02          # pulse detection, relative to its peak
    window_lo: float = 0.10                   # strain-rate window, fraction of the
    window_hi: float = 0.90                   # peak stress (or strain at peak stress)
    window_basis: str = "stress"              # "stress": the loading branch between those
                                              # fractions of the peak splitting stress;
                                              # "strain": between those fractions of the
                                              # specimen strain at peak stress
    window_time_s: Optional[Tuple[float, float]] = None  # explicit window (record clock)
    equilibrium_guard_fraction: float = 0.05  # P1/P2 is NaN where |P2| < this * max|P2|
    remove_baseline: bool = True              # subtract each gauge's pre-trigger median
    smoothing_s: float = 0.0                  # centred moving average of every gauge over
                                              # this time before anything else (0: none)
    lowpass_Hz: Optional[float] = None        # zero-phase Butterworth low-pass of every
    lowpass_order: int = 4                    # gauge, cutoff and order (None: none)
    load: str = "mean"                        # P of Eq. 2.3: (P1+P2)/2, P2 or P1
    alignment: str = "nominal"                # travel times a/c0 from test.json, or
                                              # measured on the record (feet of the waves)
    align_tolerance: float = 0.025            # measured travel times may differ from
                                              # test.json's by this fraction at most
    dispersion: bool = False                  # Pochhammer-Chree correction of bar records
    passage_margin: float = 0.05              # first passage: arrival to (1 + this) times
                                              # the incident pulse duration after it

    def __post_init__(self):
        if not 0.0 < self.threshold_fraction < 0.5:
            raise ValueError("threshold_fraction must be between 0 and 0.5")
        if not 0.0 <= self.window_lo < self.window_hi <= 1.0:
            raise ValueError("strain-rate window needs 0 <= window_lo < window_hi <= 1")
        if self.window_basis not in ("stress", "strain"):
            raise ValueError("window_basis must be 'stress' or 'strain'")
        if self.window_time_s is not None and not self.window_time_s[0] < self.window_time_s[1]:
            raise ValueError("explicit strain-rate window needs start < end")
        if not self.smoothing_s >= 0.0:
            raise ValueError("smoothing_s must be >= 0")
        if self.lowpass_Hz is not None and not (math.isfinite(self.lowpass_Hz)
                                                and self.lowpass_Hz > 0.0):
            raise ValueError(f"lowpass_Hz is a cutoff frequency in Hz, > 0; got "
                             f"{self.lowpass_Hz!r}")
        if not (isinstance(self.lowpass_order, int) and 1 <= self.lowpass_order <= 10):
            raise ValueError(f"lowpass_order must be an integer from 1 to 10, got "
                             f"{self.lowpass_order!r}")
        if self.load not in LOADS:
            raise ValueError(f"load must be one of {', '.join(LOADS)}, got {self.load!r}")
        if self.alignment not in ALIGNMENTS:
            raise ValueError(f"alignment must be one of {', '.join(ALIGNMENTS)}, got "
                             f"{self.alignment!r}")
        if not 0.0 < self.align_tolerance < 0.5:
            raise ValueError(f"align_tolerance is a fraction between 0 and 0.5, got "
                             f"{self.align_tolerance!r}")
        if not (math.isfinite(self.passage_margin) and self.passage_margin >= 0.0):
            raise ValueError(f"passage_margin is a fraction of the pulse duration, >= 0; got "
                             f"{self.passage_margin!r}")

    def to_json_dict(self) -> dict:
        values = dataclasses.asdict(self)
        if self.window_time_s is not None:
            values["window_time_s"] = list(self.window_time_s)
        return values


@dataclass(frozen=True)
class BarAlignment:
    """How one bar's waves were moved to its specimen face."""

    travel_time_s: float               # gauge to face, as used
    nominal_travel_time_s: float       # a/c0 from test.json
    wave_speed_m_s: Optional[float]    # a / travel time (None for a gauge at the face)
    nominal_wave_speed_m_s: float

    def to_json_dict(self) -> dict:
        return {key: _finite_or_none(getattr(self, key))
                for key in ("travel_time_s", "nominal_travel_time_s", "wave_speed_m_s",
                            "nominal_wave_speed_m_s")}


@dataclass
class Reduction:
    """Everything the reduction computes; arrays are on the common time grid ``time_s``.

    ``time_s`` is the record clock of gauges.csv; at each of its instants the bar waves
    are those *at the specimen faces* (already shifted), so they line up with the
    specimen gauge, which needs no shift. Only the first passage of the waves
    (``first_passage_s``) is reduced: the reflected wave is zero after it, and the peak and
    the strain-rate window lie inside it.
    """

    time_s: np.ndarray
    incident_strain: np.ndarray      # eps_i at the incident-bar face
    reflected_strain: np.ndarray     # eps_r at the incident-bar face
    transmitted_strain: np.ndarray   # eps_t at the transmitted-bar face
    specimen_strain: np.ndarray
    P1_N: np.ndarray
    P2_N: np.ndarray
    load_N: np.ndarray
    stress_MPa: np.ndarray
    equilibrium_ratio: np.ndarray    # P1/P2, NaN where P2 is too small to divide by
    strain_rate_per_s: float
    strain_rate_window_s: Tuple[float, float]
    peak_stress_MPa: float
    peak_time_s: float
    incident_arrival_s: float        # foot of the incident wave at the specimen face
    time_to_peak_s: float
    equilibrium_ratio_at_peak: float
    incident_pulse_duration_s: float
    separation: WaveSeparation
    nominal_strain_rate_per_s: Optional[float] = None
    test_name: str = ""
    notes: list = field(default_factory=list)
    first_passage_s: Tuple[float, float] = (math.nan, math.nan)
    strain_rate_stderr_per_s: float = math.nan       # standard error of the fitted slope
    loading_rate_MPa_per_us: float = math.nan        # stress slope on the loading branch
    loading_branch_s: Tuple[float, float] = (math.nan, math.nan)
    force_imbalance_rms: float = math.nan            # RMS(P1-P2)/RMS((P1+P2)/2) on it
    transmitted_lag_s: float = math.nan              # fitted lag of P2 behind P1 on it
    alignment: dict = field(default_factory=dict)    # {"incident_bar": BarAlignment, ...}
    options: ReductionOptions = field(default_factory=lambda: ReductionOptions())
    specimen_geometry_m: Tuple[float, float] = (math.nan, math.nan)   # D, B of Eq. 2.3
    specimen_flat_angle_deg: float | None = None     # loading angle 2 alpha of a flattened disc


def _finite_or_none(value):
    return None if value is None or not math.isfinite(value) else float(value)


def interface_forces(incident, reflected, transmitted, area_m2, youngs_modulus_Pa,
                     transmitted_area_m2=None, transmitted_youngs_modulus_Pa=None):
    """Eq. 2.1 with compression-positive forces: returns (P1, P2) in N. The transmitted
    bar's area and modulus default to the incident bar's."""
    axial_stiffness = area_m2 * youngs_modulus_Pa
    transmitted_stiffness = (
        (area_m2 if transmitted_area_m2 is None else transmitted_area_m2)
        * (youngs_modulus_Pa if transmitted_youngs_modulus_Pa is None
           else transmitted_youngs_modulus_Pa))
    # "+ 0.0" turns the -0.0 of the quiet parts into 0.0, which reads better in reduced.csv.
    p1 = -axial_stiffness * (np.asarray(incident) + np.asarray(reflected)) + 0.0
    p2 = -transmitted_stiffness * np.asarray(transmitted) + 0.0
    return p1, p2


def flattened_disc_factor(loading_angle_deg: float | None) -> float:
    """The centre tensile stress of a disc loaded over an arc 2 alpha, in units of 2P/(pi D B):
    Hondros's solution for a uniform radial pressure on the arc, (sin 2 alpha - alpha) / alpha,
    which is 1 for a line load (alpha -> 0) and falls as 1 - 4 alpha^2 / 3. For a flattened
    disc the arc is the one its flats subtend."""
    alpha = 0.5 * math.radians(loading_angle_deg or 0.0)
    if alpha < 1e-6:
        return 1.0 - 4.0 * alpha * alpha / 3.0
    return (math.sin(2.0 * alpha) - alpha) / alpha


def splitting_stress_MPa(load_N, specimen_diameter_m, specimen_thickness_m,
                         flat_angle_deg: float | None = None):
    """Eq. 2.3, sigma_ST = 2P/(pi D B), in MPa; for a flattened disc of loading angle
    2 alpha = flat_angle_deg, times flattened_disc_factor."""
    return (2.0 * np.asarray(load_N) / (math.pi * specimen_diameter_m * specimen_thickness_m)
            / 1e6 * flattened_disc_factor(flat_angle_deg))


def equilibrium_ratio(p1, p2, guard_fraction: float = 0.05):
    """P1/P2, NaN wherever |P2| < guard_fraction * max|P2| (no meaningful ratio there)."""
    p1 = np.asarray(p1, dtype=float)
    p2 = np.asarray(p2, dtype=float)
    usable = np.abs(p2) >= guard_fraction * np.max(np.abs(p2))
    ratio = np.full(p2.shape, np.nan)
    np.divide(p1, p2, out=ratio, where=usable & (p2 != 0.0))
    return ratio


def refine_peak(time_s, values):
    """(time, value) of the maximum, refined by a parabola through its 3 samples.

    The refinement removes the up-to-half-sample quantisation of the peak time, which
    would otherwise be a visible share of the time to peak at coarse sampling.
    """
    i = int(np.nanargmax(values))
    if 0 < i < len(values) - 1:
        t3, v3 = time_s[i - 1:i + 2], values[i - 1:i + 2]
        curvature, slope, offset = np.polyfit(t3 - t3[1], v3, 2)
        if curvature < 0.0:
            dt = -slope / (2.0 * curvature)
            if t3[0] - t3[1] <= dt <= t3[2] - t3[1]:
                return float(t3[1] + dt), float(offset - slope ** 2 / (4.0 * curvature))
    return float(time_s[i]), float(values[i])


def loading_branch(time_s, stress_MPa, peak_time_s, lo: float, hi: float,
                   start_s: float = -math.inf) -> np.ndarray:
    """Indices of the loading branch: the samples from ``start_s`` up to the peak time whose
    stress lies between lo and hi of the peak, going back from the peak to the last sample
    below lo (so a later rise after a dip is the branch, not an earlier one)."""
    time_s = np.asarray(time_s, dtype=float)
    stress = np.asarray(stress_MPa, dtype=float)
    before_peak = np.nonzero((time_s <= peak_time_s) & (time_s >= start_s))[0]
    if before_peak.size == 0:
        return before_peak
    peak = float(np.max(stress[before_peak]))
    below = before_peak[stress[before_peak] < lo * peak]
    first = int(below[-1]) + 1 if below.size else int(before_peak[0])
    branch = np.arange(first, int(before_peak[-1]) + 1)
    return branch[stress[branch] <= hi * peak]


def _strain_rate_window(time_s, strain, peak_time_s, options: ReductionOptions, stress_MPa,
                        start_s: float):
    """(indices of the strain-rate window, its description); see fit_strain_rate."""
    if options.window_time_s is not None:
        start, end = options.window_time_s
        chosen = np.nonzero((time_s >= start) & (time_s <= end))[0]
        return chosen, f"explicit window {start:g} s to {end:g} s"
    strain_at_peak = float(np.interp(peak_time_s, time_s, strain))
    if options.window_basis == "stress":
        if strain_at_peak <= 0.0:
            raise ReductionError(
                "specimen strain at peak stress is not tensile: the gauge must read the "
                "tension direction (tension positive)")
        if stress_MPa is None:
            raise ValueError("the stress basis needs the splitting stress")
        chosen = loading_branch(time_s, stress_MPa, peak_time_s, options.window_lo,
                                options.window_hi, start_s)
        return chosen, (f"window {options.window_lo:.0%}-{options.window_hi:.0%} of the peak "
                        "stress on the loading branch")
    if strain_at_peak <= 0.0:
        raise ReductionError(
            f"specimen strain at peak stress is {strain_at_peak:.3g} (not tensile): the "
            "strain-rate window is defined on a positive (tension-positive) specimen strain")
    before_peak = np.nonzero((time_s <= peak_time_s) & (time_s >= start_s))[0]
    low = before_peak[strain[before_peak] < options.window_lo * strain_at_peak]
    first = int(low[-1]) + 1 if low.size else int(before_peak[0])
    above = np.nonzero(strain[first:] > options.window_hi * strain_at_peak)[0]
    last = first + int(above[0]) - 1 if above.size else int(before_peak[-1])
    last = min(last, int(before_peak[-1]))  # never past the peak, even for window_hi = 1
    chosen = np.arange(first, last + 1)
    return chosen, (f"window {options.window_lo:.0%}-{options.window_hi:.0%} of the specimen "
                    "strain at peak stress")


def fit_strain_rate_with_error(time_s, specimen_strain, peak_time_s, options: ReductionOptions,
                               stress_MPa=None, start_s: float = -math.inf):
    """fit_strain_rate plus the slope's standard error: (rate, stderr, (t_start, t_end)).

    The slope and its standard error are scipy.stats.linregress's (ordinary least squares;
    the error assumes independent residuals, which a low-pass-filtered or smoothed gauge
    does not have: there it is a lower bound)."""
    from scipy.stats import linregress

    time_s = np.asarray(time_s, dtype=float)
    strain = np.asarray(specimen_strain, dtype=float)
    chosen, where = _strain_rate_window(time_s, strain, peak_time_s, options, stress_MPa,
                                        start_s)
    if chosen.size < 3:
        raise ReductionError(f"strain-rate {where} holds {chosen.size} samples, need at least 3")
    fit = linregress(time_s[chosen], strain[chosen])
    return (float(fit.slope), float(fit.stderr),
            (float(time_s[chosen[0]]), float(time_s[chosen[-1]])))


def fit_strain_rate(time_s, specimen_strain, peak_time_s, options: ReductionOptions,
                    stress_MPa=None):
    """Least-squares slope of specimen strain vs time; returns (rate, (t_start, t_end)).

    Default window (basis "stress", the linear part of Fig. 5 of the study): the loading
    branch, i.e. the samples before the peak-stress time whose splitting stress lies between
    window_lo and window_hi of the peak. It is unaffected by what the gauge reads once a
    crack crosses it at failure. Basis "strain": the samples before the peak-stress time,
    from the last one below window_lo * eps_peak up to the first one above window_hi *
    eps_peak (exclusive at both ends), eps_peak being the specimen strain at the peak-stress
    time. An explicit time window overrides both.
    """
    rate, _, window = fit_strain_rate_with_error(time_s, specimen_strain, peak_time_s, options,
                                                 stress_MPa)
    return rate, window


def fit_transmitted_lag(time_s, p1, p2, branch, max_lag_s: float) -> float:
    """Least-squares time lag of P2 behind P1 on the loading branch: the delta minimising
    sum (P1(t) - s P2(t + delta))^2 over the branch, the scale s fitted with it (so an
    imbalance of the amplitudes does not bias the lag). Sample-step scan, then bounded
    refinement (scipy.optimize.minimize_scalar)."""
    from scipy.optimize import minimize_scalar

    time_s = np.asarray(time_s, dtype=float)
    t, target = time_s[branch], np.asarray(p1, dtype=float)[branch]
    p2 = np.asarray(p2, dtype=float)
    if t.size < 3 or not max_lag_s > 0.0:
        return math.nan

    def misfit(lag):
        moved = np.interp(t + lag, time_s, p2)
        norm = float(moved @ moved)
        if norm == 0.0:
            return float(target @ target)
        return float(target @ target - (target @ moved) ** 2 / norm)

    sample = float(np.median(np.diff(time_s)))
    # the scan is at the sample step, but at most MAX_LAG_SCAN lags (a GS/s record would
    # have tens of thousands); the bounded refinement then places the lag to 1e-4 sample
    step = max(sample, 2.0 * max_lag_s / MAX_LAG_SCAN)
    lags = np.arange(-max_lag_s, max_lag_s + 0.5 * step, step)
    best = float(lags[int(np.argmin([misfit(lag) for lag in lags]))])
    refined = minimize_scalar(misfit, bounds=(max(best - step, -max_lag_s),
                                              min(best + step, max_lag_s)),
                              method="bounded", options={"xatol": 1e-4 * sample})
    return float(refined.x)


MAX_LAG_SCAN = 2000


# A foot is placed to a small fraction of a microsecond only where the wave rises from it:
# with the slope at the foot below this fraction of the mean rise over the fitted edge (a
# reflected wave that starts flat, 0.55 on a 290 MPa synthetic test) it is 0.2 us off or
# worse, as much as the misalignment it is meant to correct.
MIN_FOOT_SLOPE_RATIO = 0.6


def _check_foot(foot, what):
    if not foot.foot_slope_ratio >= MIN_FOOT_SLOPE_RATIO:
        raise ReductionError(
            f"measured alignment: the {what} starts flat (its slope at the foot is "
            f"{foot.foot_slope_ratio:.2f} of its mean rise, below {MIN_FOOT_SLOPE_RATIO}), so its "
            "foot cannot be placed to a fraction of a microsecond; a specimen stiff against "
            "the bars reflects little at first. Use --align nominal")


def _measured_travel_times(time_s, incident, reflected, transmitted, nominal_i, nominal_t,
                           passage_s, options: ReductionOptions):
    """Gauge-to-face travel times of the two bars from the feet of the waves (gauge clock):
    the reflected wave's foot comes 2 a_i/c0 after the incident's; the transmitted wave's
    foot a_t/c0 after the incident's arrival at the face. Returns (incident foot, d_i, d_t)."""
    threshold = options.threshold_fraction
    tolerance = options.align_tolerance
    # Curved feet (a parabola through each rising edge): the reflected and transmitted
    # waves bend from their feet, and the travel times need them to well under 1 us.
    incident = detect_pulse_foot(time_s, incident, nominal_i, threshold, what="incident wave",
                                 curved=True)
    _check_foot(incident, "incident wave")
    incident_foot = incident.foot_time_s
    # only the first passage: the reflected wave from its earliest to its latest arrival
    latest = incident_foot + 2.0 * nominal_i * (1.0 + tolerance) + passage_s
    first_pass = np.where(time_s <= latest, reflected, 0.0)
    reflected = detect_pulse_foot(time_s, first_pass, passage_s, threshold,
                                  what="reflected wave", curved=True)
    _check_foot(reflected, "reflected wave at the incident gauge")
    reflected_foot = reflected.foot_time_s
    travel_i = 0.5 * (reflected_foot - incident_foot)
    deviation = travel_i / nominal_i - 1.0
    if abs(deviation) > tolerance:
        raise ReductionError(
            f"measured alignment: the reflected wave's foot at the incident gauge comes "
            f"{2 * travel_i * 1e6:.4g} us after the incident wave's, a gauge-to-specimen travel "
            f"time of {travel_i * 1e6:.4g} us against {nominal_i * 1e6:.4g} us from test.json "
            f"({deviation:+.1%}, more than the {tolerance:.1%} allowed): either the reflected "
            f"wave has no clear foot (it starts with the incident wave's sign) or "
            f"incident_gauge_distance_m or the bar properties of test.json are wrong; use "
            f"--align nominal, or a wider --align-tolerance")
    arrival = incident_foot + travel_i
    if nominal_t == 0.0:
        return incident_foot, travel_i, 0.0
    latest = arrival + nominal_t * (1.0 + tolerance) + passage_s
    transmitted = detect_pulse_foot(time_s, np.where(time_s <= latest, transmitted, 0.0),
                                    passage_s, threshold, what="transmitted gauge", curved=True)
    _check_foot(transmitted, "transmitted wave")
    transmitted_foot = transmitted.foot_time_s
    travel_t = transmitted_foot - arrival
    deviation = travel_t / nominal_t - 1.0
    if abs(deviation) > tolerance:
        raise ReductionError(
            f"measured alignment: the transmitted wave's foot comes {travel_t * 1e6:.4g} us "
            f"after the incident wave reaches the specimen, against {nominal_t * 1e6:.4g} us "
            f"from test.json ({deviation:+.1%}, more than the {tolerance:.1%} allowed): check "
            f"transmitted_gauge_distance_m and the transmitted bar's properties, or use "
            f"--align nominal, or a wider --align-tolerance")
    return incident_foot, travel_i, travel_t


def _dispersion_correction(bar, what):
    from .dispersion import PochhammerChreeDispersion

    if bar.poisson_ratio is None:
        raise ReductionError(
            f"the dispersion correction needs the {what}'s Poisson's ratio: test.json key "
            f"'bar_poisson_ratio' (or '{what.replace(' ', '_')}_poisson_ratio'), a number "
            f"between -1 and 0.5 (0.29 for steel)")
    return PochhammerChreeDispersion(bar.poisson_ratio, 0.5 * bar.diameter_m,
                                     bar.wave_speed_m_s)


def reduce_test(test: ShpbTest, options: Optional[ReductionOptions] = None) -> Reduction:
    """Reduce one SHPB test: filter, separate, correct dispersion, align, shift, Eqs. 2.1-2.3,
    equilibrium, peak and strain rate within the first passage of the waves."""
    from .dispersion import BACKWARD, FORWARD

    options = options or ReductionOptions()
    setup = test.setup
    incident_bar, transmitted_bar = setup.incident_bar, setup.transmitted_bar
    c0 = incident_bar.wave_speed_m_s
    c0_t = transmitted_bar.wave_speed_m_s
    nominal_i = setup.incident_gauge_distance_m / c0
    nominal_t = setup.transmitted_gauge_distance_m / c0_t
    time_s = test.time_s
    incident_gauge = np.asarray(test.incident_bar_strain, dtype=float)
    transmitted_gauge = np.asarray(test.transmitted_bar_strain, dtype=float)
    specimen_gauge = np.asarray(test.specimen_strain, dtype=float)
    gauges = (incident_gauge, transmitted_gauge, specimen_gauge)
    notes = []
    if "V" in test.signal_units:
        notes.append("converted from volts: " + ", ".join(
            name for name, unit in zip(("incident", "transmitted", "specimen"),
                                       test.signal_units) if unit == "V"))
    if options.lowpass_Hz is not None:
        gauges = tuple(lowpass(time_s, g, options.lowpass_Hz, options.lowpass_order)
                       for g in gauges)
    if options.smoothing_s > 0:
        gauges = tuple(moving_average(time_s, g, options.smoothing_s) for g in gauges)
    incident_gauge, transmitted_gauge, specimen_gauge = gauges

    def separate(signal):
        return separate_incident_reflected(time_s, signal, setup.incident_gauge_distance_m, c0,
                                           options.threshold_fraction)

    if options.remove_baseline:
        rough_offset = early_baseline(time_s, incident_gauge)
        separation = separate(incident_gauge - rough_offset)
        # Every gauge is still at rest before the incident foot reaches the incident gauge.
        quiet_until = separation.foot.foot_time_s
        offsets = [record_baseline(signal, time_s, quiet_until)
                   for signal in (incident_gauge, transmitted_gauge, specimen_gauge)]
        if any(offsets):
            incident_gauge = incident_gauge - offsets[0]
            transmitted_gauge = transmitted_gauge - offsets[1]
            specimen_gauge = specimen_gauge - offsets[2]
            notes.append("baseline offsets removed: " + ", ".join(f"{o:.3g}" for o in offsets))
    # (Again) on the corrected signal: the detection threshold is relative to zero.
    separation = separate(incident_gauge)
    incident_wave, reflected_wave = separation.incident, separation.reflected
    transmitted_wave = transmitted_gauge

    if options.dispersion:
        # Each wave, still on the gauge clock, is given (incident: forward, gauge to face) or
        # relieved of (reflected, transmitted: backward, face to gauge) the dispersion of its
        # travel; the 1D transit a/c0 is left to the shift below, as in fix shpb/bar.
        interval = uniform_interval(time_s, "the dispersion correction")
        bar_i = _dispersion_correction(incident_bar, "incident bar")
        bar_t = _dispersion_correction(transmitted_bar, "transmitted bar")
        a_i, a_t = setup.incident_gauge_distance_m, setup.transmitted_gauge_distance_m
        incident_wave = bar_i.propagate_record(incident_wave, interval, a_i, FORWARD)
        reflected_wave = bar_i.propagate_record(reflected_wave, interval, a_i, BACKWARD)
        transmitted_wave = bar_t.propagate_record(transmitted_wave, interval, a_t, BACKWARD)
        notes.append("Pochhammer-Chree dispersion corrected over the gauge distances")

    passage = separation.pulse_duration_s * (1.0 + options.passage_margin)
    if options.alignment == "measured":
        incident_foot, delay_incident, delay_transmitted = _measured_travel_times(
            time_s, incident_wave, reflected_wave, transmitted_wave, nominal_i, nominal_t,
            passage, options)
    else:
        incident_foot = separation.foot.foot_time_s
        delay_incident, delay_transmitted = nominal_i, nominal_t
    alignment = {
        "incident_bar": BarAlignment(
            delay_incident, nominal_i,
            setup.incident_gauge_distance_m / delay_incident if delay_incident > 0 else None, c0),
        "transmitted_bar": BarAlignment(
            delay_transmitted, nominal_t,
            setup.transmitted_gauge_distance_m / delay_transmitted if delay_transmitted > 0
            else None, c0_t),
    }

    # Common grid: the specimen-gauge samples for which every shifted wave is recorded.
    last_valid = time_s[-1] - max(delay_incident, delay_transmitted)
    on_grid = time_s <= last_valid
    if on_grid.sum() < 3:
        raise ReductionError("the record is shorter than the gauge-to-specimen travel time")
    grid = time_s[on_grid]
    arrival = incident_foot + delay_incident
    first_passage = (arrival, arrival + passage)
    incident = shift_wave(time_s, incident_wave, +delay_incident, grid)
    reflected = shift_wave(time_s, reflected_wave, -delay_incident, grid)
    # The reflected window ends with the first passage: what the incident gauge records
    # later is the wave's second pass (2L/c0 after the first), not this loading's reflection.
    reflected = np.where(grid > first_passage[1], 0.0, reflected)
    transmitted = shift_wave(time_s, transmitted_wave, -delay_transmitted, grid)
    specimen = specimen_gauge[on_grid]

    p1, p2 = interface_forces(incident, reflected, transmitted, incident_bar.area_m2,
                              incident_bar.youngs_modulus_Pa, transmitted_bar.area_m2,
                              transmitted_bar.youngs_modulus_Pa)
    load = {"mean": 0.5 * (p1 + p2), "transmitted": p2, "incident": p1}[options.load]  # Eq 2.2
    stress = splitting_stress_MPa(load, setup.specimen_diameter_m, setup.specimen_thickness_m,
                                  setup.specimen_flat_angle_deg)
    ratio = equilibrium_ratio(p1, p2, options.equilibrium_guard_fraction)

    in_passage = np.nonzero((grid >= first_passage[0]) & (grid <= first_passage[1]))[0]
    if in_passage.size < 3:
        raise ReductionError(
            f"the record ends {(grid[-1] - arrival) * 1e6:.4g} us after the incident wave "
            "reaches the specimen: too early to hold its first passage")
    peak_time, peak_stress = refine_peak(grid[in_passage], stress[in_passage])
    p1_peak = float(np.interp(peak_time, grid, p1))
    p2_peak = float(np.interp(peak_time, grid, p2))
    # no ratio where P2 is (near) zero, including a record whose P2 is zero throughout
    ratio_at_peak = (p1_peak / p2_peak
                     if abs(p2_peak) > 0.0
                     and abs(p2_peak) >= options.equilibrium_guard_fraction * np.max(np.abs(p2))
                     else math.nan)
    rate, rate_error, window = fit_strain_rate_with_error(grid, specimen, peak_time, options,
                                                          stress, start_s=first_passage[0])

    # Loading-branch measures, on the stress basis whatever the strain-rate window is.
    from scipy.stats import linregress

    branch = loading_branch(grid, stress, peak_time, options.window_lo, options.window_hi,
                            first_passage[0])
    if branch.size >= 3:
        loading_rate = float(linregress(grid[branch], stress[branch]).slope) * 1e-6
        mean_force = 0.5 * (p1[branch] + p2[branch])
        imbalance = float(np.sqrt(np.mean((p1[branch] - p2[branch]) ** 2))
                          / np.sqrt(np.mean(mean_force ** 2)))
        lag = fit_transmitted_lag(grid, p1, p2, branch, 0.5 * (peak_time - arrival))
        branch_span = (float(grid[branch[0]]), float(grid[branch[-1]]))
    else:
        loading_rate = imbalance = lag = math.nan
        branch_span = (math.nan, math.nan)

    return Reduction(
        time_s=grid, incident_strain=incident, reflected_strain=reflected,
        transmitted_strain=transmitted, specimen_strain=specimen,
        P1_N=p1, P2_N=p2, load_N=load, stress_MPa=stress, equilibrium_ratio=ratio,
        strain_rate_per_s=rate, strain_rate_window_s=window,
        peak_stress_MPa=peak_stress, peak_time_s=peak_time, incident_arrival_s=arrival,
        time_to_peak_s=peak_time - arrival, equilibrium_ratio_at_peak=ratio_at_peak,
        incident_pulse_duration_s=separation.pulse_duration_s, separation=separation,
        nominal_strain_rate_per_s=setup.strain_rate_per_s, test_name=test.name, notes=notes,
        first_passage_s=(float(first_passage[0]), float(first_passage[1])),
        strain_rate_stderr_per_s=rate_error, loading_rate_MPa_per_us=loading_rate,
        loading_branch_s=branch_span, force_imbalance_rms=imbalance, transmitted_lag_s=lag,
        alignment=alignment, options=options,
        specimen_geometry_m=(setup.specimen_diameter_m, setup.specimen_thickness_m),
        specimen_flat_angle_deg=setup.specimen_flat_angle_deg,
    )


@lru_cache(maxsize=1)
def source_version() -> Optional[str]:
    """``git describe`` of the checkout the package runs from (None outside one)."""
    try:
        run = subprocess.run(["git", "describe", "--always", "--dirty", "--tags"],
                             cwd=Path(__file__).resolve().parent, capture_output=True,
                             text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return run.stdout.strip() or None if run.returncode == 0 else None


def summary_dict(reduction: Reduction) -> dict:
    """The scalar results, JSON-ready (NaN becomes null), then how they were obtained."""
    summary = {
        "strain_rate_per_s": _finite_or_none(reduction.strain_rate_per_s),
        "peak_stress_MPa": _finite_or_none(reduction.peak_stress_MPa),
        "time_to_peak_s": _finite_or_none(reduction.time_to_peak_s),
        "equilibrium_ratio_at_peak": _finite_or_none(reduction.equilibrium_ratio_at_peak),
        "peak_time_s": _finite_or_none(reduction.peak_time_s),
        "incident_arrival_s": _finite_or_none(reduction.incident_arrival_s),
        "strain_rate_window_s": [float(t) for t in reduction.strain_rate_window_s],
    }
    if reduction.nominal_strain_rate_per_s is not None:
        summary["nominal_strain_rate_per_s"] = float(reduction.nominal_strain_rate_per_s)
    summary.update({
        "strain_rate_stderr_per_s": _finite_or_none(reduction.strain_rate_stderr_per_s),
        "loading_rate_MPa_per_us": _finite_or_none(reduction.loading_rate_MPa_per_us),
        "force_imbalance_rms": _finite_or_none(reduction.force_imbalance_rms),
        "transmitted_lag_s": _finite_or_none(reduction.transmitted_lag_s),
        "loading_branch_s": [_finite_or_none(t) for t in reduction.loading_branch_s],
        "first_passage_s": [_finite_or_none(t) for t in reduction.first_passage_s],
        "incident_pulse_duration_s": _finite_or_none(reduction.incident_pulse_duration_s),
        "alignment": {"method": reduction.options.alignment,
                      **{bar: a.to_json_dict() for bar, a in reduction.alignment.items()}},
        "notes": list(reduction.notes),
        "options": reduction.options.to_json_dict(),
        "version": {"reduction": REDUCTION_VERSION, "source": source_version()},
    })
    return summary


def write_reduction(reduction: Reduction, directory) -> Tuple[Path, Path]:
    """Write reduced.csv and summary.json into ``directory`` (created if needed)."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    csv_path = directory / REDUCED_FILE
    json_path = directory / SUMMARY_JSON
    table = np.column_stack([reduction.time_s, reduction.P1_N, reduction.P2_N,
                             reduction.stress_MPa, reduction.specimen_strain])
    np.savetxt(csv_path, table, fmt="%.10e", delimiter=",", header=",".join(REDUCED_COLUMNS),
               comments="")
    json_path.write_text(jsonio.dumps(summary_dict(reduction), indent=2) + "\n", encoding="utf-8")
    return csv_path, json_path


def summarise_test_set(test_set: TestSet,
                       options: Optional[ReductionOptions] = None) -> TestSummary:
    """One (strain rate, peak stress) point per test: the tests.csv rows first, then each
    test directory reduced with ``options`` (the input of a rate-dependence study)."""
    reductions = [reduce_test(test, options) for test in test_set.tests]
    rates = [r.strain_rate_per_s for r in reductions]
    peaks = [r.peak_stress_MPa for r in reductions]
    if test_set.summary is not None:
        rates = list(test_set.summary.strain_rate_per_s) + rates
        peaks = list(test_set.summary.peak_stress_MPa) + peaks
    return TestSummary(strain_rate_per_s=np.array(rates, dtype=float),
                       peak_stress_MPa=np.array(peaks, dtype=float), path=test_set.path)


@dataclass
class BatchReport:
    """What reduce_batch did: a summary row per reduced test, (name, message) per failure."""

    rows: list
    failures: list
    csv_path: Path


def reduce_batch(data_dir, out_dir, options: Optional[ReductionOptions] = None,
                 write=write_reduction) -> BatchReport:
    """Reduce every test directory of ``data_dir`` into ``out_dir/<test>/`` (``write``) and
    write ``out_dir/tests.csv`` (BATCH_COLUMNS) and ``out_dir/batch.json``. A test that fails
    to load or reduce is reported and skipped, so one bad record does not stop a campaign."""
    import csv

    data_dir, out_dir = Path(data_dir), Path(out_dir)
    if not data_dir.is_dir():
        raise DataFormatError(f"{data_dir}: test set directory does not exist")
    directories = [sub for sub in sorted(data_dir.iterdir()) if is_test_directory(sub)]
    if not directories:
        raise DataFormatError(f"{data_dir}: no test directories (sub-directories holding "
                              "gauges.csv and test.json)")
    options = options or ReductionOptions()
    out_dir.mkdir(parents=True, exist_ok=True)
    rows, failures = [], []
    for directory in directories:
        try:
            reduction = reduce_test(load_test(directory), options)
        except PeriShpbError as err:
            failures.append((directory.name, str(err)))
            continue
        write(reduction, out_dir / directory.name)
        summary = summary_dict(reduction)
        rows.append({"test": directory.name,
                     **{key: summary.get(key) for key in BATCH_COLUMNS[1:]}})
    csv_path = out_dir / BATCH_SUMMARY_FILE
    with open(csv_path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(BATCH_COLUMNS)
        for row in rows:
            writer.writerow(["" if row[key] is None else
                             (row[key] if key == "test" else f"{row[key]:.10g}")
                             for key in BATCH_COLUMNS])
    (out_dir / BATCH_REPORT_FILE).write_text(jsonio.dumps({
        "data": str(data_dir), "reduced": [row["test"] for row in rows],
        "failed": [{"test": name, "error": message} for name, message in failures],
        "options": options.to_json_dict(),
        "version": {"reduction": REDUCTION_VERSION, "source": source_version()},
    }, indent=2) + "\n", encoding="utf-8")
    return BatchReport(rows=rows, failures=failures, csv_path=csv_path)
