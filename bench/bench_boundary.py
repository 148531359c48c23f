#!/usr/bin/python3
"""The box of a fragmenting disc (issue 17, item 7): examples/brazil's 53.61 1/s deck with a
stronger pulse and a long run after failure, so that the disc fragments and pieces fly off,
run with a shrink-wrapped box (boundary s s s) and with the decks' default, fixed and padded
across the loading axis (f s f, particles that leave are lost), side by side. Prints per box
the wall time, the final box volume, the particles lost and the peak splitting stress (which
must agree: nothing is lost before failure).

Usage: bench/bench_boundary.py [--dx 4e-4] [--amp 700e6] [--tpost 60e-6] [--var NAME VALUE]
                               [--out DIR]
"""

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "decks"))
from lmprun import ENV, LMP, parse_thermo, read_dump  # noqa: E402

DECKS = ROOT / "examples" / "brazil"


def run(workdir: Path, boundary: str, args) -> dict:
    workdir.mkdir(parents=True, exist_ok=True)
    for name in ("in.brazil_53.61", "brazil.include"):
        shutil.copy(DECKS / name, workdir / name)
    cmd = [str(LMP), "-in", "in.brazil_53.61", "-log", "log.lammps", "-screen", "none",
           "-var", "dx", str(args.dx), "-var", "amp", str(args.amp), "-var", "tpost",
           str(args.tpost), "-var", "boundary", boundary, "-var", "ndump", "100000000"]
    for name, value in args.var:
        cmd += ["-var", name, value]
    started = time.time()
    subprocess.run(cmd, cwd=workdir, env=ENV, check=True, capture_output=True, timeout=3600)
    wall = time.time() - started
    log = (workdir / "log.lammps").read_text()
    peak = max(max(t["v_sigma_MPa"]) for t in parse_thermo(log) if "v_sigma_MPa" in t)
    lost = re.search(r"^particles lost through the fixed sides of the box: (\d+)", log, re.M)
    final = workdir / "damage.final.dump"
    bounds = [[float(v) for v in line.split()[:2]] for line in final.read_text().splitlines()[5:8]]
    volume = float(np.prod([hi - lo for lo, hi in bounds]))
    _, columns = read_dump(final)[-1]
    return dict(wall=wall, volume=volume, peak=peak, lost=int(lost.group(1)) if lost else 0,
                particles=len(columns["id"]))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--dx", type=float, default=4e-4)
    parser.add_argument("--amp", type=float, default=700e6, help="incident pulse (Pa)")
    parser.add_argument("--tpost", type=float, default=60e-6,
                        help="time simulated after failure (s)")
    parser.add_argument("--var", nargs=2, action="append", default=[],
                        metavar=("NAME", "VALUE"), help="another deck variable")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    out = args.out or Path(tempfile.mkdtemp(prefix="bench_boundary_"))
    print(f"53.61 deck, dx {args.dx:g} m, pulse {args.amp / 1e6:g} MPa, {args.tpost * 1e6:g} us "
          f"after failure; one rank each, one after the other; output in {out}")
    print(f"{'box':>24} {'wall (s)':>9} {'box volume (mm^3)':>18} {'lost':>6} {'left':>6} "
          f"{'peak (MPa)':>11}")
    results = {}
    for boundary, label in (("s", "shrink-wrapped (s s s)"), ("f", "fixed, padded (f s f)")):
        r = results[boundary] = run(out / boundary, boundary, args)
        print(f"{label:>24} {r['wall']:9.1f} {r['volume'] * 1e9:18.1f} {r['lost']:6d} "
              f"{r['particles']:6d} {r['peak']:11.2f}")
    s, f = results["s"], results["f"]
    print(f"the fixed box: {s['wall'] / f['wall']:.2f}x faster, a box "
          f"{s['volume'] / f['volume']:.1f}x smaller; peak difference "
          f"{100 * (f['peak'] / s['peak'] - 1):+.4f}%")


if __name__ == "__main__":
    main()
