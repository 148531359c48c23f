#!/usr/bin/python3
"""Coverage of diagnose's quoted uncertainties and its false-positive rate, on planted data.

Each case plants one effect (cycling through the registry's effects, each strength drawn
log-uniformly from the effect's blind ranges with the case's seed) in two simulated lab
tests (pulse amplitudes 250 and 400 MPa at 30 1/s, 1% gauge noise: the blind tests' set-up),
runs `bin/peri-shpb diagnose` on them, and compares the fitted value with the planted one
in the search's coordinate (the log of the parameter where the registry searches the log):
pull = (u_fit - u_true) / sigma_u. Null sets plant nothing; for each, the largest scaled
misfit drop over the extensions is what a calibrated significance threshold must exceed.

Prints a row per case, then the fraction of truths inside 1 and 2 sigma (goals 55-80% and
at least 90%), the mean pull, the false-positive rate of the current threshold on the null
sets and the nulls' largest scaled drops (their 95th percentile is the threshold with a 5%
false-positive rate, once there are enough). Writes DIR/coverage.json; runs are kept in
DIR/case-<k>/ and reused when the bench is run again with the same --out.

Usage: bench/bench_diagnose_coverage.py --out DIR [--cases 12] [--nulls 10] [--null-offset K]
       [--case-offset K] [--seed 0] [--effects LIST] [--only LIST] [--candidates LIST]
       [--max-evaluations N] [--noise F] [--resolution R] [--noise-bias simulated|bootstrap]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.diagnose import DEFAULT_NOISE_BIAS, NOISE_BIAS  # noqa: E402
from peri_shpb.effects import EFFECTS, GC_LAWS, blind_strength  # noqa: E402
from peri_shpb.selection import SIGNIFICANT_DELTA_CHI2  # noqa: E402

CLI = ROOT / "bin" / "peri-shpb"
AMPLITUDES = (250e6, 400e6)


def run(*args):
    proc = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(map(str, args[:2]))} failed:\n{proc.stdout[-2000:]}"
                         f"{proc.stderr[-2000:]}")


def cases(count: int, nulls: int, seed: int, names: list, null_offset: int = 0,
          case_offset: int = 0) -> list:
    """[(label, effect or None, planted value or None, seed)]: the planted cases
    case_offset + 1 .. case_offset + count, the effects in turn, then the null sets
    null_offset + 1 .. null_offset + nulls (the same sets whatever the offsets, so that two
    calls can share the cases and nulls between them and a later call reuses both)."""
    out = []
    for k in range(case_offset, case_offset + count):
        name = names[k % len(names)]
        rng = np.random.default_rng([seed, k])
        out.append((f"case-{k + 1}", name, blind_strength(rng, name),
                    int(rng.integers(1 << 30))))
    for k in range(null_offset, null_offset + nulls):
        rng = np.random.default_rng([seed, 1000 + k])
        out.append((f"null-{k + 1}", None, None, int(rng.integers(1 << 30))))
    return out


def diagnose_case(where: Path, name, value, seed: int, noise: float,
                  max_evaluations: int, candidates: list | None,
                  amplitudes: tuple = AMPLITUDES, resolution: str = "quick",
                  noise_bias: str = DEFAULT_NOISE_BIAS) -> dict:
    """The case's report.json, made or reused: `name` = `value` planted (None: nothing) in
    one test per pulse amplitude, diagnosed blind, first cause only, both at `resolution`
    (a coarser one than quick only for a quick form: it checks the path, not the
    numbers), with diagnose's --noise-bias `noise_bias`."""
    report = where / "diagnosis" / "report.json"
    if report.exists():
        return json.loads(report.read_text())
    rng = np.random.default_rng(seed)
    for k, amplitude in enumerate(amplitudes):
        test = where / "lab" / f"test{k + 1}"
        if not (test / "gauges.csv").exists():
            effect = [] if name is None else ["--effect", f"{name}={value:.6g}"]
            run("plant", "--rate", 30, "--amplitude", amplitude, "--noise", noise,
                "--seed", int(rng.integers(1 << 30)), "--out", test,
                "--resolution", resolution, *effect)
    tried = ["--effects", ",".join(candidates)] if candidates else []
    run("diagnose", where / "lab", "--out", where / "diagnosis", "--max-causes", 1,
        "--resolution", resolution, "--noise-bias", noise_bias,
        "--max-evaluations", max_evaluations, *tried)
    return json.loads(report.read_text())


