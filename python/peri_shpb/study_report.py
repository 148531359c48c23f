"""The study's outputs: fracture measures, figures (like the paper's Figs 5-13), report.md
and the numbers of study.json. matplotlib is imported only in the figure functions."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from . import fracture
from .data import load_test
from .dump import dump_series, read_dump
from .reduce import ReductionOptions, reduce_test
from .simulate import BASELINE_GC, horizon_of

RADIUS_M = 0.005
THICKNESS_M = 0.005
COLUMN_NAMES = {"f_PD[1]": "damage", "c_frag": "fragment"}
LOW_RATES = (13.48, 17.91, 24.47)                 # the paper's Fig 11
HIGH_RATES = (29.96, 35.17, 45.17, 53.61)         # the paper's Fig 13


def renamed(cols: dict) -> dict:
    return {COLUMN_NAMES.get(k, k): v for k, v in cols.items()}


def final_frame(run_dir: Path) -> dict:
    return renamed(read_dump(run_dir / "damage.final.dump")[1])


def frames_of(run_dir: Path) -> list:
    return [(step, renamed(cols)) for step, cols in dump_series(run_dir)]


def percent(x):
    return 100.0 * x


# --------------------------------------------------------------------------- figures


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({"figure.dpi": 110, "axes.grid": True, "grid.alpha": 0.3,
                         "axes.spines.top": False, "axes.spines.right": False})
    return plt


def _save(fig, path):
    import matplotlib.pyplot as plt
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def fig_peaks(path, tests, baseline, fitted, loo, title):
    plt = _pyplot()
    rates = [t.rate for t in tests]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(rates, [t.peak_MPa for t in tests], "ks", ms=7, label="experiment (Table 2)")
    if all(t.paper_peak_MPa for t in tests):
        ax.plot(rates, [t.paper_peak_MPa for t in tests], "D", color="0.55", mfc="none",
                label="paper's simulation (Eq 4.1)")
    ax.plot(rates, [r.peak_stress_MPa for r in baseline], "o", color="tab:blue",
            label=r"baseline, $G_c$ = 43.80 J/m$^2$")
    ax.plot(rates, [r.peak_stress_MPa for r in fitted], "^", color="tab:red", ms=7,
            label="fitted law")
    loo_pairs = [(t.rate, r.peak_stress_MPa) for t, r in zip(tests, loo) if r is not None]
    if loo_pairs:
        ax.plot(*zip(*loo_pairs), "x", color="tab:orange", ms=8, mew=2,
                label="leave-one-out prediction")
    ax.set_xlabel(r"strain rate (s$^{-1}$)")
    ax.set_ylabel("peak splitting tensile stress (MPa)")
    ax.set_title(title)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize="small", loc="upper left")
    _save(fig, path)


def fig_gdc(path, tests, inverted_gc, gc_band, law, horizon, paper_horizon):
    plt = _pyplot()
    rates = np.array([t.rate for t in tests])
    grid = np.linspace(0, rates.max() * 1.1, 100)
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.errorbar(rates, inverted_gc, yerr=gc_band, fmt="o", color="tab:red", capsize=3,
                label="inverted per test (bars: 1% of peak)")
    design = np.column_stack([grid, np.ones_like(grid)])
    cov = np.array([[law.sigma_a ** 2, law.covariance_ab], [law.covariance_ab, law.sigma_b ** 2]])
    band = np.sqrt(np.einsum("ij,jk,ik->i", design, cov, design))
    ax.plot(grid, law(grid), color="tab:red",
            label=f"fit: {law.a:.1f} rate + {law.b:.0f} J/m$^2$ (±1σ band)")
    ax.fill_between(grid, law(grid) - band, law(grid) + band, color="tab:red", alpha=0.15)
    ax.plot(grid, 27.13 * grid + 43.80, color="k", label=r"paper Eq 4.1 ($\delta$ = "
            f"{paper_horizon * 1e3:.2f} mm)")
    scale = horizon / paper_horizon
    ax.plot(grid, scale * (27.13 * grid + 43.80), "k--",
            label=f"Eq 4.1 × δ/δ$_{{paper}}$ = {scale:.2f} (same critical stretch)")
    ax.set_xlabel(r"strain rate (s$^{-1}$)")
    ax.set_ylabel(r"dynamic fracture energy $G_{dc}$ (J/m$^2$)")
    ax.set_title(f"G_dc against strain rate (horizon {horizon * 1e3:.2f} mm)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize="small", loc="upper left")
    _save(fig, path)


def reduction_of(run_dir: Path):
    return reduce_test(load_test(run_dir), ReductionOptions())


def fig_stress_time(path, tests, reductions):
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    colours = plt.cm.viridis(np.linspace(0, 0.95, len(tests)))
    for test, red, colour in zip(tests, reductions, colours):
        t_us = (red.time_s - red.incident_arrival_s) * 1e6
        shown = (t_us >= -2) & (t_us <= red.time_to_peak_s * 1e6 * 1.6 + 5)
        ax.plot(t_us[shown], red.stress_MPa[shown], color=colour, label=f"{test.label} 1/s")
        ax.plot([red.time_to_peak_s * 1e6], [red.peak_stress_MPa], "o", color=colour, ms=4)
    ax.set_xlabel(r"time from incident-wave arrival ($\mu$s)")
    ax.set_ylabel("splitting tensile stress (MPa)")
    ax.set_title("Splitting stress against time, fitted law (cf. the paper's Fig 9)")
    ax.legend(fontsize="small", ncol=2)
    _save(fig, path)


def fig_waves(path, test, red):
    plt = _pyplot()
    t_us = (red.time_s - red.incident_arrival_s) * 1e6
    shown = (t_us >= -10) & (t_us <= red.incident_pulse_duration_s * 1e6 * 0.6)
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    for wave, label, colour in ((red.incident_strain, "incident", "tab:blue"),
                                (red.reflected_strain, "reflected", "tab:red"),
                                (red.transmitted_strain, "transmitted", "tab:green")):
        ax.plot(t_us[shown], wave[shown] * 1e6, color=colour, label=label)
    ax.axvline(red.time_to_peak_s * 1e6, color="0.5", ls=":", lw=1)
    ax.text(red.time_to_peak_s * 1e6, ax.get_ylim()[1] * 0.9, " peak stress", color="0.4",
            fontsize="small")
    ax.set_xlabel(r"time from incident-wave arrival at the specimen ($\mu$s)")
    ax.set_ylabel(r"bar strain ($\mu\varepsilon$, tension +)")
    ax.set_title(f"Bar waves at the specimen faces, {test.label} 1/s (cf. the paper's Fig 6)")
    ax.legend(fontsize="small")
    _save(fig, path)


def fig_strain(path, test, red):
    plt = _pyplot()
    t_us = (red.time_s - red.incident_arrival_s) * 1e6
    shown = (t_us >= -2) & (t_us <= red.time_to_peak_s * 1e6 * 1.3 + 2)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(t_us[shown], red.specimen_strain[shown] * 1e6, color="k", label="centre gauge")
    w0, w1 = red.strain_rate_window_s
    in_window = (red.time_s >= w0) & (red.time_s <= w1)
    if in_window.sum() >= 2:
        coeffs = np.polyfit(red.time_s[in_window], red.specimen_strain[in_window], 1)
        tw = np.array([w0, w1])
        ax.plot((tw - red.incident_arrival_s) * 1e6, np.polyval(coeffs, tw) * 1e6, color="tab:red",
                lw=3, alpha=0.7, label=f"fit: {red.strain_rate_per_s:.2f} 1/s")
    ax.set_xlabel(r"time from incident-wave arrival ($\mu$s)")
    ax.set_ylabel(r"specimen strain ($\mu\varepsilon$)")
    ax.set_title(f"Specimen strain and its rate at {test.label} 1/s (cf. the paper's Fig 5)")
    ax.legend(fontsize="small")
    _save(fig, path)


def face_layer(z, dx):
    """The particles of the top lattice layer: the last of the run of full layers (at least
    half the fullest layer's particles) that starts at the fullest. Loose particles may have
    flown above the face (so not z.max()), in numbers and spread that no percentile or
    median over layers tolerates once the disc has fragmented."""
    layer = np.round(np.asarray(z, dtype=float) / dx).astype(int)    # the decks' lattice: z = k dx
    counts = np.bincount(layer - layer.min())
    k = int(np.argmax(counts))
    while k + 1 < counts.size and counts[k + 1] >= 0.5 * counts.max():
        k += 1
    return layer == k + layer.min()


def face_view(ax, cols, dx, title):
    """Damage on the loaded face z = B (the face the paper photographs)."""
    top = face_layer(cols["z"], dx)
    ax.set_aspect("equal")
    ax.set_xlim(-5.3, 5.3)
    ax.set_ylim(-5.3, 5.3)
    # one square per particle, as wide as the spacing: points per mm from the axes' size
    fig = ax.figure
    ax.apply_aspect()
    width_pt = ax.get_position().width * fig.get_figwidth() * 72.0
    side_pt = width_pt / 10.6 * dx * 1e3
    scatter = ax.scatter(cols["x"][top] * 1e3, cols["y"][top] * 1e3, c=cols["damage"][top],
                         cmap="inferno_r", vmin=0, vmax=1, s=side_pt ** 2, marker="s",
                         linewidths=0)
    ax.set_title(title, fontsize="medium")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.grid(False)
    for side in ("left", "bottom"):
        ax.spines[side].set_visible(False)
    return scatter


def fig_damage(path, entries, dx, title):
    """entries: (label, columns) per panel."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(entries), figsize=(max(3.0 * len(entries) + 0.8, 6.0), 3.6))
    axes = np.atleast_1d(axes)
    # fix the layout before drawing: the marker size follows from the axes' final size
    fig.subplots_adjust(left=0.02, right=0.86, top=0.82, bottom=0.03, wspace=0.08)
    colour_axis = fig.add_axes([0.885, 0.12, 0.015, 0.62])
    scatter = None
    for ax, (label, cols) in zip(axes, entries):
        scatter = face_view(ax, cols, dx, label)
    fig.suptitle(title + "   (loading along the vertical axis)")
    fig.colorbar(scatter, cax=colour_axis, label="damage")
    fig.savefig(path)
    plt.close(fig)


# --------------------------------------------------------------------------- the report


def table(header, rows) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def comparison_sentence(name, ours, other, what) -> str:
    verdict = "beats" if ours < other else "does not beat"
    return f"- {name} ({ours:.2f}%) {verdict} {what} ({other:.2f}%)."


def write_report(out: Path, options, results, law, loo_laws, dx, timings, data_line,
                 figures=True, progress=None) -> dict:
    from .study import EQ_4_1, PAPER_HORIZON_M, PEAK_TOL, RATE_TOL, best_run, \
        error_summary

    out = Path(out)
    fig_dir = out / "figures"
    fig_dir.mkdir(exist_ok=True)
    tests = [r.test for r in results]
    inverted = [best_run(r.inversion, r.test) for r in results]
    baseline = [r.baseline[0] for r in results]
    fitted = [r.fitted for r in results]
    loo = [r.loo for r in results]
    horizon = horizon_of(dx, options.horizon)
    scale = horizon / PAPER_HORIZON_M
    sensitivity = []                 # d ln peak / d ln G_c, from each test's inversion runs
    for r in results:
        gcs = np.log([run.gc for run in r.inversion])
        peaks = np.log([run.peak_stress_MPa for run in r.inversion])
        sensitivity.append(np.polyfit(gcs, peaks, 1)[0] if np.ptp(gcs) > 0.05 else 0.45)
    gc_band = [run.gc * PEAK_TOL / max(s, 0.1) for run, s in zip(inverted, sensitivity)]

    def rel(run, test):
        return run.peak_stress_MPa / test.peak_MPa - 1

    base_err = [rel(b, t) for b, t in zip(baseline, tests)]
    inv_err = [rel(i, t) for i, t in zip(inverted, tests)]
    fit_err = [rel(f, t) for f, t in zip(fitted, tests)]
    loo_err = [rel(l, t) for l, t in zip(loo, tests) if l is not None]
    paper_err = [t.paper_peak_MPa / t.peak_MPa - 1 for t in tests if t.paper_peak_MPa]
    summaries = {"baseline": error_summary(base_err), "inversion": error_summary(inv_err),
                 "fitted_law": error_summary(fit_err),
                 "leave_one_out": error_summary(loo_err) if loo_err else None,
                 "paper_table_2": error_summary(paper_err) if paper_err else None,
                 "straight_line_through_data": data_line["fit"],
                 "straight_line_through_data_leave_one_out": data_line["leave_one_out"]}

    # fracture measures from the fitted-law runs
    if progress:
        progress.say("== fracture measures and figures")
    frac, finals = [], {}
    for test, run in zip(tests, fitted):
        run_dir = out / run.directory
        cols = final_frame(run_dir)
        finals[test.label] = cols
        measures = fracture.fracture_measures(cols, RADIUS_M)
        onset = fracture.damage_onset(frames_of(run_dir), RADIUS_M)
        measures["damage_onset_y_over_R"] = onset[1] if onset else None
        measures["damage_onset_at"] = ("contact ends" if onset and onset[1] > 0.6 else
                                       "centre" if onset and onset[1] < 0.3 else
                                       "between" if onset else "no damage")
        frac.append(measures)

    figure_files = {}
    if figures:
        reductions = [reduction_of(out / run.directory) for run in fitted]
        figure_files["peaks"] = "figures/fig07_10_peak_vs_rate.png"
        fig_peaks(out / figure_files["peaks"], tests, baseline, fitted, loo,
                  "Peak splitting stress against strain rate (cf. Figs 7 and 10)")
        figure_files["gdc"] = "figures/fig08_gdc_vs_rate.png"
        fig_gdc(out / figure_files["gdc"], tests, [i.gc for i in inverted], gc_band, law,
                horizon, PAPER_HORIZON_M)
        figure_files["stress_time"] = "figures/fig09_stress_time.png"
        fig_stress_time(out / figure_files["stress_time"], tests, reductions)
        k_top = int(np.argmax([t.rate for t in tests]))
        figure_files["waves"] = f"figures/fig06_waves_{tests[k_top].label}.png"
        fig_waves(out / figure_files["waves"], tests[k_top], reductions[k_top])
        figure_files["strain"] = f"figures/fig05_strain_{tests[k_top].label}.png"
        fig_strain(out / figure_files["strain"], tests[k_top], reductions[k_top])
        for key, rates, name in (("damage_low", LOW_RATES, "fig11_damage_low_rates.png"),
                                 ("damage_high", HIGH_RATES, "fig13_damage_high_rates.png")):
            entries = [(f"{t.label} 1/s", finals[t.label]) for t in tests
                       if any(abs(t.rate - r) < 1e-6 for r in rates)]
            if entries:
                figure_files[key] = f"figures/{name}"
                fig_damage(out / figure_files[key], entries, dx,
                           "Damage on the specimen face, fitted law")
        k_low = int(np.argmin([t.rate for t in tests]))
        series = frames_of(out / fitted[k_low].directory)
        if series:
            dt = 0.5 * dx / math.sqrt(500e9 / 4750.0)
            damaged = [s for s in series if fracture.damaged_fraction(s[1]["damage"]) > 0]
            first = series.index(damaged[0]) if damaged else 0
            # six frames from just before the first damage to the end of the run
            start = max(first - 1, 0)
            picks = series[start::max(1, (len(series) - start) // 5)][:6]
            figure_files["crack_growth"] = f"figures/fig12_crack_growth_{tests[k_low].label}.png"
            fig_damage(out / figure_files["crack_growth"],
                       [(f"t = {step * dt * 1e6:.1f} µs", cols) for step, cols in picks], dx,
                       f"Crack growth at {tests[k_low].label} 1/s (cf. Fig 12)")

    per_rate = []
    for k, r in enumerate(results):
        t = r.test
        per_rate.append({
            "strain_rate_per_s": t.rate, "measured_peak_MPa": t.peak_MPa,
            "paper_simulated_peak_MPa": t.paper_peak_MPa,
            "pulse_amplitude_MPa": inverted[k].amplitude_Pa / 1e6,
            "baseline_peak_MPa": baseline[k].peak_stress_MPa,
            "baseline_strain_rate_per_s": baseline[k].strain_rate_per_s,
            "inverted_gc_J_m2": inverted[k].gc, "inverted_gc_uncertainty_J_m2": gc_band[k],
            "inverted_peak_MPa": inverted[k].peak_stress_MPa,
            "inverted_strain_rate_per_s": inverted[k].strain_rate_per_s,
            "inversion_runs": len(r.inversion),
            "inversion_within_tolerance": bool(abs(inv_err[k]) <= PEAK_TOL
                                               and abs(inverted[k].strain_rate_per_s / t.rate - 1)
                                               <= RATE_TOL),
            "fitted_gc_J_m2": fitted[k].gc, "fitted_peak_MPa": fitted[k].peak_stress_MPa,
            "fitted_strain_rate_per_s": fitted[k].strain_rate_per_s,
            "loo_gc_J_m2": r.loo_gc, "loo_peak_MPa": loo[k].peak_stress_MPa if loo[k] else None,
            "fracture": frac[k]})

    study = {
        "resolution": options.resolution, "particle_spacing_m": dx, "horizon_m": horizon,
        "contact": options.contact,
        "particles": inverted[0].particles, "bonds": inverted[0].bonds,
        "runs": sum(len(r.inversion) + len(r.baseline) + 2 for r in results),
        "tolerances": {"peak": PEAK_TOL, "strain_rate": RATE_TOL},
        "fit": {"a_J_m2_s": law.a, "b_J_m2": law.b, "sigma_a": law.sigma_a,
                "sigma_b": law.sigma_b, "covariance_ab": law.covariance_ab,
                "r_squared": law.r_squared, "residual_rms_J_m2": law.residual_rms},
        "eq_4_1": {"a_J_m2_s": EQ_4_1[0], "b_J_m2": EQ_4_1[1],
                   "paper_horizon_m": PAPER_HORIZON_M},
        "fit_scaled_to_paper_horizon": {"a_J_m2_s": law.a / scale, "b_J_m2": law.b / scale,
                                        "sigma_a": law.sigma_a / scale,
                                        "sigma_b": law.sigma_b / scale, "factor": 1 / scale},
        "errors": summaries, "straight_line_through_data": data_line,
        "per_rate": per_rate, "figures": figure_files}
    (out / "report.md").write_text(markdown(study, tests, timings, law, scale, summaries,
                                            BASELINE_GC, figure_files))
    return study


def critical_stretch(gc: float, horizon: float, bulk_modulus: float = 500e9 / 1.5) -> float:
    return math.sqrt(5.0 * gc / (9.0 * bulk_modulus * horizon))


def gc_sentence(ratios, horizon_ratio: float, spacings_per_horizon: float) -> str:
    """What the inverted G_c says against Eq 4.1, measured against the horizon scaling."""
    lo, hi = min(ratios), max(ratios)
    median = float(np.median(ratios))
    text = (f"The inverted G_c is {lo:.2f} to {hi:.2f} times Eq 4.1. If the disc's strength "
            "were set by the critical stretch alone, the same peaks would call for G_c in "
            f"proportion to the horizon, {horizon_ratio:.2f} times Eq 4.1 here. ")
    if hi < 0.5 * horizon_ratio:
        text += ("The inversion needs far less than that: at this discretisation the disc "
                 "holds more per unit critical stretch than the paper's mesh, because its "
                 "strength is also set by how many bonds cross the crack path and by how the "
                 "load enters through the few particles at each contact (where damage starts)")
    elif lo > 2.0 * horizon_ratio:
        text += ("The inversion needs more than that: this discretisation is weaker per unit "
                 "critical stretch than the paper's mesh (the contacts crush early)")
    elif abs(median / horizon_ratio - 1) <= 0.25:
        text += (f"The inversion follows that scaling: the median ratio is {median:.2f}, "
                 f"{100 * (median / horizon_ratio - 1):+.0f}% from it, so that the critical "
                 "stretches here and in the paper (the last two columns) nearly coincide and "
                 "the fit times δ_paper/δ is close to Eq 4.1 (only a study at other horizons "
                 "can show whether the scaling holds in general)")
    else:
        text += "The inversion agrees with that scaling within a factor of two"
    if spacings_per_horizon >= 3.999 and abs(spacings_per_horizon - round(spacings_per_horizon)) < 1e-3:
        return text + (". At a fixed horizon and 4 or more spacings to it, the calibrated G_c "
                       "is converged in the grid (doc/study.rst); it is a parameter of the model "
                       "at its horizon, and Eq 4.1 belongs to the paper's.")
    return text + (". A calibrated G_c is therefore a parameter of the model at its horizon "
                   "and grid, not the material's fracture energy: it must be calibrated again "
                   "when either changes, and Eq 4.1 cannot be carried over from LS-DYNA's DG "
                   "elements to this grid without it.")


def curvature_sentence(rows, fit) -> str:
    """Whether the inverted values bend away from the straight line (the sign pattern of the
    residuals at the ends and in the middle)."""
    residual = [r["inverted_gc_J_m2"] - (fit["a_J_m2_s"] * r["strain_rate_per_s"]
                                         + fit["b_J_m2"]) for r in rows]
    if len(residual) < 4:
        return "Too few tests to judge the shape of G_dc against the rate."
    ends = residual[0] + residual[-1]
    middle = sum(residual[1:-1]) / (len(residual) - 2)
    if ends > 0 > middle:
        shape = ("convex: the inverted values lie above the line at both ends and below it in "
                 "between, as they must if the peak grows like sqrt(G_c) and nearly linearly "
                 "with the rate, so that G_c grows like the square of the rate")
    elif ends < 0 < middle:
        shape = "concave: the inverted values lie below the line at both ends, above it between"
    else:
        shape = "without a clear curvature"
    return (f"The residuals of the fit are {shape}; the intercept b = {fit['b_J_m2']:.0f} J/m^2 "
            "is an extrapolation of the line to zero rate, not the quasi-static toughness.")


def inertia_sentence(rows) -> str:
    """How much of the measured rise of the peak from the lowest to the highest rate the
    baseline (one G_c, so only inertia and loading rate) reproduces."""
    lo, hi = rows[0], rows[-1]
    measured = hi["measured_peak_MPa"] - lo["measured_peak_MPa"]
    base = hi["baseline_peak_MPa"] - lo["baseline_peak_MPa"]
    share = base / measured if measured else float("nan")
    return (f"From {lo['strain_rate_per_s']:g} to {hi['strain_rate_per_s']:g} 1/s the measured "
            f"peak rises by {measured:.1f} MPa and the baseline's by {base:.1f} MPa: with one "
            f"G_c, inertia and the loading rate account for {100 * share:.1f}% of the measured "
            "rate effect, and the rest must come from a rate-dependent fracture energy.")


def scatter_sentence(rows) -> str:
    """Tests whose measured peak falls although the rate rises: no monotone law follows them."""
    dips = [(a, b) for a, b in zip(rows, rows[1:])
            if b["measured_peak_MPa"] < a["measured_peak_MPa"]]
    text = ("A G_dc law that grows with the rate makes the peak grow with the rate too, so it "
            "cannot follow a test whose peak sits below that of a slower test")
    if not dips:
        return text + "; this data has none, so its scatter about a line is what limits a fit."
    listed = "; ".join(f"{b['strain_rate_per_s']:g} 1/s ({b['measured_peak_MPa']:.2f} MPa) lies "
                       f"below {a['strain_rate_per_s']:g} 1/s ({a['measured_peak_MPa']:.2f} MPa)"
                       for a, b in dips)
    return (text + f": here {listed}. The scatter of the data about a line is a floor that no "
            "such law, the paper's or this one, can go below.")


CONTACT_NOTE = {
    "penalty": " (a stiff penalty on the particle centres: the load goes to whole lattice rows, "
               "so the peaks depend on where they fall, doc/fix_shpb_bar.rst)",
    "hertz": " (Hertz's line contact on the disc's true surface, doc/fix_shpb_bar.rst)"}


def markdown(study, tests, timings, law, scale, summaries, gc_baseline, figure_files) -> str:
    rows = study["per_rate"]
    dx, horizon = study["particle_spacing_m"], study["horizon_m"]
    md = [f"# ZrB2-SiC dynamic Brazilian-disc study ({study['resolution']} resolution)", "",
          f"Particle spacing {dx * 1e3:.3g} mm, horizon {horizon * 1e3:.3g} mm "
          f"({horizon / dx:.3g} dx), bar-specimen contact {study.get('contact', 'penalty')}"
          f"{CONTACT_NOTE.get(study.get('contact', 'penalty'), '')}, "
          f"{study['particles']} particles and {study['bonds']} bonds in the disc; "
          f"{study['runs']} LAMMPS runs. The paper's horizon is "
          f"{study['eq_4_1']['paper_horizon_m'] * 1e3:.3f} mm (1.01 times the diagonal of "
          "its 120 000 elements). Tolerances: peak stress "
          f"{100 * study['tolerances']['peak']:.0f}%, strain rate "
          f"{100 * study['tolerances']['strain_rate']:.0f}%.", "",
          "Each test's incident pulse (a 200 µs half-sine) is the one for which the inverted "
          "model reproduces the test's strain rate and peak; the baseline, fitted-law and "
          "leave-one-out runs use that same pulse, as the paper drove its simulations by "
          "the measured incident waves.", ""]

    md += ["## 1. Baseline: rate-independent G_c = "
           f"{gc_baseline:.2f} J/m^2", "",
           table(["rate (1/s)", "measured (MPa)", "baseline (MPa)", "error", "baseline rate (1/s)"],
                 [[f"{r['strain_rate_per_s']:g}", f"{r['measured_peak_MPa']:.2f}",
                   f"{r['baseline_peak_MPa']:.1f}",
                   f"{percent(r['baseline_peak_MPa'] / r['measured_peak_MPa'] - 1):+.1f}%",
                   f"{r['baseline_strain_rate_per_s']:.2f}"] for r in rows]), "",
           f"Max error {summaries['baseline']['max_percent']:.1f}%, RMS "
           f"{summaries['baseline']['rms_percent']:.1f}%. " + inertia_sentence(rows), ""]

    md += ["## 2. Per-test inversion", "",
           table(["rate (1/s)", "measured (MPa)", "G_c (J/m^2)", "± (1% of peak)",
                  "peak (MPa)", "error", "rate (1/s)", "pulse (MPa)", "runs"],
                 [[f"{r['strain_rate_per_s']:g}", f"{r['measured_peak_MPa']:.2f}",
                   f"{r['inverted_gc_J_m2']:.0f}", f"{r['inverted_gc_uncertainty_J_m2']:.0f}",
                   f"{r['inverted_peak_MPa']:.1f}",
                   f"{percent(r['inverted_peak_MPa'] / r['measured_peak_MPa'] - 1):+.2f}%",
                   f"{r['inverted_strain_rate_per_s']:.2f}", f"{r['pulse_amplitude_MPa']:.1f}",
                   str(r["inversion_runs"]) + ("" if r["inversion_within_tolerance"]
                                               else " (not within tolerance)")]
                  for r in rows]), "",
           "The ± column is the G_c change that moves the peak by 1%, from the slope of "
           "ln(peak) against ln(G_c) over the test's own inversion runs.", ""]

    fit = study["fit"]
    scaled = study["fit_scaled_to_paper_horizon"]
    paper_delta = study["eq_4_1"]["paper_horizon_m"]
    ratios = [r["inverted_gc_J_m2"] / (27.13 * r["strain_rate_per_s"] + 43.80) for r in rows]
    md += ["## 3. Fit of G_dc = a rate + b", "",
           f"- fitted here: a = {fit['a_J_m2_s']:.2f} ± {fit['sigma_a']:.2f} J/m^2 per 1/s, "
           f"b = {fit['b_J_m2']:.1f} ± {fit['sigma_b']:.1f} J/m^2 (R^2 = {fit['r_squared']:.3f}, "
           f"residual RMS {fit['residual_rms_J_m2']:.0f} J/m^2)",
           "- the paper (Eq 4.1): a = 27.13, b = 43.80",
           f"- fitted here, times δ_paper/δ = {scaled['factor']:.3f}: a = "
           f"{scaled['a_J_m2_s']:.2f} ± {scaled['sigma_a']:.2f}, b = {scaled['b_J_m2']:.1f} ± "
           f"{scaled['sigma_b']:.1f}", "",
           table(["rate (1/s)", "inverted G_c", "Eq 4.1 G_c", "ratio", "s0 here", "s0 paper"],
                 [[f"{r['strain_rate_per_s']:g}", f"{r['inverted_gc_J_m2']:.0f}",
                   f"{27.13 * r['strain_rate_per_s'] + 43.80:.0f}", f"{q:.2f}",
                   f"{critical_stretch(r['inverted_gc_J_m2'], horizon):.2e}",
                   f"{critical_stretch(27.13 * r['strain_rate_per_s'] + 43.80, paper_delta):.2e}"]
                  for r, q in zip(rows, ratios)]), "",
           "s0 = sqrt(5 G_c / (9 K δ)) (Eq 3.5, K = 333 GPa) is the critical stretch each G_c "
           f"gives at its horizon: {horizon * 1e3:.2f} mm here, {paper_delta * 1e3:.3f} mm in "
           "the paper (1.01 times the diagonal of its 120 000 elements).", "",
           gc_sentence(ratios, horizon / paper_delta, horizon / dx), "",
           curvature_sentence(rows, fit), ""]

    md += ["## 4. Re-simulation with the fitted law and leave-one-out", "",
           table(["rate (1/s)", "measured (MPa)", "fitted law (MPa)", "error", "LOO G_c",
                  "LOO (MPa)", "LOO error", "paper (MPa)", "paper error"],
                 [[f"{r['strain_rate_per_s']:g}", f"{r['measured_peak_MPa']:.2f}",
                   f"{r['fitted_peak_MPa']:.1f}",
                   f"{percent(r['fitted_peak_MPa'] / r['measured_peak_MPa'] - 1):+.1f}%",
                   f"{r['loo_gc_J_m2']:.0f}" if r["loo_gc_J_m2"] else "-",
                   f"{r['loo_peak_MPa']:.1f}" if r["loo_peak_MPa"] else "-",
                   f"{percent(r['loo_peak_MPa'] / r['measured_peak_MPa'] - 1):+.1f}%"
                   if r["loo_peak_MPa"] else "-",
                   f"{r['paper_simulated_peak_MPa']:.2f}" if r["paper_simulated_peak_MPa"] else "-",
                   f"{percent(r['paper_simulated_peak_MPa'] / r['measured_peak_MPa'] - 1):+.2f}%"
                   if r["paper_simulated_peak_MPa"] else "-"] for r in rows]), ""]
    names = [("fitted law", "fitted_law"), ("leave-one-out", "leave_one_out"),
             ("paper's Table 2", "paper_table_2"),
             ("straight line through the data", "straight_line_through_data"),
             ("straight line, leave-one-out", "straight_line_through_data_leave_one_out")]
    md += [table(["peak-stress errors", "max", "RMS"],
                 [[label, f"{summaries[key]['max_percent']:.2f}%",
                   f"{summaries[key]['rms_percent']:.2f}%"] for label, key in names
                  if summaries.get(key)]), ""]
    fl, lo = summaries["fitted_law"], summaries.get("leave_one_out")
    line, line_loo = summaries["straight_line_through_data"], \
        summaries.get("straight_line_through_data_leave_one_out")
    paper = summaries.get("paper_table_2")
    md += ["What the model beats and what it cannot:"]
    if paper:
        md.append(comparison_sentence("The fitted law's max error", fl["max_percent"],
                                      paper["max_percent"], "the paper's max error"))
        md.append(comparison_sentence("Its RMS error", fl["rms_percent"], paper["rms_percent"],
                                      "the paper's RMS error"))
    md.append(comparison_sentence("Its RMS error", fl["rms_percent"], line["rms_percent"],
                                  "a straight line through the measured peaks, the data's own "
                                  "scatter about a linear trend"))
    if lo and line_loo:
        md.append(comparison_sentence("The leave-one-out RMS error", lo["rms_percent"],
                                      line_loo["rms_percent"],
                                      "the straight line's leave-one-out RMS error"))
    md += ["", scatter_sentence(rows), ""]

    md += ["## 5. Figures", ""]
    captions = {"peaks": "Peak splitting stress against strain rate (Figs 7 and 10)",
                "gdc": "G_dc against strain rate (Fig 8)",
                "stress_time": "Splitting stress against time at every rate (Fig 9)",
                "waves": "Incident, reflected and transmitted waves (Fig 6)",
                "strain": "Specimen strain against time with the fitted strain rate (Fig 5)",
                "damage_low": "Damage patterns at the lower rates (Fig 11)",
                "damage_high": "Damage patterns at the higher rates (Fig 13)",
                "crack_growth": "Crack growth over time at the lowest rate (Fig 12)"}
    for key, name in figure_files.items():
        md += [f"### {captions.get(key, key)}", "", f"![{captions.get(key, key)}]({name})", ""]

    md += ["## 6. Fracture measures (fitted-law runs, final state)", "",
           "Damaged: damage >= 0.25. Width: x-extent (5-95%) of the damaged particles with "
           "|y| < R/2. Angle: principal axis of those particles against the loading "
           "direction y. Large fragment: more than 5% of the particles (compute "
           "peri/fragments). Onset: mean |y|/R of the first damaged particles (dumps 1 µs apart).", "",
           table(["rate (1/s)", "damaged", "width (mm)", "crack angle", "fragments",
                  "large", "large shares", "onset |y|/R", "onset at"],
                 [[f"{r['strain_rate_per_s']:g}",
                   f"{percent(r['fracture']['damaged_fraction']):.1f}%",
                   f"{r['fracture']['fracture_width_mm']:.2f}",
                   f"{r['fracture']['crack_angle_deg']:.1f}°",
                   r["fracture"].get("fragments", "n/a"),
                   r["fracture"].get("large_fragments", "n/a"),
                   ", ".join(f"{100 * s:.0f}%" for s in r["fracture"].get(
                       "large_fragment_shares", [])) or "n/a",
                   f"{r['fracture']['damage_onset_y_over_R']:.2f}"
                   if r["fracture"]["damage_onset_y_over_R"] is not None else "-",
                   r["fracture"]["damage_onset_at"]] for r in rows]), ""]

    md += ["## 7. Time taken", "",
           table(["stage", "wall time (s)"], [[k, f"{v:.0f}"] for k, v in timings.items()]),
           ""]
    return "\n".join(md)


def diagnosis_section(d: dict) -> str:
    """Section 8 of the study's report: `diagnose` on the same tests (study --diagnose)."""
    md = [f"## 8. Diagnosis of the data ({d['resolution']} resolution)", "",
          f"`bin/peri-shpb diagnose` on these tests (summary rows: peaks only) names the cause "
          f"**{d['cause']}**: {d['reason']}. Full report: [{d['report']}]({d['report']}).", ""]
    from .diagnose_report import inertia_share_sentence, parameter_text, search_sentence
    share = d.get("inertia_share_of_rate_effect")
    if share is not None:
        md += [inertia_share_sentence(share), ""]
    if search_sentence(d):
        md += [search_sentence(d), ""]
    second = d.get("second_cause") or {}
    if second.get("searched"):
        md += [f"A second cause, each other extension searched beside {d['cause']}: "
               f"**{second['cause']}**. {second['reason']}."
               + ("" if len(d.get("causes", [])) < 2 else " Joint fit: " + ", ".join(
                   f"{n} = {v:.4g} {d['parameters'][n]['unit']}"
                   for n, v in d["joint_parameters"].items()) + "."), ""]
    rows = []
    for name, p in d["parameters"].items():
        e = d["extensions"][name]
        rows.append([name, parameter_text(p), f"{e['misfit_fitted']:.1f}",
                     f"{e['scaled_misfit_drop']:.1f}", f"{100 * e['heldout_gain']:.1f}%",
                     "yes" if e["significant"] else "no"])
    md += [table(["extension", "fitted parameter", "misfit", "drop (scaled)", "held-out gain",
                  "significant"], rows), ""]
    before, after = d["error_before"]["peak_stress_MPa"], d["error_after"]["peak_stress_MPa"]
    md += [f"Peak-stress error of the baseline: max {before['max_percent']:.1f}%, RMS "
           f"{before['rms_percent']:.1f}%; with the cause fitted: max "
           f"{after['max_percent']:.1f}%, RMS {after['rms_percent']:.1f}% (gain "
           f"{d['gain']['peak_stress_MPa']['rms']:.1f} points RMS). Noise of the peaks, "
           f"estimated from the table: "
           f"{100 * d['noise']['summary']['relative_noise_of_peaks']:.1f}%.", ""]
    return "\n".join(md)
