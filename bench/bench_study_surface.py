#!/usr/bin/python3
"""Do the study and its diagnosis simulate the same tests? The study's runs (inversion,
baseline, fitted law) against the diagnosis's G_c surface (surrogate.py) of one study
directory.

A surrogate diagnosis (``study --diagnose quick --surrogate``, as ``make run``) reads the
peak of a summary row off a Gaussian process of its runs over (ln strain rate, ln G_c). The
study runs the same disc with a constant G_c at the same rates. If both simulate one test,
each study run's peak lies on that surface within the simulator's scatter (about 1.5%);
a pulse that peaks before the disc splits puts the study's runs above it (doc/
peri_shpb_diagnose.rst, Simulations). Prints, per study run, ln(peak) minus the surface's
prediction and the prediction's standard deviation, then their mean and spread where the
surface is sure (std below --sure).

Usage: bench/bench_study_surface.py STUDY_DIR [--sure 0.03]
       (STUDY_DIR: the --out of a study with a --surrogate diagnosis, e.g. out/study)
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb import rate_match  # noqa: E402
from peri_shpb.diagnose import GC_FAMILY  # noqa: E402
from peri_shpb.surrogate import FamilySurfaces  # noqa: E402


def surface_of(diagnosis_runs: Path) -> tuple[FamilySurfaces, int]:
    """The G_c family's surface of the surrogate runs under DIR/diagnosis/runs, each kept or
    left out as diagnose's own surface does (rate_match.plausible_rate)."""
    surfaces, count = FamilySurfaces(lambda rate: 5e6 * rate), 0
    for result in sorted(diagnosis_runs.glob(f"*/surrogate*/{GC_FAMILY}/*/result.json")):
        info = json.loads(result.read_text())
        if not rate_match.plausible_rate(info["strain_rate_per_s"] or math.nan,
                                         info["target_strain_rate_per_s"]):
            continue
        surfaces.add(GC_FAMILY, info["z"], info["pulse_amplitude_Pa"],
                     info["strain_rate_per_s"], info["peak_stress_MPa"] or math.nan)
        count += 1
    return surfaces, count


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", type=Path, metavar="STUDY_DIR")
    parser.add_argument("--sure", type=float, default=0.03,
                        help="largest standard deviation of ln(peak) counted in the summary")
    args = parser.parse_args()
    surfaces, count = surface_of(args.study / "diagnosis" / "runs")
    if count < 6:
        parser.error(f"{args.study}/diagnosis/runs holds {count} surrogate runs of the G_c "
                     "family: run the study with --diagnose quick --surrogate first")
    rows = []
    for result in sorted((args.study / "runs").glob("*/*/*/result.json")):
        run = json.loads(result.read_text())
        if not (run.get("peak_stress_MPa") and run.get("strain_rate_per_s")):
            continue                   # a run that did not split or reduce
        mean, std = surfaces.predict(GC_FAMILY, [(math.log(run["strain_rate_per_s"]),
                                                  math.log(run["gc"]))])
        rows.append((run["rate"], run["stage"], run["gc"], run["strain_rate_per_s"],
                     run["peak_stress_MPa"], math.log(run["peak_stress_MPa"]) - float(mean[0]),
                     float(std[0])))
    if not rows:
        parser.error(f"no finished study runs under {args.study}/runs")
    print(f"{count} surrogate runs of the G_c family; {len(rows)} study runs")
    print(f"{'rate':>6} {'stage':10} {'G_c':>8} {'reached':>8} {'peak':>7} "
          f"{'study - surface':>16} {'std':>6}")
    for rate, stage, gc, reached, peak, difference, std in sorted(rows):
        print(f"{rate:6.2f} {stage:10} {gc:8.1f} {reached:8.2f} {peak:7.1f} "
              f"{difference:+16.3f} {std:6.3f}")
    difference = np.array([r[5] for r in rows])
    sure = np.array([r[6] for r in rows]) < args.sure
    if sure.any():
        print(f"where the surface is sure (std < {args.sure:g}, {sure.sum()} runs): study - "
              f"surface in ln(peak) mean {difference[sure].mean():+.4f}, sd "
              f"{difference[sure].std(ddof=1) if sure.sum() > 1 else 0.0:.4f}, median |.| "
              f"{np.median(np.abs(difference[sure])):.4f}")
    else:
        print(f"the surface is nowhere sure to {args.sure:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