def add_diagnosis_options(parser):
    """The options of diagnose_case's diagnosis, shared with the power bench."""
    parser.add_argument("--candidates", type=lambda s: [x for x in s.split(",") if x],
                        metavar="LIST", help="the extensions diagnose tries (default: all; "
                        "a subset for a quick form)")
    parser.add_argument("--max-evaluations", type=int, default=5)
    parser.add_argument("--resolution", default="quick",
                        help="of the planted tests and the diagnosis (default quick; a "
                             "coarser spacing only for a quick form of the bench)")
    parser.add_argument("--noise-bias", choices=list(NOISE_BIAS), default=DEFAULT_NOISE_BIAS,
                        help="diagnose's footing of simulated against noisy measured "
                             f"features (default {DEFAULT_NOISE_BIAS}, diagnose's own)")


def pull(name: str, value: float, entry: dict) -> float | None:
    """(u_fit - u_true) / sigma_u in the search's coordinate; None without an uncertainty."""
    search = EFFECTS[name].search
    sigma = entry.get("uncertainty")
    if sigma is None or not sigma > 0:
        return None
    u_fit, u_true = search.to_u(entry["value"]), search.to_u(value)
    sigma_u = sigma / entry["value"] if search.log else sigma
    return (u_fit - u_true) / sigma_u


def largest_scaled_drop(report: dict) -> float:
    return max(e["scaled_misfit_drop"] for e in report["evidence"]["extensions"].values())


