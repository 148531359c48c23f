"""DIR/report.md and DIR/figures/ of ``peri-shpb diagnose``: the misfit of each extension
against its parameter, the features before and after the cause's fit, and each test's
waves (measured, baseline, fitted)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .features import FEATURES
from .simulate import BASELINE_GC

FEATURE_LABELS = {"peak_stress_MPa": "peak stress", "time_to_peak_s": "time to peak",
                  "strain_rate_per_s": "strain rate",
                  "loading_rate_MPa_per_us": "loading stress rate",
                  "stress_strain_slope_GPa": "stress / gauge strain",
                  "equilibrium_ratio_at_peak": "P1/P2 at peak",
                  "reflected_wave": "reflected wave", "transmitted_wave": "transmitted wave"}


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_profiles(path: Path, result: dict):
    """Misfit of each extension against its parameter: where it bottoms out, how deep
    against the baseline and the significance line."""
    plt = _pyplot()
    params = result["parameters"]
    n = len(params)
    fig, axes = plt.subplots(1, n, figsize=(3.0 * n, 3.2), squeeze=False)
    base = sum(result["evidence"]["baseline_misfit_per_test"].values())
    for ax, (name, entry) in zip(axes[0], params.items()):
        ev = np.array(sorted(entry["evaluations"]))
        ext = result["evidence"]["extensions"][name]
        colour = "tab:red" if name == result["cause"] else "tab:blue"
        ax.plot(ev[:, 0], ev[:, 1], "o-", color=colour, lw=1.2, ms=4)
        ax.axhline(base, color="k", lw=1, ls="--", label="baseline")
        ax.axhline(base - 10.83 * ext["noise_scale"], color="0.5", lw=0.8, ls=":",
                   label="significance")
        ax.axvline(entry["value"], color=colour, lw=0.8, alpha=0.6)
        ax.set_xscale("log" if name != "rate_gc_power" else "linear")
        ax.set_yscale("log")
        ax.set_xlabel(f"{name}\n({entry['unit']})", fontsize="small")
        mark = " (cause)" if name == result["cause"] else ""
        ax.set_title(f"held-out gain {100 * ext['heldout_gain']:.0f}%{mark}", fontsize="small")
        ax.grid(True, alpha=0.3, which="both")
    axes[0][0].set_ylabel("misfit (chi-square)")
    axes[0][0].legend(fontsize="x-small")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_errors(path: Path, result: dict):
    plt = _pyplot()
    before, after = result["error_before"], result["error_after"]
    keys = [k for k in before if k in after]
    x = np.arange(len(keys))
    fig, ax = plt.subplots(figsize=(7.2, 3.6))
    ax.bar(x - 0.2, [before[k]["rms_percent"] for k in keys], 0.4, color="0.6",
           label="baseline")
    label = f"with {result['cause']}" if result["cause"] != "none" else "no cause found"
    ax.bar(x + 0.2, [after[k]["rms_percent"] for k in keys], 0.4, color="tab:red", label=label)
    ax.set_xticks(x, [FEATURE_LABELS.get(k, k) for k in keys], rotation=30, ha="right",
                  fontsize="small")
    ax.set_ylabel("RMS error over the tests (%)")
    ax.set_yscale("symlog", linthresh=1)
    ax.legend(fontsize="small")
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_peaks(path: Path, result: dict, tests, baseline, evaluations, fits):
    """Peak against strain rate: measured, baseline, each extension at its best run."""
    plt = _pyplot()
    rates = np.array([t.rate for t in tests])
    order = np.argsort(rates)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(rates[order], [tests[k].values[0] for k in order], "ks", label="measured")
    ax.plot(rates[order], [baseline[k][0] for k in order], "o--", color="0.5",
            label="baseline")
    for name, ev in evaluations.items():
        style = "-" if name == result["cause"] else ":"
        ax.plot(rates[order], [ev[fits[name].best_u][k][0] for k in order], style, marker=".",
                label=f"{name} fitted")
    ax.set_xlabel(r"strain rate (s$^{-1}$)")
    ax.set_ylabel("peak splitting stress (MPa)")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_waves(path: Path, test, baseline_row, fitted_row, cause: str):
    """The face waves of one test in the windows the misfit uses: measured (with its
    sigma), baseline and the cause's fit."""
    plt = _pyplot()
    nf = len(FEATURES)
    nb = (len(test.values) - nf) // 2
    centres = (np.arange(nb) + 0.5) * test.span_s / nb * 1e6
    fig, axes = plt.subplots(1, 2, figsize=(8.4, 3.4))
    for ax, w, title in zip(axes, (0, 1), ("reflected", "transmitted")):
        sl = slice(nf + w * nb, nf + (w + 1) * nb)
        ax.errorbar(centres, test.values[sl] * 1e6, yerr=test.sigma[sl] * 1e6, fmt="ks",
                    ms=4, capsize=2, label="measured")
        ax.plot(centres, np.asarray(baseline_row[sl], dtype=float) * 1e6, "o--", color="0.5",
                label="baseline")
        if fitted_row is not None:
            ax.plot(centres, np.asarray(fitted_row[sl], dtype=float) * 1e6, "-",
                    color="tab:red", label=f"{cause} fitted")
        ax.set_title(f"{test.name}: {title} wave at the face", fontsize="small")
        ax.set_xlabel(r"time from incident arrival ($\mu$s)")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel(r"strain ($\mu\varepsilon$), window means")
    axes[0].legend(fontsize="x-small")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_report(out: Path, result: dict, tests, baseline, evaluations, fits):
    figures = Path(out) / "figures"
    figures.mkdir(parents=True, exist_ok=True)
    plot_profiles(figures / "misfit_profiles.png", result)
    plot_errors(figures / "errors.png", result)
    plot_peaks(figures / "peaks.png", result, tests, baseline, evaluations, fits)
    cause = result["cause"]
    fitted = None
    if cause != "none":
        fitted = evaluations[cause][fits[cause].best_u]
    wave_figures = []
    for k, t in enumerate(tests):
        if t.kind == "waveforms":
            name = f"waves_{t.name}.png"
            plot_waves(figures / name, t, baseline[k], None if fitted is None else fitted[k],
                       cause)
            wave_figures.append(name)
    (Path(out) / "report.md").write_text(markdown(result, wave_figures))


