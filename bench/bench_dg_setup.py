#!/usr/bin/python3
"""Set-up cost of fix peri/dg for each quadrature (with and without the surface correction) and
the time per step that follows, side by side in one invocation, on one rank.

A block of NX x NY x NZ particles (default 32 x 32 x 30 = 30720), delta = 3.0001 dx. Each
variant's deck times, with `shell date` stamps written between commands, the first `run 0`
(neighbor lists + family build + force set-up) and a second `run 0` (the same without the
family build): set-up = the difference. Then it runs S steps of velocity Verlet (elastic,
no bond breaks) and reports the loop time per step, per step and bond, and the ratios to
quadrature none. Shared machines drift: each variant is run --repeat times, alternating, and
the best of each is kept (the reference quadrature only once: at about 50 us a bond, its set-up
takes minutes at the default size).

Usage: bench/bench_dg_setup.py [--n NX NY NZ] [--steps S] [--repeat K]
"""

import argparse
import platform
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "decks"))
from decks import YOUNGS, block  # noqa: E402
from lmprun import run_ok  # noqa: E402

VARIANTS = [
    ("none", "quadrature none"),
    ("gauss 2", "quadrature gauss 2"),
    ("gauss 3", "quadrature gauss 3"),
    ("gauss 4", "quadrature gauss 4"),
    ("reference", "quadrature reference"),
    ("none + corr", "quadrature none correction energy"),
    ("gauss 2 + corr", "quadrature gauss 2 correction energy"),
    ("gauss 3 + corr", "quadrature gauss 3 correction energy"),
    ("gauss 4 + corr", "quadrature gauss 4 correction energy"),
    ("reference + corr", "quadrature reference correction energy"),
    ("gauss 3 + iso", "quadrature gauss 3 correction isotropic"),
]

DX = 1e-4

TAIL = """
pair_style      peri/pmb/rate
pair_coeff      * * youngs {E} horizon ${{delta}} gc constant 1e12
neighbor        {skin!r} bin
fix             PD all peri/dg {fixargs}
velocity        all create 1e-20 4928 dist gaussian units box
variable        vx atom 0.05*sin(PI*x/({nx}*{dx}))
velocity        all set v_vx NULL NULL units box
fix             1 all nve
timestep        {dt!r}
thermo_style    custom step pe f_PD[3]
thermo          {steps}
shell           date +%s.%N > t0
run             0
shell           date +%s.%N > t1
run             0
shell           date +%s.%N > t2
run             {steps}
"""


def one(tmp, name, fixargs, n, steps):
    nx, ny, nz = n
    deck = block(nx, ny, nz, dx=DX, m=3.0001) + TAIL.format(
        E=YOUNGS, skin=0.2 * DX, fixargs=fixargs, nx=nx, dx=DX, dt=2e-9, steps=steps)
    work = Path(tmp) / name.replace(" ", "_").replace("+", "p")
    res = run_ok(deck, work)
    t = [float((work / f"t{k}").read_text()) for k in range(3)]
    bonds = res.thermo(-1)["f_PD[3]"][-1]
    return {"setup": (t[1] - t[0]) - (t[2] - t[1]), "first": t[1] - t[0], "second": t[2] - t[1],
            "step": res.loop_time() / steps, "bonds": bonds}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs=3, default=[32, 32, 30])
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--only", nargs="*", help="variant names to run (default all); none is added")
    args = ap.parse_args()
    variants = VARIANTS
    if args.only:
        variants = [v for v in VARIANTS if v[0] in set(args.only) | {"none"}]
    best = {}
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(args.repeat):
            for name, fixargs in variants:
                if rep > 0 and name.startswith("reference"):
                    continue    # minutes per run at the default size: timed once
                r = one(tmp, name, fixargs, args.n, args.steps)
                print(f"  pass {rep + 1}: {name:17s} set-up {r['setup']:.3f} s, "
                      f"{r['step'] * 1e3:.2f} ms/step", flush=True)
                b = best.setdefault(name, r)
                b["setup"] = min(b["setup"], r["setup"])
                b["step"] = min(b["step"], r["step"])
    natoms = args.n[0] * args.n[1] * args.n[2]
    print(f"\nfix peri/dg set-up and step cost: {natoms} particles, delta = 3.0001 dx, 1 rank, "
          f"{platform.processor() or platform.machine()}, best of {args.repeat}")
    print(f"{'variant':18s}{'bonds':>10s}{'set-up s':>10s}{'x none':>8s}{'us/bond':>9s}"
          f"{'ms/step':>9s}{'x none':>8s}{'ns/bond/step':>14s}{'x none':>8s}")
    base = best["none"]
    for name, _ in variants:
        r = best[name]
        per_bond = r["step"] / r["bonds"] * 1e9
        base_per_bond = base["step"] / base["bonds"] * 1e9
        print(f"{name:18s}{r['bonds']:10.0f}{r['setup']:10.3f}{r['setup'] / base['setup']:8.2f}"
              f"{r['setup'] / r['bonds'] * 1e6:9.3f}{r['step'] * 1e3:9.2f}"
              f"{r['step'] / base['step']:8.2f}{per_bond:14.2f}{per_bond / base_per_bond:8.2f}")


if __name__ == "__main__":
    main()
