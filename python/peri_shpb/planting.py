"""``peri-shpb plant``: a synthetic lab test made by the simulator with model extensions
planted (simulate --effect), gauge noise added, and only what a lab records written
(gauges.csv + test.json in the measured-data format: nothing names the effect).

Noise: white, of standard deviation `noise` times each bar gauge's largest reading, and, for
the specimen gauge, times its reading at the peak stress (after the split the gauge reads
the crack opening, far above anything it reads while the disc loads).
"""

from __future__ import annotations

import dataclasses
import shutil
import tempfile
from pathlib import Path

import numpy as np

from .data import load_test, write_test
from .errors import PeriShpbError
from .reduce import reduce_test
from .simulate import BASELINE_MATERIAL, run_once, simulate, spacing


def add_lab_noise(test, noise: float, seed: int):
    """A copy of `test` with gauge noise (see the module doc) and no nominal strain rate."""
    if not noise >= 0:
        raise PeriShpbError(f"the noise must be >= 0, got {noise}")
    truth = reduce_test(test)
    at_peak = abs(float(np.interp(truth.peak_time_s, test.time_s, test.specimen_strain)))
    rng = np.random.default_rng(seed)
    noisy = {}
    for name in ("incident_bar_strain", "transmitted_bar_strain", "specimen_strain"):
        signal = getattr(test, name)
        scale = at_peak if name == "specimen_strain" else float(np.max(np.abs(signal)))
        noisy[name] = signal + rng.normal(0.0, noise * scale, signal.size)
    return dataclasses.replace(test, setup=dataclasses.replace(test.setup,
                                                               strain_rate_per_s=None),
                               path=None, **noisy)


# a rate_gc law's rate and the strain rate its run then measures agree within this fraction;
# at most this many runs to get there
LAW_RATE_TOLERANCE = 0.002
LAW_RATE_PASSES = 6


def law_rate_fixed_point(measure, start: float, tolerance: float = LAW_RATE_TOLERANCE,
                         passes: int = LAW_RATE_PASSES):
    """The rate L at which a run, its rate_gc law evaluated at L, measures L itself:
    `measure(L)` runs and returns (result, measured rate). The first step takes the measured
    rate; then secant steps on g(L) = measured(L) - L (plain substitution contracts by only
    about 0.4 a pass: three passes from 30 1/s left 2.2% between 46.91 and 47.94). Returns
    (the last run's result, the law rate it ran at, the rate it measured, runs made)."""
    law, history = start, []
    for made in range(1, passes + 1):
        result, measured = measure(law)
        if abs(measured / law - 1) < tolerance or made == passes:
            return result, law, measured, made
        history.append((law, measured - law))
        (l0, g0), (l1, g1) = history[-2:] if len(history) >= 2 else (history[-1],) * 2
        if g1 != g0:
            # the secant, kept within twice the substitution's step
            law = float(np.clip(l1 - g1 * (l1 - l0) / (g1 - g0), l1 - 2 * abs(g1),
                                l1 + 2 * abs(g1)))
        else:
            law = measured


def plant(destination: Path, rate: float, effects: dict, noise: float = 0.01, seed: int = 0,
          resolution: str = "quick", amplitude: float | None = None,
          duration: float = 100e-6, tmax: float = 80e-6, nranks: int = 1,
          material: str = BASELINE_MATERIAL) -> Path:
    """Simulate one test (the pulse amplitude tuned to `rate`; or `amplitude` as given, the
    rate then being only the first guess of the strain rate) with `effects` planted and write
    its lab record, noisy, into `destination`."""
    spacing(resolution)
    if not 0.0 <= noise <= 0.2:
        raise PeriShpbError(f"--noise is a fraction of each signal (0 to 0.2), got {noise}")
    work = Path(tempfile.mkdtemp(prefix="peri-shpb-plant-"))
    try:
        if amplitude is not None:
            # a rate_gc law is evaluated at the deck's rate: make it the strain rate the
            # gauge then measures, as diagnose (and a lab) will read it
            passes = iter(range(LAW_RATE_PASSES))

            def measure(law_rate):
                result = run_once(amplitude, resolution, law_rate,
                                  work / f"run{next(passes)}", nranks, duration, tmax,
                                  material, True, effects)
                return result, result.summary["strain_rate_per_s"]

            if any(n.startswith("rate_gc") for n in effects):
                result, _, _, _ = law_rate_fixed_point(measure, rate)
            else:
                result, _ = measure(rate)
            run_dir = result.directory
        else:
            simulate(rate, work / "run", resolution=resolution, nranks=nranks,
                     duration=duration, material=material, quiet=True, effects=effects)
            run_dir = work / "run"
        noisy = add_lab_noise(load_test(run_dir), noise, seed)
        write_test(destination, noisy)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return Path(destination)
