#!/usr/bin/python3
"""Offset invariance of the bar-specimen contact: examples/brazil/in.brazil_53.61 (fixed G_c
and pulse) with the lattice origin moved under the bars, for each contact law.

For every law and spacing the deck runs with the lattice origin at (ox, oy) = (0, 0),
(0, 0.25), (0, 0.5) and (0.5, 0) spacings; each run is reduced as a lab test (Eqs 2.1-2.3) and
the table gives the peak splitting stress, the strain rate, and their largest deviation from
the mean of the four offsets (the target of the objective-contact issue: 3%).

Usage: bench/bench_contact_offsets.py [--laws hertz penalty foundation] [--dx 4e-4 5e-4]
                                      [--horizon H] [--json FILE] [--ranks N] [--out DIR]
Each run at dx = 0.4 mm takes about 10-20 s on one core.
"""

import argparse
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.lammps import run_deck  # noqa: E402
from peri_shpb.simulate import reduce_run  # noqa: E402

DECK = ROOT / "examples" / "brazil" / "in.brazil_53.61"
INCLUDE = ROOT / "examples" / "brazil" / "brazil.include"
OFFSETS = [(0.0, 0.0), (0.0, 0.25), (0.0, 0.5), (0.5, 0.0)]

# The G_c and pulse of the test these benchmarks hold fixed: in.brazil_53.61 as the original
# model (penalty contact, horizon 3 dx, dx 0.4 mm) calibrated it, the values the figures of
# doc/fix_shpb_bar.rst and doc/study.rst were measured with (the deck now carries the
# calibration of the objective model)
REFERENCE_GC = 2565.63        # J/m^2
REFERENCE_AMP = 310.938e6     # Pa


def run(law: str, dx: float, ox: float, oy: float, out: Path, ranks: int, extra: dict):
    tag = "".join(f"_{k}{v}".replace(" ", "-") for k, v in sorted(extra.items()) if v)
    work = out / f"{law}_dx{dx * 1e3:g}mm_ox{ox:g}_oy{oy:g}{tag}"
    # the specimen gauge reads at its ends, so that the strain rate does not move with the
    # lattice either (compute shpb/gauge reading ends)
    variables = dict(dx=dx, lattice_ox=ox, lattice_oy=oy, contact_law=law, tpost=0,
                     include=INCLUDE, ndump=10 ** 9, gauge_reading="ends", **extra)
    log, wall = run_deck(DECK, work, variables, nranks=ranks, quiet=True)
    if "ERROR" in log:
        raise SystemExit(f"{work}: LAMMPS failed:\n" + "\n".join(
            line for line in log.splitlines() if "ERROR" in line))
    reduction = reduce_run(work, 53.61)
    return dict(law=law, dx=dx, ox=ox, oy=oy, peak_MPa=reduction.peak_stress_MPa,
                rate_per_s=reduction.strain_rate_per_s, wall_s=wall)


def add_run_arguments(parser):
    """The options every objective-specimen benchmark shares."""
    parser.add_argument("--dg", default="",
                        help='keywords of fix peri/dg, e.g. "quadrature gauss 3 correction '
                             'isotropic" (default: its defaults)')
    parser.add_argument("--gc", type=float, default=REFERENCE_GC,
                        help=f"G_c held fixed, J/m^2 (default {REFERENCE_GC:g})")
    parser.add_argument("--amp", type=float, default=REFERENCE_AMP,
                        help=f"incident pulse amplitude held fixed, Pa (default {REFERENCE_AMP:g})")
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--json", type=Path)
    parser.add_argument("--out", type=Path, help="keep the runs here")


def deviation(values):
    mean = sum(values) / len(values)
    return mean, max(abs(v - mean) for v in values) / mean * 100.0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--laws", nargs="+", default=["hertz", "foundation", "penalty"])
    parser.add_argument("--dx", nargs="+", type=float, default=[4e-4, 5e-4])
    parser.add_argument("--horizon", type=float, default=0.0, help="m; 0 = 3 dx")
    parser.add_argument("--foundation-k", type=float, default=3e14, help="Pa/m")
    parser.add_argument("--spread", type=float, default=0.0,
                        help="kernel radius in m (fix shpb/bar spread_length); 0 = default")
    add_run_arguments(parser)
    args = parser.parse_args(argv)
    out = args.out or Path(tempfile.mkdtemp(prefix="bench_contact_"))
    extra = dict(horizon=args.horizon, foundation_k=args.foundation_k,
                 contact_spread=args.spread, dg=args.dg, gc=args.gc, amp=args.amp)
    rows = []
    print(f"{'law':>10} {'dx mm':>6} {'ox':>5} {'oy':>5} {'peak MPa':>9} {'rate 1/s':>9} "
          f"{'wall s':>7}", flush=True)
    for law in args.laws:
        for dx in args.dx:
            group = []
            for ox, oy in OFFSETS:
                r = run(law, dx, ox, oy, out, args.ranks, extra)
                group.append(r)
                print(f"{law:>10} {dx * 1e3:6.2f} {ox:5.2f} {oy:5.2f} {r['peak_MPa']:9.1f} "
                      f"{r['rate_per_s']:9.2f} {r['wall_s']:7.1f}", flush=True)
            pm, pd = deviation([r["peak_MPa"] for r in group])
            rm, rd = deviation([r["rate_per_s"] for r in group])
            print(f"{law:>10} {dx * 1e3:6.2f}  mean peak {pm:.1f} MPa (max deviation {pd:.1f}%), "
                  f"mean rate {rm:.2f} 1/s (max deviation {rd:.1f}%)", flush=True)
            rows += group
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
