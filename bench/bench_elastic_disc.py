#!/usr/bin/python3
"""The elastic disc against the closed form: examples/brazil/in.brazil_53.61 with G_c = 1e7
J/m^2 (no bond breaks) for 30 us, reduced as a lab test; the slope of the splitting stress
2P/(pi D B) against the centre gauge strain on three stretches of the loading branch,
against E / (1 + 3 nu) = 285.7 GPa (plane stress at the centre, nu = 1/4, sigma_y = -3 sigma_x).

Usage: bench/bench_elastic_disc.py [--laws hertz penalty] [--dg "" "correction energy"
                                   "quadrature gauss 3 correction isotropic"] [--dx 4e-4]
                                   [--horizon 0] [--resolution paper]
--horizon 0 is 3 dx (the model the documented slopes at 0.4 and 0.5 mm were measured with);
--resolution paper is the paper's configuration (its spacing and horizon, 1.75 spacings).
"""

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.lammps import run_deck  # noqa: E402
from peri_shpb.simulate import (RESOLUTION_HORIZON, RESOLUTIONS, reduce_run,  # noqa: E402
                                resolve_horizon)

THEORY_GPA = 500.0 / (1.0 + 3.0 * 0.25)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--laws", nargs="+", default=["hertz", "penalty"])
    parser.add_argument("--dg", nargs="+", default=["", "correction energy",
                                                    "quadrature gauss 3 correction isotropic"])
    parser.add_argument("--dx", type=float, default=4e-4)
    parser.add_argument("--horizon", type=float, default=0.0, help="m; 0: 3 dx")
    parser.add_argument("--resolution", choices=["paper", "paper-fine"],
                        help="the paper's configuration: sets --dx and --horizon")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    if args.resolution:
        args.dx = RESOLUTIONS[args.resolution]
        args.horizon = resolve_horizon(args.resolution, RESOLUTION_HORIZON)
    out = args.out or Path(tempfile.mkdtemp(prefix="bench_elastic_"))
    print(f"dx {args.dx * 1e3:.4f} mm, horizon "
          + (f"{args.horizon * 1e3:.4f} mm" if args.horizon else "3 dx"))
    print(f"theory E/(1+3 nu) = {THEORY_GPA:.1f} GPa; slopes of stress on strain (GPa) over "
          "20-50%, 30-70%, 50-90% of the peak, and their largest deviation", flush=True)
    for law in args.laws:
        for dg in args.dg:
            work = out / f"{law}_{dg.replace(' ', '-') or 'defaults'}"
            run_deck(ROOT / "examples/brazil/in.brazil_53.61", work,
                     # the pulse of the original calibration (bench_contact_offsets)
                     dict(contact_law=law, dg=dg, gc=1e7, amp=310.938e6, horizon=args.horizon,
                          tmax=30e-6, tpost=0, ndump=10 ** 9,
                          gauge_reading="ends",
                          dx=args.dx, include=ROOT / "examples/brazil/brazil.include"),
                     quiet=True)
            r = reduce_run(work, 53.61)
            s, e = r.stress_MPa, r.specimen_strain
            top = int(np.argmax(s))
            slopes = []
            for lo, hi in ((0.2, 0.5), (0.3, 0.7), (0.5, 0.9)):
                m = (s > lo * s[top]) & (s < hi * s[top]) & (np.arange(len(s)) < top)
                slopes.append(np.polyfit(e[m], s[m], 1)[0] / 1e3)
            worst = max(abs(x / THEORY_GPA - 1) for x in slopes)
            print(f"{law:>8} {dg or 'fix peri/dg defaults':>40}: "
                  + ", ".join(f"{x:.1f}" for x in slopes) + f"  (max deviation {worst:.1%})",
                  flush=True)


if __name__ == "__main__":
    main()
