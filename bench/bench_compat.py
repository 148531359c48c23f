#!/usr/bin/python3
"""peri/pmb/rate/compat against LAMMPS's own peri/pmb on LAMMPS's examples/peri/in.peri.pmb
(3487 particles, 1000 steps, a cylinder shattered by an indenter), run side by side on this
machine: loop-time ratio, forces at steps 100 and 200, and the final broken-bond count.

Only the pair style lines differ between the two decks (plus output commands). With
--baseline BUILD, another build of the plugin (one from before peri/pmb/rate/compat was its own
style: `pair_style peri/pmb/rate compat`) runs the compat deck alongside.
Usage: bench/bench_compat.py [--np N] [--repeat K] [--baseline BUILD]
"""

import argparse
import os
import platform
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "decks"))
import lmprun  # noqa: E402
from lmprun import lammps_source_dir, read_dump, run_ok  # noqa: E402

OUTPUT = """
dump            f all custom 100 forces.dump id fx fy fz
dump_modify     f format float %.17g
"""


def decks():
    original = (lammps_source_dir().parent / "examples" / "peri" / "in.peri.pmb").read_text()
    assert "pair_style      peri/pmb\n" in original
    ref = original.replace("run             1000", OUTPUT + """
compute         coord all coord/atom cutoff 0.0015001
dump            c all custom 1000 counts.dump id c_coord c_1
run             1000""")
    compat = original.replace("pair_style      peri/pmb\n",
                              "pair_style      peri/pmb/rate/compat\nfix PD all peri/dg\n")
    compat = compat.replace("compute         1 all damage/atom\n", "")
    compat = compat.replace("run             1000", OUTPUT + """
thermo_style    custom step pe f_PD[2]
run             1000""")
    return ref, compat


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=1, help="alternate the two runs K times")
    ap.add_argument("--baseline", type=Path, default=None,
                    help="build directory of an older PERI-SHPB (compat as a keyword)")
    args = ap.parse_args()
    ref_deck, compat_deck = decks()
    old_deck = compat_deck.replace("pair_style      peri/pmb/rate/compat",
                                   "pair_style      peri/pmb/rate compat")
    this_build = os.environ.get("PERI_SHPB_BUILD", str(lmprun.ROOT / "build"))
    work = Path(tempfile.mkdtemp(prefix="bench_compat_"))
    times = {"peri/pmb": [], "compat": [], "baseline": []}
    print(f"load average at the start: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    for k in range(args.repeat):
        lmprun.ENV["PERI_SHPB_BUILD"] = this_build
        ref = run_ok(ref_deck, work / f"ref{k}", np=args.np)
        mine = run_ok(compat_deck, work / f"compat{k}", np=args.np)
        times["peri/pmb"].append(ref.loop_time())
        times["compat"].append(mine.loop_time())
        line = (f"[{k + 1}/{args.repeat}] loop time peri/pmb {times['peri/pmb'][-1]:.3f} s, "
                f"peri/pmb/rate/compat {times['compat'][-1]:.3f} s")
        if args.baseline:
            lmprun.ENV["PERI_SHPB_BUILD"] = str(args.baseline.resolve())
            old = run_ok(old_deck, work / f"baseline{k}", np=args.np)
            times["baseline"].append(old.loop_time())
            line += f", baseline compat {times['baseline'][-1]:.3f} s"
        print(line, flush=True)

    fr = {s: f for s, f in read_dump(work / "ref0" / "forces.dump")}
    fm = {s: f for s, f in read_dump(work / "compat0" / "forces.dump")}
    force_diff = {}
    for step in (100, 200):
        scale = max(np.max(np.abs(fr[step][c])) for c in ("fx", "fy", "fz"))
        force_diff[step] = max(np.max(np.abs(fr[step][c] - fm[step][c]))
                               for c in ("fx", "fy", "fz")) / scale
    frames = read_dump(work / "ref0" / "counts.dump")
    npartner = frames[0][1]["c_coord"]
    damage = frames[-1][1]["c_1"]
    broken_ref = np.sum(np.rint(damage * npartner)) / 2    # uniform volumes: damage = broken/n
    broken_mine = mine.thermo()["f_PD[2]"][-1]

    t_ref, t_mine = min(times["peri/pmb"]), min(times["compat"])
    print()
    print(f"machine: {platform.processor() or platform.machine()}, {platform.node()}, "
          f"-np {args.np}")
    print(f"loop time (best of {args.repeat}): peri/pmb {t_ref:.3f} s, compat {t_mine:.3f} s")
    print(f"speed-up: {t_ref / t_mine:.2f}x (goal >= 8x, aim 12x)")
    if times["baseline"]:
        t_old = min(times["baseline"])
        print(f"baseline compat {t_old:.3f} s: {t_ref / t_old:.2f}x peri/pmb; this build "
              f"{t_old / t_mine:.2f}x the baseline")
    print(f"load average at the end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    for step, d in force_diff.items():
        print(f"max relative force difference at step {step}: {d:.2e} (the trajectories part by "
              "round-off; the 1e-10 goal holds on one configuration: test_compat_vs_peri_pmb.py)")
    print(f"broken bonds after 1000 steps: peri/pmb {broken_ref:.0f}, compat {broken_mine:.0f} "
          f"({abs(broken_mine / broken_ref - 1):.3%} apart, goal <= 2%)")
    print(f"runs kept in {work}")


if __name__ == "__main__":
    main()