def summarise(rows: list, nulls: list) -> dict:
    pulls = np.array([r["pull"] for r in rows if r["pull"] is not None])
    found = [r for r in rows if r["named"]]
    drops = np.array([n["largest_scaled_drop"] for n in nulls])
    summary = {
        "cases": len(rows), "named": len(found),
        "with_uncertainty": int(pulls.size),
        "inside_1_sigma": float(np.mean(np.abs(pulls) <= 1)) if pulls.size else None,
        "inside_2_sigma": float(np.mean(np.abs(pulls) <= 2)) if pulls.size else None,
        "mean_pull": float(np.mean(pulls)) if pulls.size else None,
        "rms_pull": float(np.sqrt(np.mean(pulls ** 2))) if pulls.size else None,
        "nulls": len(nulls),
        "false_positives": int(sum(n["cause"] != "none" for n in nulls)),
        "threshold": SIGNIFICANT_DELTA_CHI2,
        "null_largest_scaled_drops": sorted(float(d) for d in drops),
    }
    summary["false_positive_rate"] = (summary["false_positives"] / len(nulls)) if nulls \
        else None
    # the empirical threshold for a 5% false-positive rate needs 20 nulls to be more than
    # the largest of them
    summary["threshold_at_5_percent"] = (float(np.quantile(drops, 0.95))
                                         if drops.size >= 20 else None)
    return summary


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")
    parser.add_argument("--cases", type=int, default=12)
    parser.add_argument("--nulls", type=int, default=10)
    parser.add_argument("--null-offset", type=int, default=0, metavar="K",
                        help="start at null set K+1 (two calls on separate cores share the "
                             "nulls: --nulls 5 and --null-offset 5 --nulls 5)")
    parser.add_argument("--case-offset", type=int, default=0, metavar="K",
                        help="start at planted case K+1 (as --null-offset for the cases)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--effects", type=lambda s: [x for x in s.split(",") if x],
                        default=list(EFFECTS), metavar="LIST",
                        help="effects the cases cycle through (default: the registry's)")
    parser.add_argument("--only", type=lambda s: [x for x in s.split(",") if x],
                        metavar="LIST", help="diagnose only the planted cases of these "
                        "effects, with the labels and seeds they have in the full cycle "
                        "(to re-run them after a change that touches only them)")
    parser.add_argument("--noise", type=float, default=0.01)
    add_diagnosis_options(parser)
    args = parser.parse_args()
    unknown = [n for n in args.effects + (args.candidates or []) + (args.only or [])
               if n not in EFFECTS]
    if unknown:
        parser.error(f"unknown effect(s) {', '.join(unknown)}: use {', '.join(EFFECTS)}")
    for option in ("null_offset", "case_offset"):
        if getattr(args, option) < 0:
            parser.error(f"--{option.replace('_', '-')} must be 0 or more, not "
                         f"{getattr(args, option)}")
    args.out.mkdir(parents=True, exist_ok=True)
    todo = cases(args.cases, args.nulls, args.seed, args.effects, args.null_offset,
                 args.case_offset)
    if args.only:
        todo = [case for case in todo if case[1] is None or case[1] in args.only]
    rows, nulls = [], []
    start = time.time()
    planted = sum(case[1] is not None for case in todo)
    print(f"{planted} planted cases and {args.nulls} null sets, 2 tests each, "
          f"{100 * args.noise:g}% gauge noise, resolution {args.resolution}, noise bias "
          f"{args.noise_bias}", flush=True)
    made = 0              # cases diagnosed in this call: the pace leaves out reused ones
    for k, (label, name, value, seed) in enumerate(todo):
        reused = (args.out / label / "diagnosis" / "report.json").exists()
        report = diagnose_case(args.out / label, name, value, seed, args.noise,
                               args.max_evaluations, args.candidates,
                               resolution=args.resolution, noise_bias=args.noise_bias)
        if name is None:
            nulls.append({"case": label, "cause": report["cause"],
                          "largest_scaled_drop": largest_scaled_drop(report)})
            line = (f"{label}: cause {report['cause']}, largest scaled drop "
                    f"{nulls[-1]['largest_scaled_drop']:.1f}")
        else:
            entry = report["parameters"][name]
            allowed = GC_LAWS if name in GC_LAWS else {name}
            p = pull(name, value, entry)
            rows.append({"case": label, "effect": name, "planted": value,
                         "fitted": entry["value"], "uncertainty": entry["uncertainty"],
                         "pull": p, "cause": report["cause"],
                         "named": report["cause"] in allowed,
                         "search_stopped": entry["search_stopped"]})
            sigma = "-" if entry["uncertainty"] is None else f"{entry['uncertainty']:.3g}"
            line = (f"{label}: {name} planted {value:.4g}, fitted {entry['value']:.4g} +- "
                    f"{sigma} {entry['unit']}, pull "
                    f"{'-' if p is None else f'{p:+.2f}'}, cause {report['cause']}")
        elapsed = time.time() - start
        made += not reused
        left = f"about {elapsed / made * (len(todo) - k - 1) / 60:.0f} min left" if made \
            else "reused"
        print(f"[{elapsed / 60:5.1f} min, {left}] {line}", flush=True)
    summary = summarise(rows, nulls)
    (args.out / "coverage.json").write_text(json.dumps(
        {"summary": summary, "noise_bias": args.noise_bias, "cases": rows, "nulls": nulls},
        indent=2) + "\n")

    def pct(x):
        return "-" if x is None else f"{100 * x:.0f}%"

    print(f"named the planted effect: {summary['named']}/{summary['cases']}")
    print(f"truths inside 1 sigma: {pct(summary['inside_1_sigma'])} (goal 55-80%), inside "
          f"2 sigma: {pct(summary['inside_2_sigma'])} (goal >= 90%), of "
          f"{summary['with_uncertainty']} fits with an uncertainty")
    if summary["mean_pull"] is not None:
        print(f"mean pull {summary['mean_pull']:+.2f}, RMS pull {summary['rms_pull']:.2f}")
    if nulls:
        print(f"false positives at the threshold {SIGNIFICANT_DELTA_CHI2}: "
              f"{summary['false_positives']}/{summary['nulls']}; the nulls' largest scaled "
              f"drops: {', '.join(f'{d:.1f}' for d in summary['null_largest_scaled_drops'])}")
        if summary["threshold_at_5_percent"] is not None:
            print(f"threshold for a 5% false-positive rate: "
                  f"{summary['threshold_at_5_percent']:.1f}")
    print(f"coverage.json in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
