"""G_c rising linearly with the strain rate, the law of the paper's Eq 4.1."""

import numpy as np

from ._base import BASELINE_GC, Effect, Search


def start(d):
    """The a that takes the baseline's G_c to the one each test's peak asks for (geometric
    mean over the tests that ask for more)."""
    a = (d.gc_needed() - BASELINE_GC) / d.rates
    a = a[a > 0]
    return float(np.exp(np.mean(np.log(a)))) if a.size else 1.0


EFFECT = Effect(
    name="rate_gc_linear",
    unit="J/m^2 per 1/s",
    description="G_c = a rate + 43.80 J/m^2; parameter a",
    parameter="G_c = a rate + 43.80 J/m^2; a (J/m^2 per 1/s)",
    symbol="a",
    variable="gc_a",  # brazil.include's variable
    to_deck=lambda v, dx: v,
    lower=-1e-300,
    search=Search("rate_gc_linear", log=True, bounds=(0.3, 300.0), step=0.3,
                  baseline="a = 0", baseline_end=-1),
    start=start,
    signature=("the peak and the time to peak grow with the rate; loading rate, apparent "
               "modulus and the waves before the peak unchanged"),
    blind_ranges=((10.0, 40.0),),
    blind_seed=12,
    gc_at_rate=lambda a, rate: a * rate + BASELINE_GC,
)
