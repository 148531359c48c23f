"""The library of model extensions that `simulate --effect` plants and `diagnose` fits.

Each effect is one file of this package defining EFFECT (effects._base.Effect: its deck
variable and conversion, the search's bounds, step and start rule, its signature in the data,
the blind test's range and seed); MODULES below is the registry. Adding an effect is one new
file and one line here; the command line, diagnose's search, the blind tests and the docs'
tables (tools/effects_doc.py) are generated from it.
"""

from __future__ import annotations

import math

from . import bar_dispersion, contact_compliance, rate_gc_linear, rate_gc_power, specimen_modulus
from ._base import BASELINE_GC, BASELINE_MATERIAL, Discrepancy, Effect, Search

MODULES = (rate_gc_linear, rate_gc_power, specimen_modulus, contact_compliance, bar_dispersion)


def registry(modules) -> dict:
    """{name: Effect} of the modules, checked: one EFFECT each, unique names, a start rule,
    bounds above the parameter's lower limit and blind ranges inside the bounds."""
    effects = {}
    for module in modules:
        effect = getattr(module, "EFFECT", None)
        if not isinstance(effect, Effect):
            raise TypeError(f"{module.__name__} defines no EFFECT")
        if effect.name in effects:
            raise ValueError(f"effect {effect.name!r} registered twice")
        if not callable(effect.start):
            raise TypeError(f"effect {effect.name!r} has no start rule")
        lo, hi = effect.search.bounds
        if effect.search.name != effect.name or not effect.lower < lo < hi:
            raise ValueError(f"effect {effect.name!r}: bad search bounds {lo:g}-{hi:g}")
        if not effect.blind_ranges or any(not lo <= a < b <= hi for a, b in effect.blind_ranges):
            raise ValueError(f"effect {effect.name!r}: blind ranges outside {lo:g}-{hi:g}")
        effects[effect.name] = effect
    return effects


EFFECTS = registry(MODULES)

# the blind tests' cases with two effects planted together, "one+other" (both must be named,
# in either order) and the seed their strengths are drawn with, each from its effect's blind
# ranges: a rate-dependent G_c in bars that disperse, a specimen of another modulus behind a
# compliant contact
BLIND_PAIRS = {"rate_gc_linear+bar_dispersion": 21, "specimen_modulus+contact_compliance": 22}


# the laws of G_c: a blind test of one is passed when either is named (they need not be told
# apart), and no two act in one run
GC_LAWS = frozenset(n for n, e in EFFECTS.items() if e.gc_at_rate is not None)


def blind_strength(rng, name: str) -> float:
    """A blind test's strength of effect `name`: one of its blind ranges drawn with `rng`,
    then a value log-uniform within it (the blind tests' and the coverage benchmark's)."""
    ranges = EFFECTS[name].blind_ranges
    lo, hi = ranges[rng.integers(len(ranges))]
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def clash(names) -> str | None:
    """Why these effects cannot act in one run, or None: two laws of G_c (gc_at_rate) would
    each set G_c."""
    laws = sorted(n for n in names if n in GC_LAWS)
    if len(laws) > 1:
        return f"{' and '.join(laws)} both set G_c: use one"
    return None

__all__ = ["BASELINE_GC", "BASELINE_MATERIAL", "BLIND_PAIRS", "Discrepancy", "EFFECTS", "Effect",
           "GC_LAWS", "MODULES", "Search", "blind_strength", "clash", "registry"]
