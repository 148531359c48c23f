#!/usr/bin/python3
"""How far apart the peaks of the SHPB test (examples/shpb/in.shpb at a resolution of
bin/peri-shpb simulate) come out when only the summation order changes: the same build on 1,
2 and 3 ranks; with --baseline BUILD the same runs of another build too (whose bond loop
sums in another order), and with --gc-step a run whose G_c differs by that fraction, for
scale. The peak is the largest compressive strain of the transmitted bar's gauge, which
follows the peak load of the disc.

Usage: bench/bench_scatter.py [--resolution default] [--baseline BUILD] [--gc-step 5e-4]
"""

import argparse
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "decks"))
sys.path.insert(0, str(ROOT / "python"))
import lmprun  # noqa: E402
from lmprun import run_ok  # noqa: E402
from peri_shpb.simulate import RESOLUTIONS  # noqa: E402

SLOPE = 27.13    # the linear law of potentials/ZrB2-SiC.peri: G_c = 27.13 rate + 43.80
RATE = 13.48     # in.shpb's rate


def peak(workdir):
    lines = [l for l in (workdir / "transmitted_bar.csv").read_text().splitlines()
             if l and not l.startswith("#")]
    data = np.array([[float(w) for w in l.split(",")] for l in lines[1:]])    # after the names
    return -data[:, 1].min()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", default="default")
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--baseline", type=Path, default=None)
    ap.add_argument("--gc-step", type=float, default=5e-4,
                    help="relative change of G_c of the reference run (0: none)")
    args = ap.parse_args()
    builds = {"this": os.environ.get("PERI_SHPB_BUILD", str(lmprun.ROOT / "build"))}
    if args.baseline:
        builds["baseline"] = str(args.baseline.resolve())
    dx = RESOLUTIONS[args.resolution]
    deck = (ROOT / "examples" / "shpb" / "in.shpb").read_text()
    include = str(ROOT / "examples" / "brazil" / "brazil.include")
    work = Path(tempfile.mkdtemp(prefix="bench_scatter_"))
    common = ("-var", "dx", repr(dx), "-var", "include", include, "-var", "tpost", "0",
              "-var", "ndump", "100000000")
    peaks = {}
    for name, build in builds.items():
        lmprun.ENV["PERI_SHPB_BUILD"] = build
        for np_ in args.ranks:
            d = work / f"{name}_np{np_}"
            run_ok(deck, d, np=np_, timeout=7200, extra_args=common)
            peaks[(name, np_)] = peak(d)
            print(f"{name} -np {np_}: peak transmitted strain {peaks[(name, np_)]:.6e}",
                  flush=True)
    if args.gc_step:
        # G_c = a rate + b: a change of the slope moves G_c at the deck's rate by gc_step
        gc = SLOPE * RATE + 43.80
        slope = SLOPE + args.gc_step * gc / RATE
        lmprun.ENV["PERI_SHPB_BUILD"] = builds["this"]
        d = work / "this_gc"
        run_ok(deck, d, np=1, timeout=7200, extra_args=common + ("-var", "gc_a", repr(slope)))
        peaks[("this, G_c x (1 + step)", 1)] = peak(d)
    print()
    ref = peaks[("this", args.ranks[0])]
    for (name, np_), p in peaks.items():
        print(f"{name:>24} -np {np_}: {p:.6e} ({100 * (p / ref - 1):+.3f}% from this -np "
              f"{args.ranks[0]})")
    for name in builds:
        v = [p for (n, _), p in peaks.items() if n == name]
        print(f"{name}: spread over {len(v)} rank counts {100 * (max(v) - min(v)) / np.mean(v):.3f}%")
    allv = [p for (n, _), p in peaks.items() if n in builds]
    print(f"all runs of both builds: spread {100 * (max(allv) - min(allv)) / np.mean(allv):.3f}%")
    print(f"runs kept in {work}")


if __name__ == "__main__":
    main()
