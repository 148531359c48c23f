#!/usr/bin/python3
"""Where a diagnosis run may stop: the summary rows of `diagnose` need only the peak and the
strain rate of the loading branch, so their runs could end once the splitting stress has
fallen to half its peak (brazil.include fail_drop 0.5) instead of a fifth (0.2, the study's
rule, which also lets the fracture run on). Re-runs the final run of summary-row evaluations
of a diagnosis directory with fail_drop 0.2 and 0.5 side by side, at the same pulse, effects
and discretisation, and prints the peak and strain-rate differences and the time saved.

Usage: bench/bench_fail_drop.py DIAGNOSIS_DIR [--most N] [--out DIR]
  DIAGNOSIS_DIR: a diagnose --out directory (e.g. out/study/diagnosis after make run)
"""

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.simulate import default_tmax, run_once, spacing  # noqa: E402


def evaluations(diagnosis: Path):
    """(directory, summary.json) of every finished summary-row evaluation."""
    for summary in sorted(diagnosis.glob("runs/*/summary_*/*/summary.json")):
        yield summary.parent, json.loads(summary.read_text())


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("diagnosis", type=Path)
    parser.add_argument("--most", type=int, default=12, help="evaluations to re-run")
    parser.add_argument("--drop", type=float, default=0.5)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    out = args.out or Path(tempfile.mkdtemp(prefix="bench_fail_drop_"))
    found = list(evaluations(args.diagnosis))
    if not found:
        raise SystemExit(f"{args.diagnosis}: no summary-row evaluations (runs/*/summary_*/*)")
    step = max(1, len(found) // args.most)
    chosen = found[::step][: args.most]
    print(f"{len(chosen)} of {len(found)} evaluations, fail_drop {args.drop} against 0.2, "
          "each pair run side by side (one after the other, one rank)")
    print(f"{'evaluation':>40} {'peak 0.2':>9} {'peak':>9} {'d peak':>8} {'rate 0.2':>8} "
          f"{'rate':>7} {'d rate':>7} {'wall 0.2':>8} {'wall':>6}")
    worst_peak = worst_rate = 0.0
    walls = {0.2: 0.0, args.drop: 0.0}
    for k, (where, info) in enumerate(chosen):
        final = min(info["runs"], key=lambda r: abs(r["strain_rate_per_s"] /
                                                     info["target_strain_rate_per_s"] - 1))
        rate = info["target_strain_rate_per_s"]
        got = {}
        for drop in (0.2, args.drop):
            started = time.time()
            result = run_once(final["amplitude_Pa"], spacing(info["resolution"]), rate,
                              out / f"run{k}_{drop:g}", 1, info["pulse_duration_s"],
                              default_tmax(info["pulse_duration_s"], rate),
                              "ZrB2-SiC-static", True,
                              {n: e["value"] for n, e in info["effects"].items()},
                              info["horizon_m"], info["contact"], fail_drop=drop)
            walls[drop] += time.time() - started
            got[drop] = (result.summary["peak_stress_MPa"], result.summary["strain_rate_per_s"],
                         time.time() - started)
        (p0, r0, w0), (p1, r1, w1) = got[0.2], got[args.drop]
        d_peak, d_rate = p1 / p0 - 1, r1 / r0 - 1
        worst_peak, worst_rate = max(worst_peak, abs(d_peak)), max(worst_rate, abs(d_rate))
        name = f"{where.parent.name}/{where.name}"[-40:]
        print(f"{name:>40} {p0:9.2f} {p1:9.2f} {100 * d_peak:+7.3f}% {r0:8.3f} {r1:7.3f} "
              f"{100 * d_rate:+6.2f}% {w0:8.1f} {w1:6.1f}", flush=True)
    print(f"largest difference: peak {100 * worst_peak:.3f}%, strain rate {100 * worst_rate:.2f}%; "
          f"wall time {walls[args.drop]:.0f} s against {walls[0.2]:.0f} s "
          f"({walls[0.2] / max(walls[args.drop], 1e-9):.2f}x faster)")


if __name__ == "__main__":
    main()
