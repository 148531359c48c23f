"""``peri-shpb compare``: what the baseline model gets wrong against measured data.

DATA is a test set in the measured-data format (test directories with waveforms and/or a
tests.csv summary). Every test is simulated with the baseline model (rate-independent
G_c = 43.80 J/m^2, the nominal specimen modulus, the Hertz contact without interface
compliance, non-dispersive bars):

- a test with waveforms is driven by its own incident wave (simulate --incident); its
  features (features.py) and waveform residuals are set beside the measured ones;
- a summary row has no waveforms: its pulse is tuned to the row's strain rate (simulate) and
  only the peak stress can be compared.

DIR/compare.json holds every number, DIR/compare.md the tables and DIR/figures/ one figure
per test plus the peaks against the strain rate. This is the first half of the diagnosis of
issue 6 (features of the discrepancy); fitting the library of effects to it is the second.
"""

from __future__ import annotations

import math
import os
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from . import jsonio
from .data import load_test, load_test_set
from .features import FEATURES
from .reduce import ReductionOptions, reduce_test
from .simulate import BASELINE_GC, BASELINE_MATERIAL, simulate, simulate_measured, spacing

PLOT_LOCK = threading.Lock()


def relative_differences(measured: dict, simulated: dict) -> dict:
    """(simulated - measured) / |measured| per feature; None where undefined."""
    out = {}
    for key in FEATURES:
        m, s = measured.get(key), simulated.get(key)
        ok = m is not None and s is not None and math.isfinite(m) and math.isfinite(s) and m
        out[key] = (s - m) / abs(m) if ok else None
    return out


def max_rms_percent(relative) -> dict | None:
    """Max and RMS of relative errors (fractions), in percent; None for no values."""
    values = np.abs(np.asarray(relative, dtype=float))
    if not values.size:
        return None
    return {"max_percent": 100 * float(values.max()),
            "rms_percent": 100 * math.sqrt(float(np.mean(values ** 2)))}


def summarise(rows: list, key: str) -> dict | None:
    values = [r["differences"][key] for r in rows if r["differences"].get(key) is not None]
    entry = max_rms_percent(values)
    return None if entry is None else {**entry, "tests": len(values)}


