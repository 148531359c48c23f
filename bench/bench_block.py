#!/usr/bin/python3
"""A large elastic PD block (delta = 3 dx, ZrB2-SiC, no bond breaks): time per bond per step on
one rank, and the speed-up on two ranks, measured side by side in one invocation; with
--baseline BUILD, the same runs of another build of the plugin alternate with these ones and
the ratios between the two are printed too.

Usage: bench/bench_block.py [--n NX NY NZ] [--steps S] [--repeat K] [--baseline BUILD]
"""

import argparse
import os
import platform
import re
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "decks"))
import lmprun  # noqa: E402
from lmprun import run_ok  # noqa: E402

DECK = """
units           si
boundary        s s s
atom_style      peri
atom_modify     map array
lattice         sc {dx}
region          box block 0 {nx} 0 {ny} 0 {nz}
create_box      1 box
create_atoms    1 box
set             group all density 4750
set             group all volume {vol!r}
pair_style      peri/pmb/rate rate constant 30.0
pair_coeff      * * youngs 500e9 horizon {delta!r} gc linear 27.13 43.80
neighbor        {skin!r} bin
velocity        all create 1e-20 4928 dist gaussian units box
variable        vx atom 0.5*sin(PI*x/({nx}*{dx}))
velocity        all set v_vx NULL NULL units box
fix             1 all nve
fix             PD all peri/dg
timestep        {dt!r}
thermo_style    custom step pe ke f_PD[3] f_PD[2]
thermo          {steps}
run             {steps}
"""


def pair_time(log):
    m = re.search(r"^Pair\s+\|\s+([0-9.eE+-]+)\s+\|\s+([0-9.eE+-]+)\s+\|\s+([0-9.eE+-]+)", log, re.M)
    return float(m.group(3))    # the slowest rank bounds the step


def cpu_use(log):
    m = re.search(r"^([0-9.]+)% CPU use with", log, re.M)
    return float(m.group(1)) if m else float("nan")


def load_average():
    return " ".join(f"{v:.2f}" for v in os.getloadavg())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs=3, default=[60, 60, 56])
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=3,
                    help="alternate the runs K times and keep each one's best: a shared "
                         "virtual machine's speed drifts from run to run")
    ap.add_argument("--baseline", type=Path, default=None,
                    help="build directory of another PERI-SHPB build to time against")
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    args = ap.parse_args()
    nx, ny, nz = args.n
    dx = 1e-4
    deck = DECK.format(nx=nx, ny=ny, nz=nz, dx=dx, vol=dx**3, delta=3.0001 * dx,
                       skin=0.3 * dx, dt=0.2 * dx / 10260.0, steps=args.steps)
    work = Path(tempfile.mkdtemp(prefix="bench_block_"))
    builds = {"this": Path(os.environ.get("PERI_SHPB_BUILD", lmprun.ROOT / "build"))}
    if args.baseline:
        builds["baseline"] = args.baseline.resolve()
    print(f"load average at the start: {load_average()} (2 cores)")
    rows = {}
    for k in range(args.repeat):
        for np_ in args.ranks:
            for name, build in builds.items():
                print(f"[{k + 1}/{args.repeat}] {name}: {args.steps} steps on {np_} rank(s) ...",
                      flush=True)
                lmprun.ENV["PERI_SHPB_BUILD"] = str(build)
                res = run_ok(deck, work / f"{name}_np{np_}", np=np_)
                t = res.thermo()
                bonds = t["f_PD[3]"][-1]
                assert t["f_PD[2]"][-1] == 0, "bonds broke in the elastic benchmark"
                natoms = int(re.search(r"Created (\d+) atoms", res.log).group(1))
                row = dict(loop=res.loop_time(), pair=pair_time(res.log), bonds=bonds,
                           natoms=natoms, cpu=cpu_use(res.log))
                key = (name, np_)
                if key not in rows or row["loop"] < rows[key]["loop"]:
                    rows[key] = row
    print()
    first = next(iter(rows.values()))
    print(f"machine: {platform.machine()} {os.cpu_count()} cores; {first['natoms']} particles, "
          f"{first['bonds']:.0f} bonds, {args.steps} steps, best of {args.repeat}; load average "
          f"at the end {load_average()}")
    for (name, np_), r in rows.items():
        ns = r["pair"] / (args.steps * r["bonds"]) * 1e9
        print(f"{name:>8} -np {np_}: loop {r['loop']:.3f} s, pair {r['pair']:.3f} s, "
              f"{ns:.2f} ns per bond per step (pair time x ranks: {ns * np_:.2f} ns), "
              f"{r['cpu']:.0f}% CPU")
    for name in builds:
        if (name, 1) in rows and (name, 2) in rows:
            print(f"{name:>8}: speed-up on 2 ranks (loop time): "
                  f"{rows[(name, 1)]['loop'] / rows[(name, 2)]['loop']:.2f}x (goal >= 1.85x)")
    if "baseline" in builds:
        for np_ in args.ranks:
            a, b = rows[("baseline", np_)], rows[("this", np_)]
            print(f"-np {np_}: this build is {a['pair'] / b['pair']:.2f}x the baseline in pair "
                  f"time, {a['loop'] / b['loop']:.2f}x in loop time")
    r1 = rows[("this", 1)]
    print(f"one-rank pair time per bond per step: "
          f"{r1['pair'] / (args.steps * r1['bonds']) * 1e9:.2f} ns (goal <= 2 ns, aim 1.2 ns)")


if __name__ == "__main__":
    main()
