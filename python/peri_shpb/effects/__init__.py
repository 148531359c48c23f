"""The library of model extensions that `simulate --effect` plants and `diagnose` fits.

Each effect is one file of this package defining EFFECT (effects._base.Effect: its deck
variable and conversion, the search's bounds, step and start rule, its signature in the data,
the blind test's range and seed); MODULES below is the registry. Adding an effect is one new
file and one line here; the command line, diagnose's search, the blind tests and the docs'
tables (tools/effects_doc.py) are generated from it.
"""

from __future__ import annotations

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

__all__ = ["BASELINE_GC", "BASELINE_MATERIAL", "Discrepancy", "EFFECTS", "Effect", "MODULES",
           "Search", "registry"]
