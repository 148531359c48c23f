"""The specimen's Young's modulus."""

import numpy as np

from ._base import Effect, Search


def start(d):
    """500 GPa times the apparent-modulus ratio of the waveform tests (median), else times
    the squared peak ratio (PMB strength ~ sqrt(E G_c))."""
    ratios = d.waveform_ratios("stress_strain_slope_GPa")
    return 500.0 * float(np.median(ratios) if ratios else np.median(d.peak_ratio) ** 2)


EFFECT = Effect(
    name="specimen_modulus",
    unit="GPa",
    description="the specimen's Young's modulus E",
    parameter="the specimen's Young's modulus E (GPa)",
    symbol="E",
    variable="youngs",  # brazil.include's variable
    to_deck=lambda v, dx: v * 1e9,
    lower=0.0,
    search=Search("specimen_modulus", log=True, bounds=(100.0, 2000.0), step=0.1,
                  baseline="E = 500 GPa"),
    start=start,
    signature=("the apparent modulus and the strain rate move together (a softer disc strains "
               "faster under the same load); the peak grows like sqrt(E)"),
    blind_ranges=((300.0, 400.0), (650.0, 850.0)),
    blind_seed=14,
)
