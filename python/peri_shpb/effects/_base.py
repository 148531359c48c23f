"""What an effect of the library is (effects/__init__.py holds the registry)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..features import FEATURES

# the baseline model every effect extends: the paper's law at zero rate (Eq 4.1's intercept)
BASELINE_MATERIAL = "ZrB2-SiC-static"
BASELINE_GC = 43.80                  # J/m^2


@dataclass(frozen=True)
class Search:
    """How `diagnose` searches an effect's parameter: on its logarithm or itself, within
    bounds (parameter units), with a first step in that coordinate."""
    name: str
    log: bool
    bounds: tuple
    step: float               # initial step in the coordinate
    baseline: str             # what the baseline model is in this parameter
    baseline_end: int = 0     # -1 / +1: the baseline is the limit at the lower / upper bound

    def to_u(self, value: float) -> float:
        return math.log(value) if self.log else value

    def to_value(self, u: float) -> float:
        return math.exp(u) if self.log else u

    @property
    def u_bounds(self) -> tuple:
        return tuple(self.to_u(b) for b in self.bounds)


class Discrepancy:
    """What the start rules read: the measured tests against the baseline's simulation of
    them (features [test, feature] in the order of features.FEATURES)."""

    def __init__(self, tests: list, baseline):
        self.tests, self.baseline = tests, baseline
        self.peak_ratio = np.array([t.values[0] / b[0] for t, b in zip(tests, baseline)])
        self.rates = np.array([t.rate for t in tests])
        self.waveform = [k for k, t in enumerate(tests) if t.kind == "waveforms"]

    def gc_needed(self) -> np.ndarray:
        """The rate-independent G_c each test's peak asks for (PMB strength ~ sqrt(G_c))."""
        return BASELINE_GC * self.peak_ratio ** 2

    def waveform_ratios(self, feature: str) -> list:
        """measured / baseline of a feature over the tests with waveforms (finite only)."""
        j = FEATURES.index(feature)
        ratios = [self.tests[k].values[j] / self.baseline[k][j] for k in self.waveform]
        return [r for r in ratios if math.isfinite(r)]

    def baseline_median(self, feature: str) -> float:
        j = FEATURES.index(feature)
        return float(np.median([self.baseline[k][j] for k in self.waveform])) \
            if self.waveform else 0.0


@dataclass(frozen=True)
class Effect:
    """A model extension: planted in a simulation (simulate --effect), fitted by diagnose.
    One principal parameter in `unit`, turned into the deck variable `variable` of
    brazil.include by to_deck(value, particle spacing)."""
    name: str
    unit: str
    description: str           # the law and its parameter, one line
    variable: str
    to_deck: object            # (value, particle spacing) -> deck value
    lower: float               # the parameter must exceed this
    search: Search
    start: object              # (Discrepancy) -> the search's first value
    signature: str             # what it does to the data (the docs' library table)
    blind_ranges: tuple        # ((lo, hi), ...): the blind test draws its strength from these
    blind_seed: int
    symbol: str                # the parameter's letter in the docs
    parameter: str             # the parameter in the docs' library table, with its unit
    # a law of G_c: (value, strain rate) -> G_c (J/m^2) at the rate the deck evaluates it at.
    # Its runs are then runs of a rate-independent G_c, which diagnose's surrogate shares
    # with the baseline and the other laws (surrogate.py); None for any other effect
    gc_at_rate: object = None

    def range_text(self) -> str:
        lo, hi = self.search.bounds
        return f"{lo:g}-{hi:g}" + (", log" if self.search.log else "")

    def blind_text(self) -> str:
        return " or ".join(f"{self.symbol} in {lo:g}-{hi:g} {self.unit}".rstrip(" -")
                           for lo, hi in self.blind_ranges)