def plot_test(path: Path, name: str, measured_dir: Path, simulated_dir: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = reduce_test(load_test(measured_dir), ReductionOptions())
    s = reduce_test(load_test(simulated_dir), ReductionOptions())
    fig, (ax_w, ax_s) = plt.subplots(2, 1, figsize=(7.0, 6.8), sharex=True)
    for red, style, who in ((m, "-", "measured"), (s, "--", "baseline model")):
        t = (red.time_s - red.incident_arrival_s) * 1e6
        for wave, colour in (("incident", "tab:blue"), ("reflected", "tab:red"),
                             ("transmitted", "tab:green")):
            ax_w.plot(t, getattr(red, f"{wave}_strain") * 1e6, style, color=colour, lw=1.2,
                      label=f"{wave}, {who}")
        ax_s.plot(t, red.stress_MPa, style, color="k" if who == "measured" else "tab:orange",
                  label=f"{who}: peak {red.peak_stress_MPa:.1f} MPa")
    ax_w.set_ylabel(r"bar strain at the faces ($\mu\varepsilon$)")
    ax_w.legend(fontsize="x-small", ncol=2)
    ax_w.set_title(f"{name}: measured against the baseline model")
    ax_s.set_xlabel(r"time from incident-wave arrival ($\mu$s)")
    ax_s.set_ylabel("splitting stress (MPa)")
    ax_s.legend(fontsize="small")
    for ax in (ax_w, ax_s):
        ax.grid(True, alpha=0.3)
    ax_s.set_xlim(-5, max(m.time_to_peak_s, s.time_to_peak_s) * 1e6 * 1.8 + 5)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_peaks(path: Path, rows: list):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    rates = [r["measured"]["strain_rate_per_s"] for r in rows]
    ax.plot(rates, [r["measured"]["peak_stress_MPa"] for r in rows], "ks", label="measured")
    ax.plot(rates, [r["simulated"]["peak_stress_MPa"] for r in rows], "o", color="tab:orange",
            label="baseline model")
    ax.set_xlabel(r"strain rate (s$^{-1}$)")
    ax.set_ylabel("peak splitting stress (MPa)")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def compare(data: Path, out: Path, resolution: str = "quick", nranks: int = 1,
            jobs: int | None = None, quiet: bool = False) -> dict:
    spacing(resolution)                   # a bad name fails before any run
    test_set = load_test_set(data)
    out = Path(out)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    jobs = jobs or max(1, (os.cpu_count() or 1) // nranks)
    lock = threading.Lock()
    done = []
    work = [("waveforms", test) for test in test_set.tests]
    if test_set.summary is not None:
        work += [("summary", (k, float(r), float(p))) for k, (r, p) in enumerate(zip(
            test_set.summary.strain_rate_per_s, test_set.summary.peak_stress_MPa))]

    def one(item):
        kind, what = item
        if kind == "waveforms":
            name = what.name
            comparison = simulate_measured(what.path, out / name, resolution=resolution,
                                           nranks=nranks, material=BASELINE_MATERIAL,
                                           quiet=True)
            row = {"test": name, "kind": kind, "measured": comparison["features"]["measured"],
                   "simulated": comparison["features"]["simulated"],
                   "residuals": comparison["residuals"]}
            with PLOT_LOCK:        # matplotlib (its mathtext parser) is not thread-safe
                plot_test(out / "figures" / f"{name}.png", name, what.path, out / name)
        else:
            k, rate, peak = what
            name = f"summary_{k + 1}"
            result = simulate(rate, out / name, resolution=resolution, nranks=nranks,
                              material=BASELINE_MATERIAL, quiet=True)
            row = {"test": name, "kind": kind,
                   "measured": {"strain_rate_per_s": rate, "peak_stress_MPa": peak},
                   "simulated": {"strain_rate_per_s": result.summary["strain_rate_per_s"],
                                 "peak_stress_MPa": result.summary["peak_stress_MPa"]},
                   "residuals": None}
        row["differences"] = relative_differences(row["measured"], row["simulated"])
        with lock:
            done.append(name)
            if not quiet:
                d = row["differences"]["peak_stress_MPa"]
                print(f"  [{len(done)}/{len(work)}] {name}: peak "
                      f"{row['measured']['peak_stress_MPa']:.1f} MPa measured, "
                      f"{row['simulated']['peak_stress_MPa']:.1f} simulated ({100 * d:+.1f}%)",
                      flush=True)
        return row

    if not quiet:
        print(f"compare: {len(work)} tests against the baseline model at resolution "
              f"{resolution}; output in {out}", flush=True)
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        rows = list(pool.map(one, work))
    report = {"baseline": {"material": BASELINE_MATERIAL, "gc_J_m2": BASELINE_GC,
                           "specimen_modulus_GPa": 500.0, "contact": "hertz, no interface compliance",
                           "bar_dispersion": False},
              "resolution": resolution, "tests": rows,
              "summary": {key: summarise(rows, key) for key in FEATURES}}
    if rows:
        plot_peaks(out / "figures" / "peaks.png", rows)
    (out / "compare.json").write_text(jsonio.dumps(report, indent=2) + "\n")
    (out / "compare.md").write_text(markdown(report))
    return report


def markdown(report: dict) -> str:
    lines = [f"# Measured data against the baseline model ({report['resolution']} resolution)",
             "", "Baseline: G_c = 43.80 J/m^2 at every rate, E = 500 GPa, Hertz contact, "
             "non-dispersive bars. Differences are (simulated - measured) / measured.", "",
             "| test | " + " | ".join(FEATURES) + " |", "|---" * (len(FEATURES) + 1) + "|"]
    for row in report["tests"]:
        cells = []
        for key in FEATURES:
            d = row["differences"].get(key)
            cells.append("-" if d is None else f"{100 * d:+.1f}%")
        lines.append(f"| {row['test']} | " + " | ".join(cells) + " |")
    lines += ["", "| feature | max | RMS | tests |", "|---|---|---|---|"]
    for key, s in report["summary"].items():
        if s:
            lines.append(f"| {key} | {s['max_percent']:.1f}% | {s['rms_percent']:.1f}% | "
                         f"{s['tests']} |")
    lines += ["", "Waveform residuals (RMS, relative to the measured incident peak; stress "
              "relative to the measured peak):", "",
              "| test | incident | reflected | transmitted | stress |", "|---|---|---|---|---|"]
    for row in report["tests"]:
        r = row["residuals"]
        if r:
            lines.append(f"| {row['test']} | {100 * r['incident_rms_rel']:.1f}% | "
                         f"{100 * r['reflected_rms_rel']:.1f}% | "
                         f"{100 * r['transmitted_rms_rel']:.1f}% | "
                         f"{100 * r['stress_rms_rel']:.1f}% |")
    lines += ["", "![peaks](figures/peaks.png)", ""]
    lines += [f"![{row['test']}](figures/{row['test']}.png)" for row in report["tests"]
              if row["kind"] == "waveforms"]
    return "\n".join(lines) + "\n"
