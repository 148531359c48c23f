#!/usr/bin/python3
"""Makes the figures of doc/peri_shpb_reduce.rst from synthetic tests with known answers:

    /usr/bin/python3 doc/img/reduce/make_figures.py

fig5/6/9: a lab-like record (230 MPa at 50 1/s, 0.3% gauge noise, the second passage of the
waves at 0.7 of the first) reduced with ``--lowpass 1e6 --align measured --plot``;
second_passage.png: what the first-passage window keeps out; dispersion.png: a dispersed
60 us pulse with and without the Pochhammer-Chree correction.
"""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "python"))

from peri_shpb.plotting import _pyplot, plot_paper_figures  # noqa: E402
from peri_shpb.reduce import ReductionOptions, reduce_test  # noqa: E402
from peri_shpb.synthetic import SyntheticSpec, make_synthetic_test  # noqa: E402

LAB = SyntheticSpec(peak_stress_MPa=230.0, second_passage_fraction=0.7, noise_std=3e-6, seed=2)


def paper_figures():
    test, _ = make_synthetic_test(LAB)
    test.path = Path("synthetic_230MPa")
    reduction = reduce_test(test, ReductionOptions(lowpass_Hz=1e6, alignment="measured"))
    plot_paper_figures(reduction, HERE, dpi=110)


def second_passage():
    plt = _pyplot()
    test, truth = make_synthetic_test(SyntheticSpec(peak_stress_MPa=230.0,
                                                    second_passage_fraction=0.7))
    kept = reduce_test(test)
    everything = reduce_test(test, ReductionOptions(passage_margin=10.0))  # the old reading
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.5, 6.4))
    t_us = test.time_s * 1e6
    top.plot(t_us, test.incident_bar_strain * 1e6, color="tab:blue", label="incident-bar gauge")
    top.plot(t_us, test.transmitted_bar_strain * 1e6, color="tab:green",
             label="transmitted-bar gauge")
    separation = kept.separation
    end = (separation.first_reflection_time_s + kept.first_passage_s[1]
           - kept.first_passage_s[0]) * 1e6
    top.axvspan(separation.split_time_s * 1e6, end, color="tab:red", alpha=0.1,
                label="reflected window (first passage)")
    second = (LAB.incident_gauge_arrival_s + 2 * LAB.incident_bar_length_m
              / LAB.wave_speed_m_s) * 1e6
    top.annotate("second pass, 2L/c0 later", (second + 40, -700), (second + 120, -900),
                 arrowprops=dict(arrowstyle="->", color="0.3"), fontsize="small")
    top.set_xlabel(r"record time ($\mu$s)")
    top.set_ylabel(r"gauge strain ($\mu\varepsilon$, tension +)")
    top.set_title("Second passage: 1.2 m bars, a second pass at 0.7 of the first")
    top.legend(fontsize="small", loc="upper right")
    top.grid(True, alpha=0.3)
    t_us = (everything.time_s - everything.incident_arrival_s) * 1e6
    bottom.plot(t_us, everything.stress_MPa, color="0.6", lw=1.2,
                label=f"whole record: peak {everything.peak_stress_MPa:.1f} MPa, "
                      f"{everything.strain_rate_per_s:.0f} 1/s")
    shown = (kept.time_s >= kept.first_passage_s[0]) & (kept.time_s <= kept.first_passage_s[1])
    bottom.plot(t_us[shown], kept.stress_MPa[shown], color="black",
                label=f"first passage: peak {kept.peak_stress_MPa:.1f} MPa, "
                      f"{kept.strain_rate_per_s:.0f} 1/s (true {truth.peak_stress_MPa:.0f} "
                      "MPa, 50 1/s)")
    for r, colour in ((everything, "0.5"), (kept, "tab:orange")):
        bottom.plot([r.time_to_peak_s * 1e6], [r.peak_stress_MPa], "o", color=colour)
    bottom.set_xlabel(r"time from incident-wave arrival at the specimen ($\mu$s)")
    bottom.set_ylabel("splitting tensile stress (MPa)")
    bottom.legend(fontsize="small", loc="lower left")
    bottom.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(HERE / "second_passage.png", dpi=110)
    plt.close(fig)


def dispersion():
    plt = _pyplot()
    spec = SyntheticSpec(pulse_duration_s=60e-6, time_to_peak_s=15e-6, post_peak_decay_s=6e-6,
                         incident_amplitude=1.2e-3, bar_poisson_ratio=0.29, dispersive_bars=1,
                         record_duration_s=900e-6)
    test, truth = make_synthetic_test(spec)
    raw = reduce_test(test)
    fixed = reduce_test(test, ReductionOptions(dispersion=True))
    fig, ax = plt.subplots(figsize=(7.0, 4.4))
    t_us = (fixed.time_s - fixed.incident_arrival_s) * 1e6
    shown = (t_us >= -5) & (t_us <= 60)
    ax.plot(t_us[shown], truth.stress_MPa(fixed.time_s[shown]), color="0.7", lw=4,
            label=f"true: peak {truth.peak_stress_MPa:.1f} MPa")
    ax.plot(t_us[shown], raw.stress_MPa[shown], color="tab:red", lw=1.2,
            label=f"1D shift only: peak {raw.peak_stress_MPa:.1f} MPa")
    ax.plot(t_us[shown], fixed.stress_MPa[shown], color="black", lw=1.2, ls="--",
            label=f"--dispersion: peak {fixed.peak_stress_MPa:.1f} MPa")
    ax.set_xlabel(r"time from incident-wave arrival at the specimen ($\mu$s)")
    ax.set_ylabel("splitting tensile stress (MPa)")
    ax.set_title("Dispersion correction: a 60 $\\mu$s pulse on 19 mm steel bars")
    ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(HERE / "dispersion.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    paper_figures()
    second_passage()
    dispersion()
