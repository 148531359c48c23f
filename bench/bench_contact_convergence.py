#!/usr/bin/python3
"""m-convergence at a fixed horizon: examples/brazil/in.brazil_53.61 (fixed G_c and pulse) with
the horizon held at --horizon and the spacing dx = horizon / m for each m of --m, for each
contact law. Prints the peak splitting stress and the strain rate of each run, the change
between successive m, and the observed order of convergence of the peak from the last three
(p = log(|P_m1 - P_m2| / |P_m2 - P_m3|) / log(h_1 / h_2) for equal-ratio spacings; for unequal
ones the three-point formula is solved numerically).

Usage: bench/bench_contact_convergence.py [--laws hertz] [--horizon 1.2e-3] [--m 3 4 5]
                                          [--json FILE] [--ranks N] [--out DIR]
On 2 cores: m = 3, 4, 5 at a 1.2 mm horizon take about 15 s, 1.5 min and 6 min.
"""

import argparse
import json
import tempfile
from pathlib import Path

from bench_contact_offsets import add_run_arguments, run  # noqa: E402  (same folder)
from scipy.optimize import brentq


def observed_order(h, f):
    """Order p of f(h) = f0 + C h^p through three points (h descending)."""
    d1, d2 = f[0] - f[1], f[1] - f[2]
    if d1 == 0.0 or d2 == 0.0 or d1 * d2 < 0.0:
        return float("nan")           # not monotone: no asymptotic order
    ratio = d1 / d2

    def g(p):
        return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - ratio
    try:
        return brentq(g, 0.05, 12.0)
    except ValueError:
        return float("nan")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--laws", nargs="+", default=["hertz"])
    parser.add_argument("--horizon", type=float, default=1.2e-3, help="m")
    parser.add_argument("--m", nargs="+", type=float, default=[3, 4, 5])
    add_run_arguments(parser)
    args = parser.parse_args(argv)
    out = args.out or Path(tempfile.mkdtemp(prefix="bench_conv_"))
    rows = []
    print(f"{'law':>10} {'m':>4} {'dx mm':>7} {'peak MPa':>9} {'rate 1/s':>9} {'wall s':>7}",
          flush=True)
    for law in args.laws:
        group = []
        for m in args.m:
            dx = args.horizon / m
            r = run(law, dx, 0.0, 0.0, out, args.ranks,
                    dict(horizon=args.horizon * 1.00003, dg=args.dg,  # as 3.0001 dx
                         gc=args.gc, amp=args.amp))
            r.update(m=m, horizon=args.horizon)
            group.append(r)
            change = ""
            if len(group) > 1:
                change = f"  change {100 * (r['peak_MPa'] / group[-2]['peak_MPa'] - 1):+.1f}%"
            print(f"{law:>10} {m:4g} {dx * 1e3:7.4f} {r['peak_MPa']:9.1f} {r['rate_per_s']:9.2f} "
                  f"{r['wall_s']:7.1f}{change}", flush=True)
        if len(group) >= 3:
            h = [g["dx"] for g in group[-3:]]
            p = observed_order(h, [g["peak_MPa"] for g in group[-3:]])
            print(f"{law:>10} observed order of the peak (last three m): {p:.2f}", flush=True)
        rows += group
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
