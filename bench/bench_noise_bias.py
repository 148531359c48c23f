#!/usr/bin/python3
"""What gauge noise does to diagnose's features, against what its bootstrap correction assumes.

diagnose takes the noise's bias off each measured feature as the mean shift of noisy copies
of the record (each gauge's noise added again, the copy reduced again). That estimate is the
bias only where the bias grows as the noise's variance: copies at sqrt(2) times the noise
then shift by what the record's own noise added. This bench measures the bias as a function
of the noise directly: a noise-free record (CLEAN, a simulated test directory) gets the
noise levels of a noisy one (NOISY, estimated as diagnose does, from the quiet part before
the pulse) times k for several k, --copies times each, and the mean shift of each feature
from the clean record is printed with its standard error, beside what diagnose's bootstrap
estimates on NOISY.

Usage: bench/bench_noise_bias.py CLEAN NOISY [--copies 40] [--multiples 0.5,1,1.414,2]
       [--seed 0] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.data import load_test  # noqa: E402
from peri_shpb.diagnose import (feature_vector, features_with_noise, gauge_noise,  # noqa: E402
                                measure_waveform_test, reduce_smoothed)
from peri_shpb.features import FEATURES  # noqa: E402

SHOWN = ("peak_stress_MPa", "strain_rate_per_s", "loading_rate_MPa_per_us",
         "stress_strain_slope_GPa", "time_to_peak_s")


def shifts(clean, noise: dict, span: float, multiples, copies: int, seed: int) -> dict:
    """{k: (mean shift, its standard error, median shift) per feature} of `copies` copies
    of `clean` with each gauge's noise times k added."""
    reference = feature_vector(reduce_smoothed(clean), span)
    rng = np.random.default_rng(seed)
    out = {}
    for k in multiples:
        rows = []
        for _ in range(copies):
            features = features_with_noise(clean, {
                name: rng.normal(0.0, k * level, clean.time_s.size)
                for name, level in noise.items()}, span)
            if features is not None:
                rows.append(features)
        rows = np.array(rows) - reference
        out[k] = (np.nanmean(rows, axis=0), np.nanstd(rows, axis=0) / np.sqrt(len(rows)),
                  np.nanmedian(rows, axis=0))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("clean", type=Path, metavar="CLEAN")
    parser.add_argument("noisy", type=Path, metavar="NOISY")
    parser.add_argument("--copies", type=int, default=40)
    parser.add_argument("--multiples", type=lambda s: [float(x) for x in s.split(",") if x],
                        default=[0.5, 1.0, 2 ** 0.5, 2.0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, help="also write the figures here")
    args = parser.parse_args()
    if args.copies < 4:
        parser.error("--copies must be at least 4")
    noisy = load_test(args.noisy)
    measured = measure_waveform_test(noisy, args.seed, noise_bias="bootstrap")
    levels = gauge_noise(noisy, reduce_smoothed(noisy).separation.foot.foot_time_s)
    clean = load_test(args.clean)
    table = shifts(clean, levels, measured.span_s, args.multiples, args.copies, args.seed)
    index = [FEATURES.index(n) for n in SHOWN]
    print(f"noise of {args.noisy} (gauge standard deviations): "
          + ", ".join(f"{n} {v:.3g}" for n, v in levels.items()))
    print(f"mean shift of {args.copies} noisy copies of {args.clean} from it (+- standard "
          "error; median in brackets), at k times that noise:")
    for k, (mean, error, median) in table.items():
        print(f"  k = {k:.3g}: " + "; ".join(
            f"{FEATURES[i]} {mean[i]:+.4g} +- {error[i]:.2g} [{median[i]:+.4g}]"
            for i in index))
    print("  diagnose's bootstrap estimate on the noisy record (copies at sqrt(2) times its "
          "noise, less the record): " + "; ".join(
              f"{FEATURES[i]} {measured.noise_bias[i]:+.4g}" for i in index))
    if args.json:
        args.json.write_text(json.dumps({
            "noise": levels, "features": list(SHOWN),
            "shifts": {f"{k:g}": {"mean": [float(m[i]) for i in index],
                                  "standard_error": [float(e[i]) for i in index],
                                  "median": [float(d[i]) for i in index]}
                       for k, (m, e, d) in table.items()},
            "bootstrap": [float(measured.noise_bias[i]) for i in index]}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