def inertia_share_sentence(share: float) -> str:
    return (f"The baseline model (rate-independent G_c = {BASELINE_GC:.2f} J/m^2: inertia alone) "
            f"reproduces {100 * share:.1f}% of the measured rise of the peak stress with the "
            f"strain rate.")


def search_sentence(result: dict) -> str:
    """How the rows were simulated and at what cost (report.json's 'search' and 'runs')."""
    search, runs = result.get("search") or {}, result.get("runs") or {}
    cost = (f"{runs.get('lammps_runs', 0)} LAMMPS runs ({runs.get('reused', 0)} reused)"
            if runs else "")
    if search.get("surrogate"):
        largest = search.get("largest_std_read")
        return (f"Summary rows read off a Gaussian-process surrogate of the runs "
                f"(doc/peri_shpb_diagnose.rst), each with a standard deviation of at most "
                f"{100 * search['std_target']:.0f}% of its peak"
                + (f" (largest read: {100 * largest:.2f}%)" if largest is not None else "")
                + f"; {cost}.")
    if search.get("waveform_tests_only"):
        return (f"Runs: each evaluation simulates every waveform test at its measured pulse; "
                f"{runs.get('made', 0)} runs ({runs.get('reused', 0)} reused).")
    how = ("every summary row's pulse tuned to its rate within "
           f"{100 * search['rate_tolerance']:.0f}% (the long search)" if search.get("thorough")
           else "each evaluation of a summary row tuned to its rate")
    return f"Runs: {how}; {cost}." if search else ""


def _pct(entry, key):
    return "-" if entry is None else f"{entry[key]:.1f}%"


def parameter_text(entry: dict) -> str:
    """A fitted parameter of report.json as the tables show it: value ± uncertainty unit."""
    unc = "" if entry["uncertainty"] is None else f" ± {entry['uncertainty']:.3g}"
    return f"{entry['value']:.4g}{unc} {entry['unit']}"


def second_cause_lines(result: dict) -> list:
    """The report's section on the second cause and the joint fit."""
    second = result.get("second_cause")
    if not second:
        return []
    lines = ["## Second cause", ""]
    if not second["searched"]:
        return lines + [f"Not searched: {second['reason']}.", ""]
    first = result["cause"]
    value = second["held"][first]
    lines += [f"Each other extension searched beside {first} (held at {value:.4g} "
              f"{result['parameters'][first]['unit']} and re-fitted to first order at every "
              f"evaluation; misfit {second['misfit_with_first_cause']:.1f}): "
              f"**{second['cause']}**. {second['reason']}.", "",
              "| extension | fitted parameter | misfit | drop (scaled) | held-out gain | "
              "significant |", "|---|---|---|---|---|---|"]
    for name, entry in second["parameters"].items():
        ext = second["extensions"][name]
        lines.append(f"| {name} | {parameter_text(entry)} | "
                     f"{ext['misfit_fitted']:.1f} | {ext['scaled_misfit_drop']:.1f} | "
                     f"{100 * ext['heldout_gain']:.1f}% | "
                     f"{'yes' if ext['significant'] else 'no'} |")
    joint = result.get("joint")
    if joint:
        values = ", ".join(f"{n} = {parameter_text(e)}" for n, e in joint["parameters"].items())
        rho = joint.get("correlation")
        correlated = "" if rho is None else f"; correlation of the two {rho:+.2f}"
        lines += ["", f"Joint fit of {' and '.join(result['causes'])}: {values}; misfit "
                      f"{joint['misfit']:.1f}{correlated} ({joint['stopped']}; "
                      f"{joint['uncertainty_note']})."]
    return lines + [""]


