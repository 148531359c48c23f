"""The reduction's figures: the overview (bar waves at the interfaces and the splitting-
stress history) and the three figures a lab reports, numbered as in the study: Fig. 5 (the
specimen strain and its rate window), Fig. 6 (the three bar waves) and Fig. 9 (the
stress-time curve with the stresses of P1 and P2).

matplotlib is imported here only, so that the rest of the package (and the tests that
do not plot) never pays for it or needs a display.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .reduce import Reduction, splitting_stress_MPa

PLOT_FILE = "reduced.png"
FIG5_FILE = "fig5_specimen_strain.png"
FIG6_FILE = "fig6_bar_waves.png"
FIG9_FILE = "fig9_stress_time.png"
LOAD_LABELS = {"mean": "P = (P1 + P2)/2", "transmitted": "P = P2", "incident": "P = P1"}


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")  # files only; never try to open a window
    import matplotlib.pyplot as plt
    return plt


def _title(reduction: Reduction, what: str) -> str:
    return f"{what}: {reduction.test_name}" if reduction.test_name else what


def _passage_us(reduction: Reduction):
    start, end = reduction.first_passage_s
    return ((start - reduction.incident_arrival_s) * 1e6,
            (end - reduction.incident_arrival_s) * 1e6)


def plot_reduction(reduction: Reduction, path, dpi: int = 150) -> Path:
    """Write the two-panel figure to ``path`` (PNG) and return the path."""
    plt = _pyplot()

    # Time from the arrival of the incident wave at the specimen, in microseconds: the
    # same origin as the reported time to peak, so the marked peak reads off directly.
    t_us = (reduction.time_s - reduction.incident_arrival_s) * 1e6
    pulse_us = reduction.incident_pulse_duration_s * 1e6
    shown = (t_us >= -0.1 * pulse_us) & (t_us <= 1.3 * pulse_us)
    t_us = t_us[shown]

    fig, (ax_waves, ax_stress) = plt.subplots(2, 1, figsize=(7.5, 7.0), sharex=True)

    microstrain = 1e6
    ax_waves.plot(t_us, reduction.incident_strain[shown] * microstrain, color="tab:blue",
                  label=r"incident $\varepsilon_i$")
    ax_waves.plot(t_us, reduction.reflected_strain[shown] * microstrain, color="tab:red",
                  label=r"reflected $\varepsilon_r$")
    ax_waves.plot(t_us, reduction.transmitted_strain[shown] * microstrain, color="tab:green",
                  label=r"transmitted $\varepsilon_t$")
    # Equilibrium reads off as the overlap of eps_i + eps_r with eps_t (P1 = P2).
    ax_waves.plot(t_us, (reduction.incident_strain + reduction.reflected_strain)[shown]
                  * microstrain, color="0.2", linestyle="--", linewidth=1.0, zorder=3,
                  label=r"$\varepsilon_i + \varepsilon_r$")
    ax_waves.axhline(0.0, color="0.6", linewidth=0.6)
    ax_waves.set_ylabel(r"bar strain at interface ($\mu\varepsilon$, tension +)")
    ax_waves.set_title(f"SHPB reduction: {reduction.test_name}" if reduction.test_name
                       else "SHPB reduction")
    ax_waves.legend(loc="best", fontsize="small", ncol=2)
    ax_waves.grid(True, alpha=0.3)

    stress_line, = ax_stress.plot(t_us, reduction.stress_MPa[shown], color="black",
                                  label=r"splitting stress $\sigma_{ST}$")
    peak_t_us = (reduction.peak_time_s - reduction.incident_arrival_s) * 1e6
    peak_marker, = ax_stress.plot([peak_t_us], [reduction.peak_stress_MPa], marker="o",
                                  color="tab:orange", linestyle="none",
                                  label=f"peak {reduction.peak_stress_MPa:.1f} MPa "
                                        f"at {peak_t_us:.1f} $\\mu$s")
    window_us = [(t - reduction.incident_arrival_s) * 1e6 for t in reduction.strain_rate_window_s]
    window_patch = ax_stress.axvspan(*window_us, color="tab:purple", alpha=0.12,
                                     label=f"strain-rate window "
                                           f"({reduction.strain_rate_per_s:.3g} 1/s)")
    ax_stress.set_xlabel(r"time from incident-wave arrival at specimen ($\mu$s)")
    ax_stress.set_ylabel("splitting tensile stress (MPa)")
    ax_stress.grid(True, alpha=0.3)

    ax_ratio = ax_stress.twinx()
    ratio_line, = ax_ratio.plot(t_us, reduction.equilibrium_ratio[shown], color="tab:cyan",
                                linewidth=1.0, label=r"$P_1/P_2$")
    ax_ratio.axhline(1.0, color="tab:cyan", linestyle=":", linewidth=0.8)
    # P1/P2 blows up at the foot of the pulses; a fixed range keeps the equilibrium visible.
    ax_ratio.set_ylim(0.0, 2.0)
    ax_ratio.set_ylabel(r"equilibrium ratio $P_1/P_2$ (-)")

    handles = [stress_line, peak_marker, window_patch, ratio_line]
    ax_stress.legend(handles, [h.get_label() for h in handles], loc="upper left",
                     fontsize="small")

    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def plot_fig9_stress(reduction: Reduction, path, dpi: int = 150) -> Path:
    """Fig. 9: the splitting stress against time, with the stresses that P1 and P2 alone
    give (their overlap is the force balance), the peak and the loading branch."""
    plt = _pyplot()
    t_us = (reduction.time_s - reduction.incident_arrival_s) * 1e6
    start, end = _passage_us(reduction)
    shown = (t_us >= start - 0.05 * (end - start)) & (t_us <= end)
    diameter, thickness = reduction.specimen_geometry_m
    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    # the mean underneath, wide and light, so that P1 and P2 show on it where they part
    ax.plot(t_us[shown], reduction.stress_MPa[shown], color="0.55", lw=3.0, zorder=1,
            label=r"$\sigma_{ST}$, " + LOAD_LABELS[reduction.options.load])
    for force, label, colour in ((reduction.P1_N, "from P1 (incident face)", "tab:blue"),
                                 (reduction.P2_N, "from P2 (transmitted face)", "tab:green")):
        ax.plot(t_us[shown], splitting_stress_MPa(force, diameter, thickness,
                                                  reduction.specimen_flat_angle_deg)[shown], lw=1.1,
                color=colour, ls="--", zorder=2, label=r"$2P/(\pi D B)$ " + label)
    peak_us = reduction.time_to_peak_s * 1e6
    ax.plot([peak_us], [reduction.peak_stress_MPa], "o", color="tab:orange",
            label=f"peak {reduction.peak_stress_MPa:.1f} MPa at {peak_us:.1f} $\\mu$s")
    b0, b1 = ((t - reduction.incident_arrival_s) * 1e6 for t in reduction.loading_branch_s)
    if math.isfinite(b0):
        ax.axvspan(b0, b1, color="tab:purple", alpha=0.12,
                   label=f"loading branch: {reduction.loading_rate_MPa_per_us:.2f} MPa/$\\mu$s, "
                         f"imbalance {reduction.force_imbalance_rms:.1%}")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel(r"time from incident-wave arrival at the specimen ($\mu$s)")
    ax.set_ylabel("splitting tensile stress (MPa)")
    ax.set_title(_title(reduction, "Fig. 9, splitting stress against time"))
    ax.legend(fontsize="small", loc="upper right")
    ax.grid(True, alpha=0.3)
    return _save(fig, path, dpi)


def plot_fig5_strain(reduction: Reduction, path, dpi: int = 150) -> Path:
    """Fig. 5: the specimen gauge against time, the strain-rate window and the fitted line."""
    plt = _pyplot()
    t_us = (reduction.time_s - reduction.incident_arrival_s) * 1e6
    w0, w1 = ((t - reduction.incident_arrival_s) * 1e6 for t in reduction.strain_rate_window_s)
    peak_us = reduction.time_to_peak_s * 1e6
    # past the peak a crack runs under the gauge: show a little of it, not its run-away
    shown = (t_us >= -0.1 * peak_us - 1.0) & (t_us <= max(1.3 * peak_us, w1) + 1.0)
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(t_us[shown], reduction.specimen_strain[shown] * 1e6, color="black",
            label="specimen gauge (disc centre)")
    in_window = (t_us >= w0) & (t_us <= w1)
    slope, intercept = np.polyfit(reduction.time_s[in_window],
                                  reduction.specimen_strain[in_window], 1)
    ends = np.array(reduction.strain_rate_window_s)
    ax.plot((ends - reduction.incident_arrival_s) * 1e6, (slope * ends + intercept) * 1e6,
            color="tab:red", lw=3, alpha=0.7,
            label=f"fit: {reduction.strain_rate_per_s:.2f} $\\pm$ "
                  f"{reduction.strain_rate_stderr_per_s:.2g} 1/s")
    ax.axvspan(w0, w1, color="tab:red", alpha=0.1, label="strain-rate window")
    ax.axvline(peak_us, color="0.5", ls=":", lw=1, label=f"peak stress, {peak_us:.1f} $\\mu$s")
    ax.set_xlabel(r"time from incident-wave arrival at the specimen ($\mu$s)")
    ax.set_ylabel(r"specimen strain ($\mu\varepsilon$, tension +)")
    ax.set_title(_title(reduction, "Fig. 5, specimen strain and strain rate"))
    ax.legend(fontsize="small", loc="upper left")
    ax.grid(True, alpha=0.3)
    return _save(fig, path, dpi)


def plot_fig6_waves(reduction: Reduction, path, dpi: int = 150) -> Path:
    """Fig. 6: incident, reflected and transmitted waves at the specimen faces over the
    first passage (the reduced part of the record)."""
    plt = _pyplot()
    t_us = (reduction.time_s - reduction.incident_arrival_s) * 1e6
    start, end = _passage_us(reduction)
    shown = (t_us >= start - 0.1 * (end - start)) & (t_us <= end + 0.1 * (end - start))
    fig, ax = plt.subplots(figsize=(7.0, 4.4))
    for wave, label, colour in ((reduction.incident_strain, r"incident $\varepsilon_i$",
                                 "tab:blue"),
                                (reduction.reflected_strain, r"reflected $\varepsilon_r$",
                                 "tab:red"),
                                (reduction.transmitted_strain, r"transmitted $\varepsilon_t$",
                                 "tab:green")):
        ax.plot(t_us[shown], wave[shown] * 1e6, color=colour, label=label)
    ax.axvspan(start, end, color="0.85", alpha=0.5, zorder=0, label="first passage")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel(r"time from incident-wave arrival at the specimen ($\mu$s)")
    ax.set_ylabel(r"bar strain at the specimen faces ($\mu\varepsilon$, tension +)")
    ax.set_title(_title(reduction, "Fig. 6, incident, reflected and transmitted waves"))
    ax.legend(fontsize="small", loc="best")
    ax.grid(True, alpha=0.3)
    return _save(fig, path, dpi)


def plot_paper_figures(reduction: Reduction, directory, dpi: int = 150) -> list:
    """Figs. 5, 6 and 9 into ``directory``; returns their paths."""
    directory = Path(directory)
    return [plot_fig5_strain(reduction, directory / FIG5_FILE, dpi),
            plot_fig6_waves(reduction, directory / FIG6_FILE, dpi),
            plot_fig9_stress(reduction, directory / FIG9_FILE, dpi)]


def _save(fig, path, dpi) -> Path:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
