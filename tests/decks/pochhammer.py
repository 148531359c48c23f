"""The first longitudinal Pochhammer-Chree mode of a solid elastic cylinder, in the deck
tests' units, to check the dispersion of fix shpb/bar (tests only).

The physics is the package's one Python implementation, peri_shpb.dispersion (frequency
equation, first-mode table, per-frequency phase shift), which the post-processing uses for
its dispersion correction too; tests/python/test_reduce_dispersion.py checks it against the
C++ kernel of fix shpb/bar to round-off. It is still independent of that kernel: another
language, another Bessel library, another FFT.
"""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "python"))

from peri_shpb.dispersion import (FORWARD, PochhammerChreeDispersion,  # noqa: E402
                                  first_mode_velocity_ratio)


def first_mode(E, rho, nu, radius, a_over_lambda):
    """Phase velocity (m/s) of the first mode at each a/Lambda (an array); the radius only
    sets the scale of Lambda, the ratio c/c0 depends on a/Lambda and nu alone."""
    return np.sqrt(E / rho) * first_mode_velocity_ratio(nu, np.asarray(a_over_lambda, float))


def disperse(signal, dt, distance, E, rho, nu, radius):
    """Propagate a sampled signal over `distance` with the first-mode phase velocity,
    relative to the non-dispersive transit distance/c0 (so a c0 wave is unchanged); the
    signal is taken as zero after its last sample."""
    bar = PochhammerChreeDispersion(nu, radius, np.sqrt(E / rho))
    return bar.propagate(signal, dt, distance, FORWARD)
