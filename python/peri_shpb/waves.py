"""One-dimensional bar-wave bookkeeping: pulse detection, separation and time shifting.

Non-dispersive theory: a gauge at distance ``a`` from the bar end that touches the
specimen (the *face*) records

    eps_gauge(t) = eps_i_face(t + a/c0) + eps_r_face(t - a/c0)

so a wave recorded at the gauge reaches the face a/c0 later (incident) or left it a/c0
earlier (reflected, transmitted). The incident and reflected waves are separated in time
at a single gauge; that needs the incident pulse to be shorter than the 2a/c0 it takes
the first reflection to come back to the gauge, which is checked.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from .errors import ReductionError

# The pre-trigger baseline is only trusted when it holds at least this many samples;
# with fewer, its median would be dominated by a handful of noisy values.
MIN_BASELINE_SAMPLES = 16
CURVED_FOOT_ORDER = 3             # a cubic through the rising edge (curved=True)
CURVED_FOOT_FIT_HI = 0.25         # ... between the threshold and this fraction of the peak


def bar_wave_speed(youngs_modulus_Pa: float, density_kg_m3: float) -> float:
    """1D longitudinal wave speed c0 = sqrt(E/rho), m/s."""
    return math.sqrt(youngs_modulus_Pa / density_kg_m3)


def bar_area(diameter_m: float) -> float:
    """Cross-section of a round bar, A = pi d^2 / 4, m^2."""
    return math.pi * diameter_m ** 2 / 4.0


@dataclass(frozen=True)
class PulseFoot:
    """Where the first pulse of a gauge record starts, peaks and ends (indices into time)."""

    foot_time_s: float      # back-extrapolated start of the pulse
    threshold_index: int    # first sample of the contiguous above-threshold rising edge
    peak_index: int
    end_index: int          # first sample after the peak back below threshold (-1: none)
    polarity: float         # -1.0 for a compressive (tension-positive) pulse
    peak_magnitude: float
    threshold_fraction: float
    # slope of the fitted edge at the foot over its mean slope from the foot up to the fit's
    # top: 1 for a straight edge, near 0 for one that starts flat (a foot hard to place)
    foot_slope_ratio: float = math.nan


def _first_true(mask: np.ndarray) -> int:
    """Index of the first True, or -1: np.argmax alone cannot tell 'index 0' from 'none'."""
    return int(np.argmax(mask)) if mask.any() else -1


def detect_pulse_foot(time_s, signal, search_span_s: float, threshold_fraction: float = 0.02,
                      foot_fit_hi_fraction: float = 0.2, what: str = "incident gauge",
                      curved: bool = False) -> PulseFoot:
    """Locate the first pulse in ``signal`` (already baseline-corrected).

    Robust to noise in three ways: the pulse is first found at 50% of the record's
    largest magnitude (no noise spike gets there); its own peak is then taken within
    ``search_span_s`` after that point; and the threshold crossing is searched
    *backwards* from that peak, so isolated noise spikes before the pulse cannot
    trigger it. The foot is the zero of a least-squares line through the rising edge
    between ``threshold_fraction`` and ``foot_fit_hi_fraction`` of the peak, because the
    threshold crossing itself is late by a fixed fraction of the rise time. ``curved``: the
    root of a cubic through the edge up to CURVED_FOOT_FIT_HI of the peak instead (the
    measured alignment's feet, where an edge that bends matters).
    """
    time_s = np.asarray(time_s, dtype=float)
    signal = np.asarray(signal, dtype=float)
    magnitude = np.abs(signal)
    record_peak = magnitude.max()
    if record_peak <= 0.0:
        raise ReductionError(f"the {what} signal is identically zero")

    rough = _first_true(magnitude >= 0.5 * record_peak)
    polarity = 1.0 if signal[rough] > 0.0 else -1.0
    aligned = polarity * signal  # the pulse is positive in this copy

    in_span = np.nonzero((time_s >= time_s[rough]) & (time_s <= time_s[rough] + search_span_s))[0]
    peak_index = int(in_span[np.argmax(aligned[in_span])])
    peak = aligned[peak_index]
    threshold = threshold_fraction * peak

    below_before_peak = np.nonzero(aligned[: peak_index + 1] < threshold)[0]
    if below_before_peak.size == 0:
        raise ReductionError(
            f"the {what} record starts after the {what.split()[0]} pulse has arrived: "
            "a pre-trigger part below the detection threshold is needed")
    threshold_index = int(below_before_peak[-1]) + 1

    end_after_peak = _first_true(aligned[peak_index:] < threshold)
    end_index = peak_index + end_after_peak if end_after_peak >= 0 else -1

    if curved:
        foot_fit_hi_fraction = max(foot_fit_hi_fraction, CURVED_FOOT_FIT_HI)
    foot_time, slope_ratio = _extrapolate_foot(time_s, aligned, threshold_index, peak_index,
                                               threshold, foot_fit_hi_fraction * peak, curved)
    return PulseFoot(foot_time_s=foot_time, threshold_index=threshold_index,
                     peak_index=peak_index, end_index=end_index, polarity=polarity,
                     peak_magnitude=float(peak), threshold_fraction=threshold_fraction,
                     foot_slope_ratio=slope_ratio)


def _extrapolate_foot(time_s, aligned, threshold_index, peak_index, lo_level, hi_level,
                      curved=False):
    edge = np.arange(threshold_index, peak_index + 1)
    edge = edge[aligned[edge] <= hi_level]
    if curved and edge.size >= 4:
        # A cubic through the edge: its root next to the threshold crossing is the foot of
        # an edge that bends (a reflected wave, a quarter-sine force), where a line's zero
        # is off by a good part of a microsecond (0.7 us on the reflected wave of a 230 MPa
        # synthetic test; 0.02 us with the cubic).
        t_ref = time_s[threshold_index]
        coefficients = np.polyfit(time_s[edge] - t_ref, aligned[edge], CURVED_FOOT_ORDER)
        roots = np.roots(coefficients)
        roots = roots[np.isreal(roots)].real
        earliest = time_s[0] - t_ref
        roots = roots[(roots <= 0.0) & (roots >= earliest)]
        if roots.size:
            root = roots.max()
            top = time_s[edge[-1]] - t_ref
            mean_slope = np.polyval(coefficients, top) / (top - root)
            return (float(t_ref + root),
                    float(np.polyval(np.polyder(coefficients), root) / mean_slope))
    if edge.size >= 2:
        slope, intercept = np.polyfit(time_s[edge], aligned[edge], 1)
        if slope > 0.0:
            foot = -intercept / slope
            # Never later than the first above-threshold sample, never before the record.
            return float(np.clip(foot, time_s[0], time_s[threshold_index])), 1.0
    # Too steep an edge to fit (or noise made the slope useless): the last sample below
    # threshold is the latest time at which the pulse can have started.
    return float(time_s[threshold_index - 1]), math.nan


def record_baseline(signal, time_s, before_time_s: float) -> float:
    """Zero offset of a gauge: median of the samples recorded before ``before_time_s``.

    The median ignores the few samples of a pulse foot that a slightly late
    ``before_time_s`` may let in. Returns 0 when the pre-trigger part is too short.
    """
    quiet = np.asarray(signal)[np.asarray(time_s) < before_time_s]
    return float(np.median(quiet)) if quiet.size >= MIN_BASELINE_SAMPLES else 0.0


def early_baseline(time_s, signal) -> float:
    """First estimate of a gauge's zero offset, before any threshold detection.

    An offset larger than the detection threshold and of the pulse's sign would hide
    every below-threshold pre-trigger sample, so the offset must be removed before the
    foot can be found. The 50% crossing of the pulse is insensitive to small offsets;
    the first half of the record before it is mostly pre-trigger, and its median is the
    estimate. record_baseline() refines it once the foot is known.
    """
    time_s = np.asarray(time_s, dtype=float)
    signal = np.asarray(signal, dtype=float)
    magnitude = np.abs(signal)
    half_peak_time = time_s[_first_true(magnitude >= 0.5 * magnitude.max())]
    return record_baseline(signal, time_s, time_s[0] + 0.5 * (half_peak_time - time_s[0]))


@dataclass(frozen=True)
class WaveSeparation:
    """Incident and reflected parts of one incident-gauge record (gauge time, gauge place)."""

    incident: np.ndarray          # signal before split_time_s, zero after
    reflected: np.ndarray         # signal from split_time_s on, zero before
    foot: PulseFoot
    first_reflection_time_s: float  # earliest arrival of the reflection at the gauge
    split_time_s: float
    pulse_duration_s: float


def separate_incident_reflected(time_s, signal, gauge_distance_m: float, wave_speed_m_s: float,
                                threshold_fraction: float = 0.02) -> WaveSeparation:
    """Split an incident-gauge record into incident and reflected waves by time window.

    The reflection cannot reach the gauge before foot + 2a/c0. The split is placed in
    the middle of the quiet gap between the end of the incident pulse and that time:
    then an error in the foot estimate of up to half the gap moves only noise, never
    reflected signal, into the incident window. If the incident pulse is still above
    threshold when the reflection can arrive, the two waves overlap at this gauge and
    cannot be separated by windowing: ReductionError.
    """
    time_s = np.asarray(time_s, dtype=float)
    signal = np.asarray(signal, dtype=float)
    round_trip = 2.0 * gauge_distance_m / wave_speed_m_s
    if round_trip <= 0.0:
        raise ReductionError("incident_gauge_distance_m is 0: incident and reflected waves "
                             "cannot be separated at a gauge on the specimen face")
    # Within half the round trip after the 50% crossing no reflection can be present yet.
    foot = detect_pulse_foot(time_s, signal, 0.5 * round_trip, threshold_fraction)
    if foot.polarity > 0.0:
        warnings.warn("the incident pulse is tensile (positive); expected compressive "
                      "(negative) with the tension-positive convention: loads will be negative",
                      stacklevel=2)
    first_reflection = foot.foot_time_s + round_trip
    if first_reflection >= time_s[-1]:
        raise ReductionError(
            f"the incident gauge record ends at {time_s[-1] * 1e6:.6g} us, before the reflected "
            f"wave can arrive at {first_reflection * 1e6:.6g} us")

    end_time = time_s[foot.end_index] if foot.end_index >= 0 else math.inf
    if end_time >= first_reflection:
        raise ReductionError(
            f"incident and reflected waves overlap at the incident gauge: the incident pulse "
            f"lasts at least {(min(end_time, time_s[-1]) - foot.foot_time_s) * 1e6:.6g} us "
            f"(above {threshold_fraction:.0%} of its peak) but the reflection returns "
            f"{round_trip * 1e6:.6g} us after its foot (2a/c0 with a = {gauge_distance_m:g} m); "
            f"place the incident gauge further from the specimen")

    split_time = 0.5 * (end_time + first_reflection)
    after_split = time_s >= split_time
    return WaveSeparation(
        incident=np.where(after_split, 0.0, signal),
        reflected=np.where(after_split, signal, 0.0),
        foot=foot,
        first_reflection_time_s=float(first_reflection),
        split_time_s=float(split_time),
        pulse_duration_s=float(end_time - foot.foot_time_s),
    )


def shift_wave(time_s, signal, delay_s: float, new_time_s) -> np.ndarray:
    """Return w(t) = signal(t - delay) on ``new_time_s`` by linear interpolation.

    ``delay_s`` > 0 moves the wave later (incident gauge -> face: +a/c0); < 0 moves it
    earlier (reflected and transmitted gauges -> face: -a/c0). Before the record the
    wave is taken as zero (the bars are at rest before the pulse); after the record it
    is unknown, so NaN, and callers choose grids that never need it.
    """
    return np.interp(np.asarray(new_time_s, dtype=float) - delay_s,
                     np.asarray(time_s, dtype=float), np.asarray(signal, dtype=float),
                     left=0.0, right=np.nan)


def moving_average(time_s, signal, width_s: float) -> np.ndarray:
    """Centred moving average over width_s (the samples' median spacing sets the count);
    the ends are padded with the end values. width_s <= one sample returns the signal."""
    signal = np.asarray(signal, dtype=float)
    if width_s <= 0 or signal.size < 2:
        return signal
    width = int(round(width_s / np.median(np.diff(np.asarray(time_s, dtype=float)))))
    if width <= 1:
        return signal
    if width > LONG_WINDOW:
        # a running sum, O(n) whatever the width (a 1 us window on a GS/s record is 1000
        # samples); the same window and edge padding as below, to rounding
        from scipy.ndimage import uniform_filter1d
        return uniform_filter1d(signal, size=width, mode="nearest", origin=0)
    padded = np.pad(signal, (width // 2, width - 1 - width // 2), mode="edge")
    return np.convolve(padded, np.ones(width) / width, mode="valid")


# moving averages over more samples than this use a running sum instead of a convolution
LONG_WINDOW = 32


def uniform_interval(time_s, what: str) -> float:
    """The sampling interval of a uniformly sampled record, or ReductionError naming ``what``
    needs it. Steps may jitter by 1% (times printed with few digits by a scope)."""
    time_s = np.asarray(time_s, dtype=float)
    interval = (time_s[-1] - time_s[0]) / (time_s.size - 1)
    steps = np.diff(time_s)
    if np.max(np.abs(steps - interval)) > 0.01 * interval:
        raise ReductionError(
            f"{what} needs a uniformly sampled record, but the time_s steps of gauges.csv "
            f"range from {steps.min():.6g} s to {steps.max():.6g} s")
    return float(interval)


def lowpass(time_s, signal, cutoff_Hz: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass (scipy.signal.butter + sosfiltfilt): run forward and
    backward, so no time shift and a gain of |H|^2, 1/2 at the cutoff."""
    from scipy.signal import butter, sosfiltfilt

    interval = uniform_interval(time_s, "the low-pass filter")
    nyquist = 0.5 / interval
    if not 0.0 < cutoff_Hz < nyquist:
        raise ReductionError(
            f"low-pass cutoff {cutoff_Hz:g} Hz must be above 0 and below the Nyquist frequency "
            f"{nyquist:g} Hz of the record (sampling interval {interval:g} s)")
    sos = butter(order, cutoff_Hz, btype="low", fs=1.0 / interval, output="sos")
    try:
        return sosfiltfilt(sos, np.asarray(signal, dtype=float))
    except ValueError as err:     # a record shorter than the filter's edge padding
        raise ReductionError(f"low-pass filter: {err}") from None
