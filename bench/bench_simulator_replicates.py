#!/usr/bin/python3
"""The simulator's own scatter, from replicates: one test simulated at several lattice origins.

diagnose's sigma of a feature is the measured noise and, in quadrature, a floor for the
simulation's own scatter (diagnose.MODEL_FLOOR: 1% of the peak, 2% of the time to peak and
the rates, 3% of the apparent modulus; WAVE_FLOOR, 1% of the incident peak, for the 16
windowed waves), taken as independent between features. This bench measures that scatter
instead of assuming it: each TEST_DIR is simulated as diagnose simulates it (its incident
wave, its window, the simulated footing: the test's own gauge noise on the simulated
record), with the same physics (--effect, default the baseline) at --replicates lattice
origins (the first (0, 0), the others a scrambled Halton set in [0, 1)^2 spacings), an
arbitrary choice no feature should depend on. It prints, per feature, the replicates'
standard deviation against the floor; the misfit their scatter alone adds to a run, in
diagnose's sigma (the sum of sd^2 / sigma^2, against the number of features); and how
much of that scatter one direction holds (the first principal component of the scatter in
sigma units): near 1 when the features of a run move together, as one failure moving
every feature would make them, 1 / n_features when they are independent, as the misfit
assumes. With R replicates at most R - 1 directions can be seen.

Usage: bench/bench_simulator_replicates.py TEST_DIR [TEST_DIR ...] --out DIR
           [--replicates 8] [--effect NAME=VALUE] [--resolution quick] [--seed 0]
Runs are kept in DIR and reused when the command is run again.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy.stats import qmc

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.data import load_test  # noqa: E402
from peri_shpb.diagnose import (WAVE_KEYS, feature_floor, measure_waveform_test,  # noqa: E402
                                run_window, simulated_features)
from peri_shpb.effects import BASELINE_MATERIAL  # noqa: E402
from peri_shpb.features import FEATURES  # noqa: E402
from peri_shpb.errors import PeriShpbError  # noqa: E402
from peri_shpb.selection import effective_number  # noqa: E402
from peri_shpb.simulate import parse_effects, simulate_measured  # noqa: E402

NAMES = list(FEATURES) + list(WAVE_KEYS)


def lattice_origins(count: int, seed: int) -> list[tuple[float, float]]:
    """(0, 0), the decks' own origin, then count - 1 points of a scrambled Halton sequence
    in [0, 1)^2 (in spacings): spread over the cell, not clustered as random draws are,
    for any count (Sobol's balance needs a power of 2)."""
    if count < 3:
        raise ValueError("at least 3 replicates are needed for a spread and a direction")
    points = qmc.Halton(d=2, scramble=True, seed=seed).random(count - 1)
    return [(0.0, 0.0)] + [(float(x), float(y)) for x, y in np.round(points, 4) % 1.0]


def replicate_scatter(replicates: np.ndarray, sigma: np.ndarray, floor: np.ndarray) -> dict:
    """Statistics of `replicates` [replicate, feature] (NaN where a run lacks a feature)
    against diagnose's `sigma` and `floor` of each feature (absolute): per feature the
    standard deviation and its ratio to the floor; over the features every replicate has,
    the expected misfit the scatter adds, sum sd^2 / sigma^2, and the share of the scatter
    (in sigma units) in its largest principal direction, with the participation ratio of
    the scaled covariance's eigenvalues (the number of independent directions)."""
    x = np.asarray(replicates, dtype=float)
    sigma, floor = np.asarray(sigma, dtype=float), np.asarray(floor, dtype=float)
    if x.ndim != 2 or x.shape[0] < 3 or x.shape[1] != sigma.size or sigma.size != floor.size:
        raise ValueError("replicates must be [replicate >= 3, feature], with one sigma and "
                         "one floor per feature")
    complete = np.all(np.isfinite(x), axis=0) & (sigma > 0)
    sd = np.full(x.shape[1], np.nan)
    sd[complete] = np.std(x[:, complete], axis=0, ddof=1)
    ratio = np.where(floor > 0, sd / np.where(floor > 0, floor, 1.0), np.nan)
    z = x[:, complete] / sigma[complete]
    z = z - z.mean(axis=0)
    covariance = z.T @ z / (x.shape[0] - 1)
    eigen = np.clip(np.linalg.eigvalsh(covariance), 0.0, None)[::-1]
    total = float(eigen.sum())
    return {"sd": sd, "sd_over_floor": ratio, "features": int(complete.sum()),
            "misfit_added": total,
            "first_direction_share": float(eigen[0] / total) if total > 0 else float("nan"),
            "directions": effective_number(covariance) if total > 0 else float("nan")}


def replicate_features(test_dir: Path, out: Path, origins: list, effects: dict,
                       resolution: str, seed: int):
    """diagnose's view of the test (its features, noise, sigma and floor) and the simulated
    features of each replicate, run or reused from `out`."""
    test = measure_waveform_test(load_test(test_dir), seed)
    floor = feature_floor(test.values, test.incident_peak)
    rows = []
    for k, origin in enumerate(origins):
        where = out / f"origin-{origin[0]:.4f}-{origin[1]:.4f}"
        done = where / "features.json"
        if not done.exists():
            simulate_measured(test_dir, where, resolution=resolution,
                              material=BASELINE_MATERIAL, rate=test.rate, effects=effects,
                              quiet=True, lattice_origin=origin,
                              **run_window(test.span_s, effects))
            values = simulated_features(load_test(where), test)
            done.write_text(json.dumps([None if not np.isfinite(v) else float(v)
                                        for v in values]) + "\n")
        rows.append([np.nan if v is None else v for v in json.loads(done.read_text())])
        print(f"  {test_dir.name}: replicate {k + 1}/{len(origins)} at origin "
              f"({origin[0]:.3f}, {origin[1]:.3f}): peak {rows[-1][0]:.1f}", flush=True)
    return test, floor, np.array(rows, dtype=float)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tests", nargs="+", type=Path, metavar="TEST_DIR")
    parser.add_argument("--out", type=Path, required=True, help="runs kept and reused here")
    parser.add_argument("--replicates", type=int, default=8)
    parser.add_argument("--effect", action="append", default=[], metavar="NAME=VALUE",
                        help="physics of every replicate (default: the baseline)")
    parser.add_argument("--resolution", default="quick")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, help="also write the figures here")
    args = parser.parse_args()
    if args.replicates < 3:
        parser.error("--replicates must be at least 3")
    try:
        effects = parse_effects(args.effect)       # simulate's own check of NAME=VALUE
    except PeriShpbError as e:
        parser.error(str(e))
    origins = lattice_origins(args.replicates, args.seed)
    results = {}
    for k, directory in enumerate(args.tests):
        test, floor, rows = replicate_features(directory, args.out / directory.name, origins,
                                               effects, args.resolution, args.seed + k)
        s = replicate_scatter(rows, test.sigma, floor)
        results[str(directory)] = {"origins": origins, "replicate_features": rows.tolist(),
                                   **{key: (v.tolist() if isinstance(v, np.ndarray) else v)
                                      for key, v in s.items()}}
        print(f"{directory}: {args.replicates} lattice origins, {s['features']} features")
        print(f"  {'feature':28s} {'mean':>11s} {'sd':>10s} {'sd/mean':>8s} {'sd/floor':>8s}")
        for j, name in enumerate(NAMES):
            mean = float(np.nanmean(rows[:, j]))
            print(f"  {name:28s} {mean:11.4g} {s['sd'][j]:10.3g} "
                  f"{abs(s['sd'][j] / mean) if mean else np.nan:8.2%} "
                  f"{s['sd_over_floor'][j]:8.2f}")
        print(f"  misfit the scatter adds to a run: {s['misfit_added']:.2f} over "
              f"{s['features']} features; first direction {s['first_direction_share']:.0%} "
              f"of it ({s['directions']:.1f} independent directions, at most "
              f"{args.replicates - 1} visible)", flush=True)
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
