#!/usr/bin/python3
"""Power of diagnose: the weakest strength of an effect that it names, at each gauge noise.

For each strength of --strengths (the effect's parameter, listed from the weakest to the
strongest) and each gauge noise of --noise, the effect is planted in --tests simulated lab
tests at 30 1/s (pulse amplitudes spread evenly over 250-400 MPa; each test's noise from its
own seed), and `bin/peri-shpb diagnose` runs blind on them (every extension tried, first
cause only: the blind tests' protocol). Each row gives whether the effect was named (either
law of G_c for a rate law), the fitted value with its uncertainty, and the planted
effect's scaled misfit drop against the significance threshold. The weakest strength found
is the weakest from which every stronger one listed is named too. Writes DIR/power.json;
runs are kept in DIR/<effect>-<strength>-noise<noise>/ and reused when the bench is run
again with the same --out.

Usage: bench/bench_diagnose_power.py --out DIR --effect NAME --strengths LIST
       [--noise 0.01,0.02] [--tests 3] [--seed 0] [--candidates LIST] [--max-evaluations N]
       [--resolution R] [--noise-bias simulated|bootstrap]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
sys.path.insert(0, str(ROOT / "bench"))
from bench_diagnose_coverage import add_diagnosis_options, diagnose_case  # noqa: E402
from peri_shpb.effects import EFFECTS, GC_LAWS  # noqa: E402
from peri_shpb.selection import SIGNIFICANT_DELTA_CHI2  # noqa: E402


def amplitudes(tests: int) -> tuple:
    return tuple(np.linspace(250e6, 400e6, tests)) if tests > 1 else (325e6,)


def row_of(name: str, strength: float, noise: float, report: dict) -> dict:
    entry = report["parameters"].get(name, {})
    extension = report["evidence"]["extensions"].get(name, {})
    allowed = GC_LAWS if name in GC_LAWS else {name}
    return {"strength": strength, "noise": noise, "cause": report["cause"],
            "named": report["cause"] in allowed, "fitted": entry.get("value"),
            "uncertainty": entry.get("uncertainty"),
            "scaled_misfit_drop": extension.get("scaled_misfit_drop"),
            "significant": extension.get("significant")}


def weakest_found(rows: list, strengths: list, noise: float):
    """The weakest strength from which every stronger one is named, at this noise; None
    when the strongest is not named."""
    named = {r["strength"]: r["named"] for r in rows if r["noise"] == noise}
    found = None
    for strength in reversed(strengths):
        if not named.get(strength):
            break
        found = strength
    return found


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")
    parser.add_argument("--effect", required=True, choices=list(EFFECTS))

    def floats(text):
        return [float(x) for x in text.split(",") if x]

    parser.add_argument("--strengths", type=floats, required=True, metavar="LIST",
                        help="the effect's parameter, from the weakest to the strongest")
    parser.add_argument("--noise", type=floats, default=[0.01, 0.02], metavar="LIST",
                        help="gauge noise, relative to each gauge's largest reading")
    parser.add_argument("--tests", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    add_diagnosis_options(parser)
    args = parser.parse_args()
    unknown = [n for n in args.candidates or [] if n not in EFFECTS]
    if unknown:
        parser.error(f"unknown effect(s) {', '.join(unknown)}: use {', '.join(EFFECTS)}")
    if args.tests < 2:
        parser.error("--tests must be at least 2 (diagnose's held-out check)")
    if any(not 0 < n < 1 for n in args.noise):
        parser.error("--noise values must lie in (0, 1)")
    args.out.mkdir(parents=True, exist_ok=True)
    unit = EFFECTS[args.effect].unit
    todo = [(s, n) for n in args.noise for s in args.strengths]
    print(f"{args.effect} at {len(args.strengths)} strengths x {len(args.noise)} noise levels, "
          f"{args.tests} tests each, resolution {args.resolution}, noise bias "
          f"{args.noise_bias}", flush=True)
    rows, start, made = [], time.time(), 0
    for k, (strength, noise) in enumerate(todo):
        where = args.out / f"{args.effect}-{strength:g}-noise{noise:g}"
        reused = (where / "diagnosis" / "report.json").exists()
        seed = int(np.random.default_rng([args.seed, k]).integers(1 << 30))
        report = diagnose_case(where, args.effect, strength, seed, noise,
                               args.max_evaluations, args.candidates,
                               amplitudes(args.tests), args.resolution, args.noise_bias)
        rows.append(row_of(args.effect, strength, noise, report))
        r = rows[-1]
        made += not reused
        elapsed = time.time() - start
        left = f"about {elapsed / made * (len(todo) - k - 1) / 60:.0f} min left" if made \
            else "reused"
        fitted = "-" if r["fitted"] is None else (
            f"{r['fitted']:.4g}" + ("" if r["uncertainty"] is None
                                    else f" +- {r['uncertainty']:.3g}"))
        drop = "-" if r["scaled_misfit_drop"] is None else f"{r['scaled_misfit_drop']:.1f}"
        print(f"[{elapsed / 60:5.1f} min, {left}] {args.effect} = {strength:g} {unit}, noise "
              f"{100 * noise:g}%: cause {r['cause']}, fitted {fitted}, scaled drop {drop} "
              f"(threshold {SIGNIFICANT_DELTA_CHI2})", flush=True)
    weakest = {f"{n:g}": weakest_found(rows, args.strengths, n) for n in args.noise}
    (args.out / "power.json").write_text(json.dumps(
        {"effect": args.effect, "unit": unit, "tests": args.tests,
         "noise_bias": args.noise_bias, "rows": rows,
         "weakest_found": weakest}, indent=2) + "\n")
    for noise, found in weakest.items():
        print(f"weakest found at {100 * float(noise):g}% noise: "
              + ("none of those listed" if found is None else f"{found:g} {unit}"))
    print(f"power.json in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
