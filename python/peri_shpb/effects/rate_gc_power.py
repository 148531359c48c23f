"""G_c rising as a power of the strain rate."""

import numpy as np

from ._base import BASELINE_GC, Effect, Search


def start(d):
    """The median n that takes the baseline's G_c to the one each test's peak asks for, over
    the tests whose rate is not too near the law's 10 1/s pivot."""
    gc = d.gc_needed()
    ok = (gc > BASELINE_GC) & (np.abs(np.log(d.rates / 10.0)) > 0.1)
    n = np.log(gc[ok] / BASELINE_GC - 1 + 1e-12) / np.log(d.rates[ok] / 10.0)
    n = n[(n > 0) & np.isfinite(n)]
    return float(np.median(n)) if n.size else 1.0


EFFECT = Effect(
    name="rate_gc_power",
    unit="-",
    description="G_c = 43.80 (1 + (rate / 10 1/s)^n) J/m^2; parameter n",
    parameter="G_c = 43.80 (1 + (rate/10 1/s)^n) J/m^2; n (-)",
    symbol="n",
    variable="gc_n",  # brazil.include's variable
    to_deck=lambda v, dx: v,
    lower=0.0,
    search=Search("rate_gc_power", log=False, bounds=(0.05, 4.0), step=0.2,
                  baseline="not nested (n = 0 doubles G_c)"),
    start=start,
    signature=("as the linear law; it is fitted and compared with it, and on few tests need "
               "not be told apart from it"),
    blind_ranges=((0.6, 1.4),),
    blind_seed=13,
    gc_at_rate=lambda n, rate: BASELINE_GC * (1.0 + (rate / 10.0) ** n),
)
