#!/usr/bin/python3
"""A G_c law run unchanged over the paper's tests: each test at the G_c the law gives at its
strain rate, its incident pulse tuned to that rate (study.law_predictions). Prints each
simulated peak against the measured one and the paper's simulated one (Table 2), and the
errors of the law beside the paper's and a straight line's through the data.

Default: Eq 4.1 (G_dc = 27.13 rate + 43.80 J/m^2) in the paper's configuration
(--resolution paper: 120 000 particles, a horizon of 1.01 cell diagonals). --carry-from H
--exponent K carries the law from horizon H to the run's horizon by G_c ~ horizon^K (the
horizon scaling that bench/bench_gc_horizons.py measures); --carry-from paper is the paper's
horizon.

Usage: bench/bench_paper_law.py [--resolution paper] [--horizon H] [--rates 13.48 53.61]
                                [--law 27.13 43.80] [--carry-from paper --exponent K]
                                [--pulse-scale S] [--pulses-from JSON --max-runs 1]
                                [--dg KEYWORDS] [--contact hertz|penalty]
--pulses-from JSON --max-runs 1 runs each test once at the pulse an earlier run of this
benchmark tuned: a comparison of two configurations at the same pulse and G_c.
                                [--out DIR] [--json FILE] [--jobs J] [--ranks N]
On 2 cores, two at a time: a run in the paper's configuration takes about 3-6 min, at the
default resolution 15-40 s; a test takes 1-4 runs.
"""

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb import study  # noqa: E402
from peri_shpb.simulate import PAPER_HORIZON_M, horizon_of, parse_horizon  # noqa: E402
from peri_shpb.study import (EQ_4_1, Progress, RunCache, error_summary,  # noqa: E402
                             law_predictions, line_through_data)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--resolution", default="paper")
    parser.add_argument("--horizon", type=parse_horizon, default="resolution")
    parser.add_argument("--rates", nargs="+", type=float)
    parser.add_argument("--law", nargs=2, type=float, default=list(EQ_4_1), metavar=("A", "B"),
                        help="G_dc = A rate + B (J/m^2; default Eq 4.1)")
    parser.add_argument("--carry-from", help="the law's own horizon (m, or paper)")
    parser.add_argument("--exponent", type=float, default=1.0,
                        help="K of G_c ~ horizon^K for --carry-from (default 1: the "
                             "critical-stretch scaling)")
    parser.add_argument("--pulse-scale", type=float, default=1.0,
                        help="multiplies the first pulse of every test (the study's start); "
                             "a start only, the tuning owns the pulse")
    parser.add_argument("--pulses-from", type=Path, metavar="JSON",
                        help="start each test from the pulse an earlier --json tuned for it")
    parser.add_argument("--max-runs", type=int, default=study.LAW_MAX_RUNS,
                        help="runs per test; 1 with --pulses-from compares at fixed pulses "
                             f"(default {study.LAW_MAX_RUNS})")
    parser.add_argument("--dg", metavar="KEYWORDS",
                        help="fix peri/dg keywords in place of the configuration's ('' for "
                             "its defaults): the quadrature changed alone")
    parser.add_argument("--contact", default="hertz")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--out", type=Path, default=Path("out/bench_paper_law"))
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    tests = study.load_study_tests(study.DEFAULT_DATA, args.rates)
    cache = RunCache(args.out, args.resolution, args.ranks, Progress(False), args.horizon,
                     args.contact, None if args.dg is None else dict(dg=args.dg))
    horizon = horizon_of(cache.dx, cache.horizon)
    a, b = args.law
    scale = 1.0
    if args.carry_from:
        source = PAPER_HORIZON_M if args.carry_from == "paper" else float(args.carry_from)
        scale = (horizon / source) ** args.exponent
    print(f"law G_dc = {a:g} rate + {b:g} J/m^2" + (
        f", carried from a {source * 1e3:.3f} mm horizon by (horizon ratio)^{args.exponent:g}"
        f" = x{scale:.3f}" if args.carry_from else "")
        + f"; resolution {args.resolution} (dx {cache.dx * 1e3:.4f} mm), horizon "
        f"{horizon * 1e3:.4f} mm (m = {horizon / cache.dx:.3f}), contact {args.contact}, "
        f"fix peri/dg '{cache.discretisation.get('dg', '')}'")
    cache.progress.begin_stage("law", 2 * len(tests))
    start_pulses = None
    if args.pulses_from:
        start_pulses = {r["rate"]: r["pulse_Pa"]
                        for r in json.loads(args.pulses_from.read_text())["rows"]}
    rows = law_predictions(cache, tests, lambda rate: scale * (a * rate + b), args.jobs,
                           args.pulse_scale, start_pulses, args.max_runs)
    print(f"{'rate':>6} {'G_c':>7} {'its rate':>8} {'peak':>7} {'measured':>8} {'paper':>7} "
          f"{'vs meas.':>8} {'vs paper':>8} {'runs':>4} {'wall s':>6}")
    for r in rows:
        vs_paper = f"{100 * r['error_vs_paper']:+7.1f}%" if r["error_vs_paper"] is not None \
            else f"{'-':>8}"
        print(f"{r['rate']:6.2f} {r['gc']:7.1f} {r['strain_rate']:8.2f} {r['peak_MPa']:7.1f} "
              f"{r['measured_MPa']:8.1f} {r['paper_MPa'] or float('nan'):7.1f} "
              f"{100 * r['error_vs_measured']:+7.1f}% {vs_paper} {r['runs']:4d} "
              f"{r['wall_s']:6.0f}" + ("" if r["rate_converged"] else "  (rate not reached)")
              + ("" if r["failed"] else "  (not split)"))
    ours = error_summary([r["error_vs_measured"] for r in rows])
    summary = dict(law=ours)
    print(f"errors against the measured peaks (max / RMS): this law {ours['max_percent']:.2f}% "
          f"/ {ours['rms_percent']:.2f}%", end="")
    paper_errors = [t.paper_peak_MPa / t.peak_MPa - 1 for t in tests if t.paper_peak_MPa]
    if len(paper_errors) == len(tests):
        summary["paper"] = error_summary(paper_errors)
        print(f"; the paper's simulation {summary['paper']['max_percent']:.2f}% / "
              f"{summary['paper']['rms_percent']:.2f}%", end="")
    if len(tests) >= 3:
        summary["straight_line"] = line_through_data(tests)["fit"]
        print(f"; a straight line {summary['straight_line']['max_percent']:.2f}% / "
              f"{summary['straight_line']['rms_percent']:.2f}%", end="")
    print()
    within = [abs(r["error_vs_paper"]) <= 0.10 for r in rows if r["error_vs_paper"] is not None]
    print(f"within 10% of the paper's simulated peak: {sum(within)} of {len(within)}; total "
          f"wall {sum(r['wall_s'] for r in rows) / 60:.1f} min of runs, "
          f"{rows[0]['particles']} particles, {rows[0]['bonds']} bonds")
    if args.json:
        args.json.write_text(json.dumps(dict(resolution=args.resolution, horizon_m=horizon,
                                             spacing_m=cache.dx, law=[a, b], scale=scale,
                                             rows=rows, errors=summary), indent=1))


if __name__ == "__main__":
    main()
