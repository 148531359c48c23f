#!/usr/bin/python3
"""How a calibrated G_c scales with the horizon: the study's inversion (bin/peri-shpb study: the
pulse and G_c that give a test's measured strain rate and peak) of the same tests at several
horizons, each at the same number m of spacings per horizon (dx = horizon / m), so that only
the horizon changes. Prints each inverted G_c and its critical stretch, and the exponent k of
G_c ~ horizon^k fitted in log-log per rate and over all rates (with its standard error),
against k = 1 of the critical-stretch scaling (s0 = sqrt(5 G_c / (9 K delta)) fixed: the same
strength at every horizon).

Usage: bench/bench_gc_horizons.py [--horizons 1.6e-3 1.2e-3 0.8e-3] [--m 4]
                                  [--rates 13.48 53.61] [--contact hertz] [--out DIR]
                                  [--json FILE] [--jobs J]
Runs are cached in DIR/runs as the study's are. On 2 cores at m = 4, two at a time: an
inversion takes 2-5 runs, of about 10 s at a 1.6 mm horizon, 20 s at 1.2 mm, 1.5-3 min at
0.8 mm and 6-12 min at 0.6 mm.
"""

import argparse
import json
import math
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb import study  # noqa: E402
from peri_shpb.study import Progress, RunCache, best_run, inversion_stage  # noqa: E402
from peri_shpb.study_report import critical_stretch  # noqa: E402


def first_coefficient(design, y):
    """Least-squares coefficient of the first column and its standard error (nan without
    degrees of freedom left: a fit through its points has no scatter to measure)."""
    coeffs, *_ = np.linalg.lstsq(design, y, rcond=None)
    dof = len(y) - design.shape[1]
    if dof <= 0:
        return float(coeffs[0]), float("nan")
    residual = y - design @ coeffs
    covariance = residual @ residual / dof * np.linalg.inv(design.T @ design)
    return float(coeffs[0]), float(math.sqrt(covariance[0, 0]))


def scaling_exponent(horizons, gcs):
    """Slope of ln G_c against ln horizon at one rate, with its standard error."""
    x = np.log(horizons)
    return first_coefficient(np.column_stack([x, np.ones_like(x)]), np.log(gcs))


def pooled_exponent(rows):
    """One exponent over all rates: ln G_c = k ln horizon + c_rate (an offset per rate)."""
    rates = sorted({r["rate"] for r in rows})
    design = np.array([[math.log(r["horizon_m"])] + [float(r["rate"] == q) for q in rates]
                       for r in rows])
    return first_coefficient(design, np.log([r["gc"] for r in rows]))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--horizons", nargs="+", type=float, default=[1.6e-3, 1.2e-3, 0.8e-3])
    parser.add_argument("--m", type=float, default=4.0, help="spacings per horizon")
    parser.add_argument("--rates", nargs="+", type=float, default=[13.48, 53.61])
    parser.add_argument("--contact", default="hertz")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("out/bench_gc_horizons"))
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    if len(args.horizons) < 2:
        parser.error("--horizons: give at least two horizons")
    tests = study.load_study_tests(study.DEFAULT_DATA, args.rates)
    progress = Progress(False)

    def invert(item):
        horizon, test = item
        # a spacing, not a name: the inversion then starts from the default study's G_c
        # scaled by the critical-stretch rule (study.inversion_start)
        resolution = f"{horizon / args.m:.6g}"
        cache = RunCache(args.out, resolution, 1, progress, horizon, args.contact)
        runs = inversion_stage(cache, test)
        best = best_run(runs, test)
        d_rate, d_peak = best.errors(test)
        return dict(horizon_m=horizon, spacing_m=cache.dx, rate=test.rate, gc=best.gc,
                    critical_stretch=critical_stretch(best.gc, horizon),
                    peak_MPa=best.peak_stress_MPa, measured_MPa=test.peak_MPa,
                    strain_rate=best.strain_rate_per_s, pulse_Pa=best.amplitude_Pa,
                    converged=bool(abs(d_rate) <= study.RATE_TOL and abs(d_peak) <= study.PEAK_TOL),
                    runs=len(runs), wall_s=sum(r.wall_s for r in runs))

    # the finest horizons first: they take longest, and the pool then ends on short runs
    items = [(h, t) for h in sorted(args.horizons) for t in tests]
    progress.begin_stage("inversion", 4 * len(items))
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(invert, items))
    rows.sort(key=lambda r: (r["rate"], -r["horizon_m"]))
    print(f"m = {args.m:g} spacings per horizon, contact {args.contact}")
    print(f"{'horizon mm':>10} {'dx mm':>6} {'rate':>6} {'G_c J/m2':>9} {'s0':>9} {'peak':>7} "
          f"{'measured':>8} {'its rate':>8} {'runs':>4} {'wall s':>7}")
    for r in rows:
        print(f"{r['horizon_m'] * 1e3:10.3f} {r['spacing_m'] * 1e3:6.3f} {r['rate']:6.2f} "
              f"{r['gc']:9.0f} {r['critical_stretch']:9.3e} {r['peak_MPa']:7.1f} "
              f"{r['measured_MPa']:8.1f} {r['strain_rate']:8.2f} {r['runs']:4d} "
              f"{r['wall_s']:7.0f}" + ("" if r["converged"] else "  (not converged)"))
    summary = {}
    for t in tests:
        mine = [r for r in rows if r["rate"] == t.rate]
        k, sk = scaling_exponent([r["horizon_m"] for r in mine], [r["gc"] for r in mine])
        summary[f"{t.rate:g}"] = dict(exponent=k, sigma=sk)
        print(f"rate {t.rate:g} 1/s: G_c ~ horizon^k, k = {k:.3f} +- {sk:.3f} "
              f"(critical-stretch scaling: 1)")
    k, sk = pooled_exponent(rows)
    summary["pooled"] = dict(exponent=k, sigma=sk)
    print(f"all rates (one offset each): k = {k:.3f} +- {sk:.3f}")
    if args.json:
        args.json.write_text(json.dumps(dict(m=args.m, contact=args.contact, rows=rows,
                                             exponents=summary), indent=1))


if __name__ == "__main__":
    main()
