#!/usr/bin/python3
"""m- and delta-convergence of an elastic Brazilian disc (2d plane stress, fix peri/dg): the PD
centre tensile stress against the classical one, for each quadrature with and without the
energy surface correction, with the observed orders of convergence (log-log slopes).

The disc, its load and the measurement are described in tests/decks/brazil_disc.py. The classical
reference is 2 P / (pi D B) times the factor of the discrete arc load (0.990-0.993 here, printed).

Usage: bench/bench_dg_convergence.py [--m 3 4 6 8] [--delta-n 10 20 40] [--json FILE]
                                    [--plot PNG] [--from-json FILE]
  m-convergence: delta = D / 20 fixed, dx = delta / m  (N = D/dx = 20 m)
  delta-convergence: m = 4 fixed, delta = D / K for each K of --delta-n (N = 4 K)
Each table cell is the measured error of the centre stress and, in brackets, the error the bulk
lattice alone predicts (brazil_disc.bulk_lattice_centre_error: the square-lattice stiffness of
the quadrature's weights, no surface, no horizon-scale gradient).
"""

import argparse
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "decks"))
from brazil_disc import bulk_lattice_centre_error, observed_order, run_disc  # noqa: E402

VARIANTS = [
    ("none", "quadrature none"),
    ("none + corr", "quadrature none correction energy"),
    ("gauss 2", "quadrature gauss 2"),
    ("gauss 2 + corr", "quadrature gauss 2 correction energy"),
    ("gauss 3", "quadrature gauss 3"),
    ("gauss 3 + corr", "quadrature gauss 3 correction energy"),
    ("reference", "quadrature reference"),
    ("reference + corr", "quadrature reference correction energy"),
]
RULE = {"none": "none", "gauss 2": 2, "gauss 3": 3, "reference": "reference"}


def predicted(name, m):
    base = name.replace(" + corr", "")
    return bulk_lattice_centre_error(m, RULE[base], corrected=name.endswith("corr"))


def table(title, label, keys, results, hs):
    """Measured error of each run and, in brackets, the bulk-lattice prediction."""
    print(f"\n{title}")
    head = f"{'variant':18s}" + "".join(f"{label + '=' + str(k):>20s}" for k in keys)
    print(head + f"{'order':>8s}")
    for name, _ in VARIANTS:
        errs = [results[name][k]["error"] for k in keys]
        pred = [predicted(name, results[name][k]["m"]) for k in keys]
        order = observed_order(hs, errs)
        print(f"{name:18s}" + "".join(f"{e:+10.2%} ({p:+6.2%})" for e, p in zip(errs, pred)) +
              f"{order:8.2f}")


def plot(args, m_res, d_res):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for name, _ in VARIANTS:
        style = "--" if name.endswith("corr") else "-"
        axes[0].loglog(args.m, [abs(m_res[name][m]["error"]) for m in args.m], style, marker="o",
                       label=name)
        axes[1].loglog([1.0 / k for k in args.delta_n],
                       [abs(d_res[name][k]["error"]) for k in args.delta_n], style, marker="o",
                       label=name)
    axes[0].set_xlabel(f"m = delta/dx (delta = D/{args.m_delta_n})")
    axes[1].set_xlabel(f"delta/D (m = {args.delta_m})")
    for ax in axes:
        ax.set_ylabel("|centre stress error|")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Brazilian disc (2d plane stress): PD centre tensile stress vs classical")
    fig.tight_layout()
    fig.savefig(args.plot, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--m", type=int, nargs="+", default=[3, 4, 6, 8])
    ap.add_argument("--m-delta-n", type=int, default=20, help="delta = D / this, for the m study")
    ap.add_argument("--delta-n", type=int, nargs="+", default=[10, 20, 40])
    ap.add_argument("--delta-m", type=int, default=4, help="m of the delta study")
    ap.add_argument("--json", help="write every run's numbers here")
    ap.add_argument("--plot", help="write a PNG of both studies here (matplotlib)")
    ap.add_argument("--from-json", help="tabulate (and plot) the runs of an earlier --json")
    args = ap.parse_args()

    cases = {(args.m_delta_n * m, m) for m in args.m} | {(args.delta_m * k, args.delta_m)
                                                        for k in args.delta_n}
    runs = {}
    if args.from_json:
        stored = json.loads(Path(args.from_json).read_text())
        runs = {name: {(r["n"], r["m"]): r for r in stored[name]} for name, _ in VARIANTS}
        cases = set()
    with tempfile.TemporaryDirectory() as tmp:
        for name, fixargs in (VARIANTS if cases else []):
            runs[name] = {}
            for n, m in sorted(cases):
                r = run_disc(Path(tmp) / f"{name.replace(' ', '_').replace('+', 'p')}_{n}_{m}",
                             n, m, fixargs)
                runs[name][(n, m)] = r
                print(f"{name:16s} N={n:4d} m={m} atoms={r['natoms']:6d} "
                      f"sigma/ref-1={r['error']:+.4%} ref/nominal={r['sigma_ref'] / r['nominal']:.4f} "
                      f"cg={r['iterations']} ({r['stop']}, |f|/|f0|={r['fnorm_ratio']:.1e}) "
                      f"{r['loop_time']:.1f} s", flush=True)

    m_res = {name: {m: runs[name][(args.m_delta_n * m, m)] for m in args.m} for name, _ in VARIANTS}
    table(f"m-convergence, delta = D/{args.m_delta_n} (error of the centre stress; order vs dx)",
          "m", args.m, m_res, [1.0 / m for m in args.m])
    d_res = {name: {k: runs[name][(args.delta_m * k, args.delta_m)] for k in args.delta_n}
             for name, _ in VARIANTS}
    table(f"delta-convergence, m = {args.delta_m} (order vs delta)", "D/d", args.delta_n, d_res,
          [1.0 / k for k in args.delta_n])
    if args.plot:
        plot(args, m_res, d_res)
    if args.json:
        Path(args.json).write_text(json.dumps(
            {name: [r for r in runs[name].values()] for name in runs}, indent=1))


if __name__ == "__main__":
    main()
