"""A summary row's pulse (simulate.SUMMARY_PULSE_S): the disc must split while the pulse still
rises, or the peak is the pulse's and not the disc's. At Table 2's lowest rate, 13.48 1/s,
with the G_c the quick study inverts there (1 067 J/m^2), the 200 us half-sine splits the disc
on its rising half; the 100 us half-sine diagnose used before, tuned to the same rate, peaks
first, and the disc splits on its falling half at a much lower stress."""

import math
import sys

import pytest

from lmprun import ROOT

sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.simulate import (BASELINE_GC, BASELINE_MATERIAL, RESOLUTIONS,  # noqa: E402
                                SUMMARY_PULSE_S, default_tmax, run_once)

RATE = 13.48
GC = 1067.0
# pulses that bring each half-sine to about 13.5 1/s with this G_c (the quick study's
# inversion run and a surrogate run of the make run of 2026-12-24)
AMPLITUDES = {SUMMARY_PULSE_S: 92.02e6, 100e-6: 56.68e6}


def run(duration, tmp_path):
    effects = {"rate_gc_linear": (GC - BASELINE_GC) / RATE}   # G_c = GC at the deck's rate
    result = run_once(AMPLITUDES[duration], RESOLUTIONS["quick"], RATE,
                      tmp_path / f"{duration * 1e6:g}us", 1, duration,
                      default_tmax(duration, RATE), BASELINE_MATERIAL, True, effects)
    return result.summary


def test_the_summary_pulse_splits_the_disc_while_it_rises(tmp_path):
    long = run(SUMMARY_PULSE_S, tmp_path)
    short = run(100e-6, tmp_path)
    print(f"200 us: rate {long['strain_rate_per_s']:.2f} 1/s, peak "
          f"{long['peak_stress_MPa']:.1f} MPa at {long['time_to_peak_s'] * 1e6:.1f} us; 100 us: "
          f"rate {short['strain_rate_per_s']:.2f}, peak {short['peak_stress_MPa']:.1f} at "
          f"{short['time_to_peak_s'] * 1e6:.1f} us")
    for summary in (long, short):               # both at the row's rate
        assert summary["strain_rate_per_s"] == pytest.approx(RATE, rel=0.06)
    assert long["time_to_peak_s"] < 0.5 * SUMMARY_PULSE_S        # on the rising half
    assert short["time_to_peak_s"] > 0.5 * 100e-6                # after the pulse's peak
    assert short["peak_stress_MPa"] < 0.85 * long["peak_stress_MPa"]
    assert math.isfinite(long["peak_stress_MPa"])
