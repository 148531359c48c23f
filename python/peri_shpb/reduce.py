"""SHPB data reduction of a Brazilian-disc splitting test (Eqs. 2.1-2.3 of the study).

    P1 = A E (eps_i + eps_r),  P2 = A E eps_t,  P = (P1 + P2)/2,  sigma_ST = 2P/(pi D B)

with all three strains evaluated at the bar ends that touch the specimen. Strains are
tension positive, so a compressive load gives negative bar strains; forces are reported
with the opposite sign so that the loading of the specimen is a positive P. See
doc/peri_shpb_reduce.rst for the full description of each step.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional, Tuple

import numpy as np

from .data import ShpbTest, TestSet, TestSummary
from .errors import ReductionError
from .waves import (WaveSeparation, bar_area, bar_wave_speed, early_baseline, moving_average,
                    record_baseline, separate_incident_reflected, shift_wave)

REDUCED_FILE = "reduced.csv"
SUMMARY_JSON = "summary.json"
REDUCED_COLUMNS = ("time_s", "P1_N", "P2_N", "stress_MPa", "specimen_strain")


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


@dataclass
class Reduction:
    """Everything the reduction computes; arrays are on the common time grid ``time_s``.

    ``time_s`` is the record clock of gauges.csv; at each of its instants the bar waves
    are those *at the specimen faces* (already shifted), so they line up with the
    specimen gauge, which needs no shift.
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


def interface_forces(incident, reflected, transmitted, area_m2, youngs_modulus_Pa):
    """Eq. 2.1 with compression-positive forces: returns (P1, P2) in N."""
    axial_stiffness = area_m2 * youngs_modulus_Pa
    # "+ 0.0" turns the -0.0 of the quiet parts into 0.0, which reads better in reduced.csv.
    p1 = -axial_stiffness * (np.asarray(incident) + np.asarray(reflected)) + 0.0
    p2 = -axial_stiffness * np.asarray(transmitted) + 0.0
    return p1, p2


def splitting_stress_MPa(load_N, specimen_diameter_m, specimen_thickness_m):
    """Eq. 2.3, sigma_ST = 2P/(pi D B), in MPa."""
    return 2.0 * np.asarray(load_N) / (math.pi * specimen_diameter_m * specimen_thickness_m) / 1e6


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
    time_s = np.asarray(time_s, dtype=float)
    strain = np.asarray(specimen_strain, dtype=float)
    if options.window_time_s is not None:
        start, end = options.window_time_s
        chosen = np.nonzero((time_s >= start) & (time_s <= end))[0]
        where = f"explicit window {start:g} s to {end:g} s"
    elif options.window_basis == "stress":
        if float(np.interp(peak_time_s, time_s, strain)) <= 0.0:
            raise ReductionError(
                "specimen strain at peak stress is not tensile: the gauge must read the "
                "tension direction (tension positive)")
        if stress_MPa is None:
            raise ValueError("the stress basis needs the splitting stress")
        stress = np.asarray(stress_MPa, dtype=float)
        before_peak = np.nonzero(time_s <= peak_time_s)[0]
        peak = float(np.max(stress[before_peak]))
        # the loading branch: back from the peak while the stress stays above window_lo
        below = before_peak[stress[before_peak] < options.window_lo * peak]
        first = int(below[-1]) + 1 if below.size else 0
        branch = np.arange(first, int(before_peak[-1]) + 1)
        chosen = branch[stress[branch] <= options.window_hi * peak]
        where = (f"window {options.window_lo:.0%}-{options.window_hi:.0%} of the peak stress "
                 "on the loading branch")
    else:
        strain_at_peak = float(np.interp(peak_time_s, time_s, strain))
        if strain_at_peak <= 0.0:
            raise ReductionError(
                f"specimen strain at peak stress is {strain_at_peak:.3g} (not tensile): the "
                "strain-rate window is defined on a positive (tension-positive) specimen strain")
        before_peak = np.nonzero(time_s <= peak_time_s)[0]
        low = before_peak[strain[before_peak] < options.window_lo * strain_at_peak]
        first = int(low[-1]) + 1 if low.size else 0
        above = np.nonzero(strain[first:] > options.window_hi * strain_at_peak)[0]
        last = first + int(above[0]) - 1 if above.size else int(before_peak[-1])
        last = min(last, int(before_peak[-1]))  # never past the peak, even for window_hi = 1
        chosen = np.arange(first, last + 1)
        where = (f"window {options.window_lo:.0%}-{options.window_hi:.0%} of the specimen "
                 f"strain at peak stress")
    if chosen.size < 3:
        raise ReductionError(f"strain-rate {where} holds {chosen.size} samples, need at least 3")
    slope, _ = np.polyfit(time_s[chosen], strain[chosen], 1)
    return float(slope), (float(time_s[chosen[0]]), float(time_s[chosen[-1]]))


