#!/usr/bin/python3
"""Is a calibrated G_c a material property? The study's inversion (bin/peri-shpb study: the
pulse and G_c that give a test's measured strain rate and peak) for the same tests at two or
more resolutions at one horizon and contact; prints each inverted G_c and their ratio.

Usage: bench/bench_gc_resolutions.py [--resolutions quick default fine] [--rates 13.48 53.61]
                                     [--horizon 1.2e-3] [--contact hertz] [--out DIR]
                                     [--start-scale S] [--jobs J]
--start-scale multiplies the study's starting G_c (study.STARTS, per resolution). Runs are
cached in DIR/runs as the study's are. An inversion takes 2-4 runs: at dx = 0.3 mm (m = 4)
of 15-25 s, at 0.24 mm (m = 5) of 1-2.5 min, two at a time on 2 cores.
"""

import argparse
import json
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb import study  # noqa: E402
from peri_shpb.study import Progress, RunCache, best_run, inversion_stage  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--resolutions", nargs="+", default=["quick", "default", "fine"])
    parser.add_argument("--rates", nargs="+", type=float, default=[13.48, 53.61])
    parser.add_argument("--horizon", type=float, default=1.2e-3)
    parser.add_argument("--contact", default="hertz")
    parser.add_argument("--start-scale", type=float, default=1.0)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("out/bench_gc_resolutions"))
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    tests = study.load_study_tests(study.DEFAULT_DATA, args.rates)
    scaled = {k: (g * args.start_scale, p) for k, (g, p) in study.STARTS.items()}
    study.STARTS.update(scaled)
    progress = Progress(False)
    rows = []

    def invert(item):
        resolution, test = item
        cache = RunCache(args.out, resolution, 1, progress, args.horizon * 1.00003, args.contact,
                         dict(gauge_reading="ends"))
        runs = inversion_stage(cache, test)
        best = best_run(runs, test)
        return dict(resolution=resolution, spacing_m=cache.dx, rate=test.rate,
                    gc=best.gc, peak_MPa=best.peak_stress_MPa, measured_MPa=test.peak_MPa,
                    strain_rate=best.strain_rate_per_s, pulse_Pa=best.amplitude_Pa,
                    runs=len(runs))

    items = [(r, t) for r in args.resolutions for t in tests]
    progress.begin_stage("inversion", 6 * len(items))
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(invert, items))
    print(f"{'resolution':>10} {'dx mm':>6} {'rate':>6} {'G_c J/m2':>9} {'peak':>7} "
          f"{'measured':>8} {'its rate':>8} {'runs':>4}")
    for r in rows:
        print(f"{r['resolution']:>10} {r['spacing_m'] * 1e3:6.2f} {r['rate']:6.2f} {r['gc']:9.0f} "
              f"{r['peak_MPa']:7.1f} {r['measured_MPa']:8.1f} {r['strain_rate']:8.2f} "
              f"{r['runs']:4d}")
    for t in tests:
        gcs = [r["gc"] for r in rows if r["rate"] == t.rate]
        print(f"rate {t.rate:g}: G_c ratio (last / first resolution) {gcs[-1] / gcs[0]:.3f}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
