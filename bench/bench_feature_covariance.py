#!/usr/bin/python3
"""How correlated diagnose's features are: the noise of one test through the reduction.

diagnose's misfit treats the features of a test (the peak, the time to peak, the rates,
P1/P2, the apparent modulus and 16 windowed face waves) as independent, each with its own
sigma. This bench makes the noisy copies diagnose makes (each gauge's own noise level added
again, the copy reduced again), more of them (--copies), and prints for each test the
correlation the copies show and what it is worth: the effective number of independent
features of the noise alone and of sigma as diagnose builds it (the copies' spread and the
floor for the simulation's own scatter in quadrature), as the participation ratio
(tr C)^2 / tr(C^2) of the correlation matrix, raw and Ledoit-Wolf-shrunk
(sklearn.covariance), and the most correlated pairs. A misfit that counts n features worth
n_eff over-counts the evidence by n / n_eff: its curvature, and so each quoted
uncertainty's inverse square, is that much too large when the evidence is spread over the
features alike.

Usage: bench/bench_feature_covariance.py TEST_DIR [TEST_DIR ...] [--copies 96] [--seed 0]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from sklearn.covariance import LedoitWolf

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.data import load_test  # noqa: E402
from peri_shpb.diagnose import WAVE_KEYS, measure_waveform_test  # noqa: E402
from peri_shpb.features import FEATURES  # noqa: E402
from peri_shpb.selection import effective_number  # noqa: E402

NAMES = list(FEATURES) + list(WAVE_KEYS)


def correlations(samples: np.ndarray, noise: np.ndarray, sigma: np.ndarray) -> dict:
    """The copies' correlation (raw and shrunk) over the features that vary, and the
    correlation of the misfit's sigma: the noise's covariance plus the floor on the
    diagonal."""
    varies = np.all(np.isfinite(samples), axis=0) & (np.nanstd(samples, axis=0) > 0)
    x = samples[:, varies]
    z = (x - x.mean(axis=0)) / x.std(axis=0)
    raw = np.corrcoef(x, rowvar=False)
    shrunk = LedoitWolf().fit(z).covariance_
    d = np.sqrt(np.diag(shrunk))
    shrunk = shrunk / np.outer(d, d)
    # sigma^2 = noise^2 + floor^2: the floor is independent between features
    s_noise, s_total = noise[varies], sigma[varies]
    total = shrunk * np.outer(s_noise, s_noise)
    total[np.diag_indices_from(total)] = s_total ** 2
    d = np.sqrt(np.diag(total))
    total = total / np.outer(d, d)
    names = [n for n, v in zip(NAMES, varies) if v]
    i, j = np.triu_indices(len(names), 1)
    order = np.argsort(-np.abs(raw[i, j]))[:5]
    return {"features": len(names),
            "effective_noise_raw": effective_number(raw),
            "effective_noise_shrunk": effective_number(shrunk),
            "effective_sigma": effective_number(total),
            "most_correlated": [(names[i[k]], names[j[k]], float(raw[i[k], j[k]]))
                                for k in order]}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tests", nargs="+", type=Path, metavar="TEST_DIR")
    parser.add_argument("--copies", type=int, default=96)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, help="also write the figures here")
    args = parser.parse_args()
    if args.copies < 8:
        parser.error("--copies must be at least 8")
    out = {}
    for k, directory in enumerate(args.tests):
        test = measure_waveform_test(load_test(directory), args.seed + k, copies=args.copies)
        c = correlations(test.noise_samples, test.noise, test.sigma)
        out[str(directory)] = c
        print(f"{directory}: {c['features']} features worth {c['effective_noise_raw']:.1f} "
              f"independent ones in the noise ({c['effective_noise_shrunk']:.1f} shrunk), "
              f"{c['effective_sigma']:.1f} with the floor; most correlated: "
              + ", ".join(f"{a}/{b} {r:+.2f}" for a, b, r in c["most_correlated"][:3]),
              flush=True)
    if len(out) > 1:
        mean = {key: float(np.mean([c[key] for c in out.values()]))
                for key in ("features", "effective_noise_raw", "effective_noise_shrunk",
                            "effective_sigma")}
        print(f"mean over {len(out)} tests: {mean['features']:.1f} features worth "
              f"{mean['effective_noise_raw']:.1f} ({mean['effective_noise_shrunk']:.1f} "
              f"shrunk), {mean['effective_sigma']:.1f} with the floor")
    if args.json:
        args.json.write_text(json.dumps(out, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