def reduce_test(test: ShpbTest, options: Optional[ReductionOptions] = None) -> Reduction:
    """Reduce one SHPB test: separate, shift, Eqs. 2.1-2.3, equilibrium, strain rate."""
    options = options or ReductionOptions()
    setup = test.setup
    c0 = bar_wave_speed(setup.bar_youngs_modulus_Pa, setup.bar_density_kg_m3)
    area = bar_area(setup.bar_diameter_m)
    delay_incident = setup.incident_gauge_distance_m / c0
    delay_transmitted = setup.transmitted_gauge_distance_m / c0
    time_s = test.time_s
    incident_gauge = np.asarray(test.incident_bar_strain, dtype=float)
    transmitted_gauge = np.asarray(test.transmitted_bar_strain, dtype=float)
    specimen_gauge = np.asarray(test.specimen_strain, dtype=float)
    if options.smoothing_s > 0:
        incident_gauge, transmitted_gauge, specimen_gauge = (
            moving_average(time_s, g, options.smoothing_s)
            for g in (incident_gauge, transmitted_gauge, specimen_gauge))

    def separate(signal):
        return separate_incident_reflected(time_s, signal, setup.incident_gauge_distance_m, c0,
                                           options.threshold_fraction)

    notes = []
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

    # Common grid: the specimen-gauge samples for which every shifted wave is recorded.
    last_valid = time_s[-1] - max(delay_incident, delay_transmitted)
    on_grid = time_s <= last_valid
    if on_grid.sum() < 3:
        raise ReductionError("the record is shorter than the gauge-to-specimen travel time")
    grid = time_s[on_grid]
    incident = shift_wave(time_s, separation.incident, +delay_incident, grid)
    reflected = shift_wave(time_s, separation.reflected, -delay_incident, grid)
    transmitted = shift_wave(time_s, transmitted_gauge, -delay_transmitted, grid)
    specimen = specimen_gauge[on_grid]

    p1, p2 = interface_forces(incident, reflected, transmitted, area, setup.bar_youngs_modulus_Pa)
    load = 0.5 * (p1 + p2)  # Eq. 2.2
    stress = splitting_stress_MPa(load, setup.specimen_diameter_m, setup.specimen_thickness_m)
    ratio = equilibrium_ratio(p1, p2, options.equilibrium_guard_fraction)

    peak_time, peak_stress = refine_peak(grid, stress)
    arrival = separation.foot.foot_time_s + delay_incident
    p1_peak = float(np.interp(peak_time, grid, p1))
    p2_peak = float(np.interp(peak_time, grid, p2))
    ratio_at_peak = (p1_peak / p2_peak
                     if abs(p2_peak) >= options.equilibrium_guard_fraction * np.max(np.abs(p2))
                     else math.nan)
    rate, window = fit_strain_rate(grid, specimen, peak_time, options, stress)

    return Reduction(
        time_s=grid, incident_strain=incident, reflected_strain=reflected,
        transmitted_strain=transmitted, specimen_strain=specimen,
        P1_N=p1, P2_N=p2, load_N=load, stress_MPa=stress, equilibrium_ratio=ratio,
        strain_rate_per_s=rate, strain_rate_window_s=window,
        peak_stress_MPa=peak_stress, peak_time_s=peak_time, incident_arrival_s=arrival,
        time_to_peak_s=peak_time - arrival, equilibrium_ratio_at_peak=ratio_at_peak,
        incident_pulse_duration_s=separation.pulse_duration_s, separation=separation,
        nominal_strain_rate_per_s=setup.strain_rate_per_s, test_name=test.name, notes=notes,
    )


def summary_dict(reduction: Reduction) -> dict:
    """The scalar results, JSON-ready (NaN becomes null)."""
    def finite_or_none(value):
        return None if value is None or not math.isfinite(value) else float(value)

    summary = {
        "strain_rate_per_s": finite_or_none(reduction.strain_rate_per_s),
        "peak_stress_MPa": finite_or_none(reduction.peak_stress_MPa),
        "time_to_peak_s": finite_or_none(reduction.time_to_peak_s),
        "equilibrium_ratio_at_peak": finite_or_none(reduction.equilibrium_ratio_at_peak),
        "peak_time_s": finite_or_none(reduction.peak_time_s),
        "incident_arrival_s": finite_or_none(reduction.incident_arrival_s),
        "strain_rate_window_s": [float(t) for t in reduction.strain_rate_window_s],
    }
    if reduction.nominal_strain_rate_per_s is not None:
        summary["nominal_strain_rate_per_s"] = float(reduction.nominal_strain_rate_per_s)
    return summary


def write_reduction(reduction: Reduction, directory) -> Tuple[Path, Path]:
    """Write reduced.csv and summary.json into ``directory``; returns their paths."""
    directory = Path(directory)
    csv_path = directory / REDUCED_FILE
    json_path = directory / SUMMARY_JSON
    table = np.column_stack([reduction.time_s, reduction.P1_N, reduction.P2_N,
                             reduction.stress_MPa, reduction.specimen_strain])
    np.savetxt(csv_path, table, fmt="%.10e", delimiter=",", header=",".join(REDUCED_COLUMNS),
               comments="")
    json_path.write_text(json.dumps(summary_dict(reduction), indent=2) + "\n", encoding="utf-8")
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
