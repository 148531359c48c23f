"""Features of a reduced SHPB test, the quantities a simulation is compared with a lab test
on (doc/peri_shpb_simulate.rst; the diagnosis of issue 6 is to fit effects to them):

- peak_stress_MPa and time_to_peak_s: as reduced (Eq 2.3; from the incident arrival);
- strain_rate_per_s: as reduced (loading branch of the centre gauge);
- loading_rate_MPa_per_us: least-squares slope of the splitting stress against time on the
  loading branch (between `lo` and `hi` of the peak stress, before the peak);
- stress_strain_slope_GPa: least-squares slope of the splitting stress against the centre
  gauge strain on the same branch: the disc's apparent modulus, which follows the specimen's
  Young's modulus and not its toughness;
- equilibrium_ratio_at_peak: P1/P2 at the peak.
"""

from __future__ import annotations

import numpy as np

from .reduce import Reduction

FEATURES = ("peak_stress_MPa", "time_to_peak_s", "strain_rate_per_s", "loading_rate_MPa_per_us",
            "stress_strain_slope_GPa", "equilibrium_ratio_at_peak")


def loading_branch(reduction: Reduction, lo: float = 0.1, hi: float = 0.9) -> np.ndarray:
    """Mask of the samples before the peak whose stress lies between lo and hi of the peak,
    counted from the last time the stress was below lo (so a pre-pulse wiggle is not in)."""
    t, stress = reduction.time_s, reduction.stress_MPa
    before = t <= reduction.peak_time_s
    below = np.nonzero(before & (stress < lo * reduction.peak_stress_MPa))[0]
    start = below[-1] + 1 if below.size else 0
    mask = np.zeros(t.size, dtype=bool)
    mask[start:] = True
    return mask & before & (stress <= hi * reduction.peak_stress_MPa)


def slope(x: np.ndarray, y: np.ndarray) -> float:
    if x.size < 2 or np.ptp(x) == 0:
        return float("nan")
    return float(np.polyfit(x, y, 1)[0])


def features(reduction: Reduction, lo: float = 0.1, hi: float = 0.9) -> dict:
    branch = loading_branch(reduction, lo, hi)
    t_us = reduction.time_s[branch] * 1e6
    stress = reduction.stress_MPa[branch]
    return {
        "peak_stress_MPa": float(reduction.peak_stress_MPa),
        "time_to_peak_s": float(reduction.time_to_peak_s),
        "strain_rate_per_s": float(reduction.strain_rate_per_s),
        "loading_rate_MPa_per_us": slope(t_us, stress),
        "stress_strain_slope_GPa": slope(reduction.specimen_strain[branch], stress) / 1e3,
        "equilibrium_ratio_at_peak": float(reduction.equilibrium_ratio_at_peak),
    }
