#!/usr/bin/python3
"""Time per step of the study's SHPB deck (examples/shpb/in.shpb with brazil.include) at a
resolution of bin/peri-shpb simulate (a name, quick default fine paper, or a spacing in m),
on 1 and 2 ranks; with --baseline BUILD, another build of the plugin runs the same decks
alternately, so that the ratio is measured side by side.

Usage: bench/bench_resolution.py [--resolution 4e-4 1.5e-4] [--horizon H|3dx]
                                 [--contact penalty|hertz] [--steps N] [--baseline BUILD]
The defaults are the configuration of doc/performance.rst's figures: dx = 0.4 mm and 0.15 mm,
horizon 3 dx, penalty contact (the study's model before the objective specimen).
"""

import argparse
import os
import re
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "decks"))
sys.path.insert(0, str(ROOT / "python"))
import lmprun  # noqa: E402
from lmprun import run_ok  # noqa: E402
from peri_shpb.simulate import discretisation_variables, parse_horizon, spacing  # noqa: E402

C0 = (500e9 / 4750.0) ** 0.5
CFL = 0.2    # in.shpb's time step, in dx / c0


def timing(log):
    """Summed loop time, steps and pair time of the runs of a log."""
    loops = re.findall(r"^Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", log, re.M)
    pair = re.findall(r"^Pair\s+\|\s+[0-9.eE+-]+\s+\|\s+[0-9.eE+-]+\s+\|\s+([0-9.eE+-]+)", log, re.M)
    cpu = re.findall(r"^([0-9.]+)% CPU use", log, re.M)
    return (sum(float(t) for t, _ in loops), sum(int(n) for _, n in loops),
            sum(float(p) for p in pair), [float(c) for c in cpu])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", nargs="+", default=["4e-4", "1.5e-4"])
    ap.add_argument("--horizon", type=parse_horizon, default=None, help="m, or 3dx (default)")
    ap.add_argument("--contact", default="penalty")
    ap.add_argument("--steps", type=int, default=1000, help="steps from the start of the test")
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--baseline", type=Path, default=None)
    args = ap.parse_args()
    builds = {"this": os.environ.get("PERI_SHPB_BUILD", str(lmprun.ROOT / "build"))}
    if args.baseline:
        builds["baseline"] = str(args.baseline.resolve())
    deck = (ROOT / "examples" / "shpb" / "in.shpb").read_text()
    # the timing breakdown of every chunk of the run
    include = (ROOT / "examples" / "brazil" / "brazil.include").read_text().replace(
        "run             ${chunk} pre no post no", "run             ${chunk} pre no post yes")
    work = Path(tempfile.mkdtemp(prefix="bench_resolution_"))
    (work / "brazil.include").write_text(include)
    print(f"load average at the start: {' '.join(f'{v:.2f}' for v in os.getloadavg())} (2 cores)")
    best = {}
    for res in args.resolution:
        dx = spacing(res)
        model = discretisation_variables(dx, args.horizon, args.contact)
        tmax = args.steps * CFL * dx / C0
        for k in range(args.repeat):
            for np_ in args.ranks:
                for name, build in builds.items():
                    lmprun.ENV["PERI_SHPB_BUILD"] = build
                    d = work / f"{res}_{name}_np{np_}_{k}"
                    r = run_ok(deck, d, np=np_, timeout=7200,
                               extra_args=("-var", "dx", repr(dx), "-var", "tmax", repr(tmax),
                                           "-var", "tmin", repr(tmax), "-var", "tpost", "0",
                                           "-var", "include", str(work / "brazil.include"),
                                           "-var", "ndump", "100000000",
                                           "-var", "horizon", repr(model["horizon"]),
                                           "-var", "contact_law", model["contact_law"]))
                    loop, steps, pair, cpu = timing(r.log)
                    atoms = int(re.search(r"Created (\d+) atoms", r.log).group(1))
                    bonds = int(re.search(r"fix peri/dg: (\d+) bonds", r.log).group(1))
                    row = dict(step=loop / steps, pair=pair / steps, steps=steps, atoms=atoms,
                               bonds=bonds, cpu=sum(cpu) / max(len(cpu), 1))
                    print(f"{res} {name} -np {np_}: {1e3 * row['step']:.3f} ms per step "
                          f"({steps} steps, pair {1e3 * row['pair']:.3f} ms, {row['cpu']:.0f}% CPU)",
                          flush=True)
                    key = (res, name, np_)
                    if key not in best or row["step"] < best[key]["step"]:
                        best[key] = row
    print()
    for (res, name, np_), r in best.items():
        print(f"{res:>8} ({r['atoms']} particles, {r['bonds']} bonds) {name:>8} -np {np_}: "
              f"{1e3 * r['step']:8.3f} ms per step, pair {1e3 * r['pair']:8.3f} ms "
              f"({1e9 * r['pair'] * np_ / r['bonds']:.2f} ns per bond x ranks), {r['cpu']:.0f}% CPU")
    if args.baseline:
        for res in args.resolution:
            for np_ in args.ranks:
                a, b = best[(res, "baseline", np_)], best[(res, "this", np_)]
                print(f"{res} -np {np_}: {a['step'] / b['step']:.2f}x faster per step "
                      f"({a['pair'] / b['pair']:.2f}x in pair time)")
    print(f"load average at the end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
