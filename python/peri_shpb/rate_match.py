"""A simulated peak at the strain rate of a measured summary row (diagnose, issue 15).

A summary row is a peak splitting stress at a strain rate; the simulated peak must be read at
that rate. Tuning the pulse until the simulated rate is within RATE_TOLERANCE (3%) of it took
2.6-3.3 LAMMPS runs per evaluation at the quick resolution, most of a diagnosis's cost. A run
that lands within RATE_ACCEPT of the rate is accepted instead, once the local sensitivity

    s = d ln(peak) / d ln(rate)        (one model, the pulse varied)

is measured, and its peak is carried to the row's rate:

    peak(target) = peak(rate) (target / rate)^s.

s is measured, never assumed: it ranges from 0.0 to 0.95 between the candidate effects and
rows of Table 2 (a dispersive bar makes the peak follow the rate almost in proportion, the
baseline hardly at all). It comes from the evaluation's own tuning runs when their rates
spread by MIN_SPREAD or more, else from an earlier evaluation of the same row and effect.
Without either, the run must meet RATE_TOLERANCE and its peak is taken as it is, as before.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# the tuning tolerance of a run whose peak is taken uncorrected
RATE_TOLERANCE = 0.03
# the largest rate miss a carried peak may bridge: the runs of one model scatter by 1.44% in
# the peak (doc/peri_shpb_diagnose.rst), so s from two runs 5% apart is uncertain by 0.41
# and a peak carried across 6% by 2.4% at worst, against Table 2's 7.6% noise (and a peak
# taken as it is 3% off its rate is off by up to 2.7%)
RATE_ACCEPT = 0.06
# the spread in ln(rate) two runs need for their slope to measure s
MIN_SPREAD = 0.05
# a rate further than this factor from the target (a cracked specimen gauge reads 1 000 1/s
# and more) says nothing of the slope of the peak, nor of the rate against the pulse
# (simulate.next_amplitude)
OUTLIER = 10.0


def plausible_rate(rate: float, target: float) -> bool:
    return math.isfinite(rate) and rate > 0 and 1 / OUTLIER <= rate / target <= OUTLIER


@dataclass(frozen=True)
class RatePoint:
    """One run: its strain rate and peak (1/s, MPa)."""
    rate: float
    peak: float

    def plausible(self, target: float) -> bool:
        return plausible_rate(self.rate, target) and math.isfinite(self.peak) and self.peak > 0


@dataclass(frozen=True)
class RateMatch:
    """The peak at the target rate, the sensitivity used (None: uncorrected) and where it
    came from."""
    peak: float
    sensitivity: float | None
    source: str
    run: RatePoint                 # the run carried
    miss: float                    # ln(rate / target) of that run


def points_of(runs: list[dict]) -> list[RatePoint]:
    """RatePoints of simulate's summary.json 'runs' (missing values become NaN)."""
    def number(value):
        return float(value) if value is not None else math.nan
    return [RatePoint(number(r.get("strain_rate_per_s")), number(r.get("peak_stress_MPa")))
            for r in runs]


def sensitivity(points: list[RatePoint], target: float) -> float | None:
    """Least-squares slope of ln(peak) on ln(rate) over the plausible runs of one model, or
    None when fewer than two are plausible or their rates spread by less than MIN_SPREAD
    in ln."""
    good = [p for p in points if p.plausible(target)]
    if len(good) < 2:
        return None
    x = np.log([p.rate for p in good])
    y = np.log([p.peak for p in good])
    if np.ptp(x) < MIN_SPREAD:
        return None
    return float(np.polyfit(x, y, 1)[0])


def closest(points: list[RatePoint], target: float) -> RatePoint | None:
    good = [p for p in points if p.plausible(target)]
    return min(good, key=lambda p: abs(math.log(p.rate / target))) if good else None


def miss(point: RatePoint, target: float) -> float:
    return math.log(point.rate / target)


def within(point: RatePoint | None, target: float, tolerance: float) -> bool:
    return point is not None and abs(miss(point, target)) <= math.log1p(tolerance)


def accepted(points: list[RatePoint], target: float, known: float | None) -> bool:
    """Whether tuning can stop: the closest run is within RATE_TOLERANCE, or within
    RATE_ACCEPT with a sensitivity measured (by these runs, or `known` from earlier ones)."""
    best = closest(points, target)
    if within(best, target, RATE_TOLERANCE):
        return True
    if not within(best, target, RATE_ACCEPT):
        return False
    return known is not None or sensitivity(points, target) is not None


def carried(points: list[RatePoint], target: float, known: float | None = None,
            known_source: str = "") -> RateMatch | None:
    """The peak at `target` from the closest plausible run, carried along the sensitivity of
    these runs when they measure one, else `known`; uncorrected when neither exists. None
    when no run is plausible."""
    best = closest(points, target)
    if best is None:
        return None
    own = sensitivity(points, target)
    s, source = ((own, "this evaluation's runs") if own is not None else
                 (known, known_source) if known is not None else (None, "none"))
    d = miss(best, target)
    peak = best.peak if s is None else best.peak * math.exp(-s * d)
    return RateMatch(peak, s, source, best, d)


def uncorrected(points: list[RatePoint], target: float) -> RateMatch | None:
    """The closest plausible run's peak as it is (diagnose --thorough)."""
    best = closest(points, target)
    return None if best is None else RateMatch(best.peak, None, "none", best,
                                               miss(best, target))