def markdown(result: dict, wave_figures=()) -> str:
    ev = result["evidence"]
    lines = [f"# Diagnosis: {result['cause']}", "",
             f"{len(result['tests'])} tests at the {result['resolution']} resolution. "
             f"{ev['reason']}.", ""]
    share = result.get("inertia_share_of_rate_effect")
    if share is not None:
        lines += [inertia_share_sentence(share), ""]
    if search_sentence(result):
        lines += [search_sentence(result), ""]
    lines += ["## Errors before and after", "",
              "| feature | baseline max | baseline RMS | after max | after RMS |",
              "|---|---|---|---|---|"]
    for key, before in result["error_before"].items():
        after = result["error_after"].get(key)
        lines.append(f"| {FEATURE_LABELS.get(key, key)} | {_pct(before, 'max_percent')} | "
                     f"{_pct(before, 'rms_percent')} | {_pct(after, 'max_percent')} | "
                     f"{_pct(after, 'rms_percent')} |")
    lines += ["", "![errors](figures/errors.png)", "", "## Extensions tried", "",
              "| extension | fitted parameter | misfit | drop (scaled) | held-out misfit | "
              "held-out gain | significant |", "|---|---|---|---|---|---|---|"]
    base = sum(ev["baseline_misfit_per_test"].values())
    for name, entry in result["parameters"].items():
        ext = ev["extensions"][name]
        bound = " (at bound)" if entry["at_bound"] else ""
        lines.append(f"| {name} | {parameter_text(entry)}{bound} | "
                     f"{ext['misfit_fitted']:.1f} (baseline {base:.1f}) | "
                     f"{ext['scaled_misfit_drop']:.1f} | {ext['heldout_misfit']:.1f} | "
                     f"{100 * ext['heldout_gain']:.1f}% | "
                     f"{'yes' if ext['significant'] else 'no'} |")
    lines += [""] + [f"- {name}: search stopped: {entry.get('search_stopped', '?')}; baseline "
                     f"{entry['baseline']}" for name, entry in result["parameters"].items()]
    lines += ["", f"Rule: {ev['rule']}.", "", "![misfit profiles](figures/misfit_profiles.png)",
              "", "![peaks](figures/peaks.png)", ""]
    lines += second_cause_lines(result)
    lines += ["## Noise", ""]
    noise = ev["noise"]
    lines.append(f"- waveform tests: {noise['waveforms']}.")
    if "waveform_bias" in noise:
        bias = noise["waveform_bias"]
        lines.append(f"- the noise's bias (`--noise-bias {bias['mode']}`): {bias['how']}.")
    if "summary" in noise:
        summary = noise["summary"]
        lines.append(f"- summary rows: {100 * summary['relative_noise_of_peaks']:.1f}% "
                     f"of each peak ({summary['how']}).")
        others = {n: v for n, v in summary.get("estimates", {}).items()
                  if n != summary.get("estimator") and v is not None}
        if others:      # what the other estimators give, so a reader sees what the choice moves
            lines.append("  Estimated otherwise (`--summary-noise`): " + ", ".join(
                f"{n} {100 * v:.1f}%" for n, v in others.items()) + ".")
    for t in result["tests"]:
        g = t.get("gauge_noise")
        if g:
            lines.append(f"- {t['test']}: gauge noise {g['incident_bar_strain'] * 1e6:.2f}, "
                         f"{g['transmitted_bar_strain'] * 1e6:.2f}, "
                         f"{g['specimen_strain'] * 1e6:.2f} microstrain (incident, "
                         f"transmitted, specimen)")
    lines += [""] + [f"![{f}](figures/{f})" for f in wave_figures]
    lines.append(f"\nRuns: {result['runs']['made']} made, {result['runs']['reused']} reused; "
                 f"{result['wall_s']:.0f} s.")
    return "\n".join(lines) + "\n"
