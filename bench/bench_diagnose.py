#!/usr/bin/python3
"""The budget of `diagnose` (issue 6): a set of three tests at the quick resolution, on this
machine. Plants an effect (default rate_gc_linear = 20 J/m^2 per 1/s) in three lab tests
(pulse amplitudes 200, 300, 400 MPa; 1% gauge noise), then times `bin/peri-shpb diagnose`
on them, all five extensions, from nothing (no cached run). Prints the wall time of each
step, the runs made, the cause and the fitted parameter. The issue's budget is 5 minutes on
a 2-core machine.

Usage: bench/bench_diagnose.py [--effect NAME=VALUE] [--keep DIR]
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CLI = ROOT / "bin" / "peri-shpb"


def run(*args):
    subprocess.run([str(CLI), *map(str, args)], check=True, stdout=subprocess.DEVNULL)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--effect", default="rate_gc_linear=20")
    parser.add_argument("--keep", type=Path, help="keep the data and the report here")
    args = parser.parse_args()
    root = args.keep or Path(tempfile.mkdtemp(prefix="bench-diagnose-"))
    data, out = root / "lab", root / "diagnosis"
    shutil.rmtree(out, ignore_errors=True)
    start = time.time()
    for k, amplitude in enumerate((200e6, 300e6, 400e6)):
        if not (data / f"test{k + 1}" / "gauges.csv").exists():
            run("plant", "--rate", 30, "--amplitude", amplitude, "--seed", 100 + k,
                "--effect", args.effect, "--out", data / f"test{k + 1}")
    planted = time.time() - start
    start = time.time()
    run("diagnose", data, "--out", out)
    wall = time.time() - start
    report = json.loads((out / "report.json").read_text())
    name, value = args.effect.split("=")
    fitted = report["parameters"][name]
    print(f"machine: {os.cpu_count()} cores; planting 3 tests: {planted:.0f} s")
    print(f"diagnose, 3 tests, quick resolution, 5 extensions: {wall:.0f} s "
          f"({wall / 60:.2f} min; budget 5 min), {report['runs']['made']} LAMMPS runs")
    print(f"planted {name} = {value}; cause {report['cause']}; fitted {fitted['value']:.4g} "
          f"{fitted['unit']}")
    if not args.keep:
        shutil.rmtree(root)
    return 0


if __name__ == "__main__":
    sys.exit(main())
