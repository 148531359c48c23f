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
            # gauge then measures, as diagnose will read it (two passes are within 1%)
            law_rate = rate
            for attempt in range(3):
                result = run_once(amplitude, resolution, law_rate,
                                  work / f"run{attempt}", nranks, duration, tmax, material, True,
                                  effects)
                measured = result.summary["strain_rate_per_s"]
                if not any(n.startswith("rate_gc") for n in effects) or \
                        abs(measured / law_rate - 1) < 0.01:
                    break
                law_rate = measured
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
