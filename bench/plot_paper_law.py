#!/usr/bin/python3
"""Peak splitting stress against strain rate: the measured Table 2, the paper's simulation,
and each --json of bench/bench_paper_law.py (a law run at a configuration), with a straight
line through the measured points for reference.

Usage: bench/plot_paper_law.py LABEL=FILE.json [LABEL=FILE.json ...] --png OUT.png
"""

import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from peri_shpb import study  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", metavar="LABEL=FILE")
    parser.add_argument("--png", type=Path, required=True)
    args = parser.parse_args(argv)
    tests = study.load_study_tests(study.DEFAULT_DATA)
    rates = np.array([t.rate for t in tests])
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(rates, [t.peak_MPa for t in tests], "ko", ms=7, label="measured (Table 2)")
    ax.plot(rates, [t.paper_peak_MPa for t in tests], "s", mfc="none", mec="0.35", ms=8,
            label="the paper's simulation (Table 2)")
    line = study.line_through_data(tests)
    grid = np.linspace(rates.min() - 2, rates.max() + 2, 50)
    ax.plot(grid, line["slope_MPa_s"] * grid + line["intercept_MPa"], ":", color="0.5",
            label=f"straight line through the data (RMS {line['fit']['rms_percent']:.1f}%)")
    for k, item in enumerate(args.runs):
        label, _, path = item.rpartition("=")
        data = json.loads(Path(path).read_text())
        rows = sorted(data["rows"], key=lambda r: r["rate"])
        # a single run (a fixed-pulse comparison) is a point, not a law's curve
        style, note = ("D", "") if len(rows) == 1 else (
            "^-", f" (RMS {data['errors']['law']['rms_percent']:.1f}%)")
        ax.plot([r["strain_rate"] for r in rows], [r["peak_MPa"] for r in rows], style,
                color=f"C{k}", ms=6, label=label + note)
    ax.set_xlabel("strain rate (1/s)")
    ax.set_ylabel("peak splitting stress (MPa)")
    ax.set_title("Eq 4.1 run unchanged, and carried to the study's horizon", fontsize="medium")
    ax.grid(alpha=0.3)
    # room above the points for the legend
    low, high = ax.get_ylim()
    ax.set_ylim(low, high + 0.45 * (high - low))
    ax.legend(fontsize="small", loc="upper left")
    fig.tight_layout()
    args.png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.png, dpi=150)


if __name__ == "__main__":
    main()
