"""A compliant bar-specimen interface in series with the contact."""

import numpy as np

from ._base import Effect, Search

# a series spring: 1 / loading rate grows by about 6.6 (MPa/us GPa/mm) / k (quick resolution,
# 100 us pulses)
SERIES_SPRING = 6.6


def start(d):
    """The k whose series spring slows the baseline's loading rate to the measured one
    (median ratio over the waveform tests); 200 GPa/mm when it is not slower."""
    ratios = d.waveform_ratios("loading_rate_MPa_per_us")
    q = float(np.median(ratios)) if ratios else 1.0
    base_rate = d.baseline_median("loading_rate_MPa_per_us")
    return SERIES_SPRING * base_rate / (1.0 / q - 1.0) if q < 0.95 and base_rate > 0 else 200.0


EFFECT = Effect(
    name="contact_compliance",
    unit="GPa/mm",
    description=("a compliant bar-specimen interface of normal stiffness k (stress per "
                 "opening) in series with the contact (fix shpb/bar contact hertz/interface; "
                 "with the penalty contact a force density k / dx per penetration)"),
    parameter="normal stiffness k of a bar-specimen interface, stress per opening (GPa/mm)",
    symbol="k",
    variable="interface_k",  # brazil.include's variable
    to_deck=lambda v, dx: v * 1e12,
    lower=0.0,
    search=Search("contact_compliance", log=True, bounds=(0.5, 500.0), step=0.4,
                  baseline="k infinite (the Hertz contact alone)", baseline_end=1),
    start=start,
    signature=("a slower loading rate and a later peak with the apparent modulus unchanged; "
               "the reflected wave stays high longer (a soft spring reflects more)"),
    blind_ranges=((5.0, 20.0),),
    blind_seed=15,
)
