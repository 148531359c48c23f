#!/usr/bin/python3
"""The cost of diagnosing a summary table (issue 15): the searches side by side.

Runs `bin/peri-shpb diagnose` on the same data once per mode, each from nothing unless its
runs are kept in --out:
  fast       the default search: a summary row's run within 6% of its rate is accepted once
             the peak's sensitivity to the rate is measured; a search that cannot become
             significant stops
  surrogate  `--surrogate`: every row read off a Gaussian process of the runs of its family
             of models, a run made only where its standard deviation exceeds 2%
  thorough   `--thorough`, the long search: every pulse tuned to 3%, every search to its cap
Prints per mode the wall time, the row simulations and LAMMPS runs, the cause and every
fitted parameter; then, against the last mode (the reference; thorough by default), the
ratios of runs and wall time and the parameters' differences.

Usage:
  bench/bench_diagnose_cost.py [--out DIR] [--rates LIST] [--effects LIST]
                               [--max-evaluations N] [--resolution R] [--modes LIST]
  (the whole Table 2, all five effects: about 35 + 42 minutes on 2 cores for fast and
  thorough; the quick form --rates 13.48,53.61 --effects rate_gc_linear
  --max-evaluations 3: 12 minutes, under 2 with --resolution 0.7e-3 as CI runs it)
"""

import argparse
import csv
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CLI = ROOT / "bin" / "peri-shpb"


def table2(rates):
    rows = list(csv.DictReader(open(ROOT / "examples" / "brazil" / "data" / "tests.csv")))
    if rates:
        wanted = [float(r) for r in rates.split(",")]
        rows = [r for r in rows
                if any(abs(float(r["strain_rate_per_s"]) / w - 1) < 1e-3 for w in wanted)]
    return [(float(r["strain_rate_per_s"]), float(r["peak_stress_MPa"])) for r in rows]


MODES = {"fast": [], "surrogate": ["--surrogate"], "thorough": ["--thorough"]}


def diagnose(data, out, args, mode):
    command = [str(CLI), "diagnose", str(data), "--out", str(out), "--resolution",
               args.resolution, "--max-evaluations", str(args.max_evaluations), *MODES[mode]]
    if args.effects:
        command += ["--effects", args.effects]
    start = time.time()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    wall = time.time() - start
    return wall, json.loads((out / "report.json").read_text())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="keep the data and both diagnoses here")
    parser.add_argument("--rates", help="only these rows of Table 2 (comma-separated)")
    parser.add_argument("--effects", help="only these effects (comma-separated)")
    parser.add_argument("--max-evaluations", type=int, default=5)
    parser.add_argument("--resolution", default="quick")
    parser.add_argument("--modes", default="fast,surrogate,thorough",
                        help="comma-separated, of " + ", ".join(MODES) + "; the last is the "
                             "reference (default fast,surrogate,thorough)")
    args = parser.parse_args()
    modes = [m.strip() for m in args.modes.split(",") if m.strip()]
    if not modes or any(m not in MODES for m in modes):
        parser.error(f"--modes: a list of {', '.join(MODES)}")
    root = args.out or Path(tempfile.mkdtemp(prefix="bench-diagnose-cost-"))
    data = root / "data"
    data.mkdir(parents=True, exist_ok=True)
    rows = table2(args.rates)
    with open(data / "tests.csv", "w", newline="") as f:
        f.write("strain_rate_per_s,peak_stress_MPa\n")
        for rate, peak in rows:
            f.write(f"{rate},{peak}\n")
    print(f"Table 2, {len(rows)} rows; resolution {args.resolution}; effects "
          f"{args.effects or 'all'}; at most {args.max_evaluations} evaluations each; in {root}")
    results = {}
    for name in modes:
        wall, report = diagnose(data, root / name, args, name)
        results[name] = (wall, report)
        runs = report["runs"]
        print(f"{name:9s}: {wall:7.0f} s wall ({report['wall_s']:.0f} s in diagnose), "
              f"{runs['made']} row simulations, {runs['lammps_runs']} LAMMPS runs, "
              f"{runs['reused']} reused; cause {report['cause']}", flush=True)
        for effect, p in report["parameters"].items():
            sigma = p["uncertainty"]
            print(f"    {effect:20s} {p['value']:10.4g} {p['unit']:14s}"
                  f" +- {sigma if sigma is None else f'{sigma:.3g}'}; misfit "
                  f"{report['evidence']['extensions'][effect]['misfit_fitted']:.1f}; "
                  f"{p['search_stopped']}", flush=True)
    reference = modes[-1]
    wr, ref = results[reference]
    for name in modes[:-1]:
        w, rep = results[name]
        print(f"LAMMPS runs {reference} / {name}: {ref['runs']['lammps_runs']} / "
              f"{rep['runs']['lammps_runs']} = "
              f"{ref['runs']['lammps_runs'] / max(rep['runs']['lammps_runs'], 1):.2f}")
        if rep["runs"]["reused"] == 0 and ref["runs"]["reused"] == 0:
            print(f"wall {reference} / {name}: {wr:.0f} / {w:.0f} s = {wr / w:.2f}")
        print(f"same cause, {name}: {'yes' if rep['cause'] == ref['cause'] else 'NO'} "
              f"({rep['cause']} / {ref['cause']})")
        for effect in rep["parameters"]:
            a, b = rep["parameters"][effect]["value"], ref["parameters"][effect]["value"]
            print(f"    {effect:20s} {name} {a:10.4g}  {reference} {b:10.4g}  difference "
                  f"{100 * (a / b - 1) if b else math.nan:+6.1f}%")
    return 0


if __name__ == "__main__":
    sys.exit(main())
