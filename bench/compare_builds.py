#!/usr/bin/python3
"""This build of pair_style peri/pmb/rate against another one (e.g. the last commit before a
change of the bond loop) on the same deformed configuration: a 12x10x8 block, randomly
displaced by 2e-7 m (stretches of order 1e-3, some bonds broken), in every rate mode and
with partial volumes and both surface corrections. Prints the largest relative difference of
forces, per-atom energy and stress, thermo pe, pyy and pxy (from the bond loop's own tally),
and the broken-bond counts.

Usage: bench/compare_builds.py --baseline BUILD
"""

import argparse
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "decks"))
import lmprun  # noqa: E402
from lmprun import read_dump, run_ok  # noqa: E402

DECK = """
units           si
boundary        s s s
atom_style      peri
atom_modify     map array
lattice         sc 1e-4
region          box block 0 12 0 10 0 8
create_box      1 box
create_atoms    1 box
set             group all density 4750
set             group all volume 1e-12
pair_style      peri/pmb/rate {rate}
pair_coeff      * * youngs 500e9 horizon 3.0001e-4 gc linear 27.13 43.80
neighbor        3e-5 bin
fix             PD all peri/dg {dg}
variable        vx atom 20.0*sin(PI*x/12e-4)
velocity        all set v_vx 0 0 units box
fix             1 all nve
compute         pe all pe/atom
compute         st all stress/atom NULL virial
thermo_style    custom step pe pyy pxy f_PD[2]
thermo_modify   format float %.17g
run             0
displace_atoms  all random 2e-7 2e-7 2e-7 4871 units box
dump            d all custom 1 f.dump id fx fy fz c_pe c_st[1] c_st[2] c_st[4]
dump_modify     d format float %.17g
run             0
# thermo pe and pressure of the bond loop itself (no per-atom tally asked for)
undump          d
run             0
"""

CASES = {
    "rate constant": ("rate constant 30", ""),
    "rate local": ("rate local 2e-8", ""),
    "rate variable": ("rate v_r", ""),
    "gauss 2 + energy": ("rate constant 30", "quadrature gauss 2 correction energy"),
    "gauss 2 + isotropic": ("rate constant 30", "quadrature gauss 2 correction isotropic"),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, required=True)
    args = ap.parse_args()
    builds = {"baseline": str(args.baseline.resolve()),
              "this": os.environ.get("PERI_SHPB_BUILD", str(lmprun.ROOT / "build"))}
    work = Path(tempfile.mkdtemp(prefix="compare_builds_"))
    for name, (rate, dg) in CASES.items():
        out = {}
        for b, build in builds.items():
            lmprun.ENV["PERI_SHPB_BUILD"] = build
            deck = ("variable r equal 25+step\n" if "v_r" in rate else "") + \
                DECK.format(rate=rate, dg=dg)
            res = run_ok(deck, work / f"{name.replace(' ', '_')}_{b}")
            (_, dump), = read_dump(res.workdir / "f.dump")
            out[b] = (dump, res.thermo())
        (a, ta), (b, tb) = out["baseline"], out["this"]
        assert np.array_equal(a["id"], b["id"])
        cols = " ".join(f"{c} {np.max(np.abs(b[c] - a[c])) / np.max(np.abs(a[c])):.1e}"
                        for c in ("fx", "fy", "fz", "c_pe", "c_st[1]", "c_st[4]"))
        thermo = " ".join(f"{c} {abs(tb[c][-1] - ta[c][-1]) / abs(ta[c][-1]):.1e}"
                          for c in ("PotEng", "Pyy", "Pxy"))
        print(f"{name:>20}: {cols}  {thermo}  broken {ta['f_PD[2]'][-1]:.0f} / "
              f"{tb['f_PD[2]'][-1]:.0f}")


if __name__ == "__main__":
    main()
