"""Wave speed, pulse-foot detection, incident/reflected separation and time shifting."""

import math
import warnings

import numpy as np
import pytest

from peri_shpb.errors import ReductionError
from peri_shpb.synthetic import SyntheticSpec, SyntheticTruth, make_synthetic_test
from peri_shpb.waves import (bar_area, bar_wave_speed, detect_pulse_foot, early_baseline,
                             record_baseline, separate_incident_reflected, shift_wave)

C0_STEEL = math.sqrt(190e9 / 7850.0)


def test_bar_constants():
    assert bar_wave_speed(190e9, 7850.0) == pytest.approx(4919.738, rel=1e-6)
    assert bar_area(0.019) == pytest.approx(2.835287e-4, rel=1e-6)


def _half_sine(time_s, start_s, duration_s, amplitude=-1.0):
    phase = (time_s - start_s) / duration_s
    return np.where((phase >= 0) & (phase <= 1), amplitude * np.sin(np.pi * phase), 0.0)


@pytest.mark.parametrize("delay_s", [+121.95e-6, -60.97e-6, +0.035e-6])
def test_shift_wave_matches_the_analytically_shifted_pulse(delay_s):
    time_s = np.arange(0.0, 600e-6, 0.1e-6)
    pulse = _half_sine(time_s, 150e-6, 100e-6)
    shifted = shift_wave(time_s, pulse, delay_s, time_s)
    expected = _half_sine(time_s, 150e-6 + delay_s, 100e-6)
    valid = ~np.isnan(shifted)
    # A negative delay needs samples after the record for the last |delay| of the grid.
    assert valid.sum() == time_s.size - (np.sum(time_s > time_s[-1] + delay_s) if delay_s < 0
                                         else 0)
    np.testing.assert_allclose(shifted[valid], expected[valid], atol=2e-4)
    # The peak moved by exactly the delay (to well within one sample).
    assert time_s[np.argmin(shifted[valid])] == pytest.approx(200e-6 + delay_s, abs=0.06e-6)


def test_shift_wave_is_zero_before_the_record():
    time_s = np.arange(0.0, 100e-6, 1e-6)
    shifted = shift_wave(time_s, np.ones_like(time_s), 30e-6, time_s)
    assert np.all(shifted[time_s < 30e-6] == 0.0) and np.all(shifted[time_s >= 30e-6] == 1.0)


@pytest.mark.parametrize("distance_m", [0.45, 0.6, 1.0])
def test_separation_and_shift_recover_the_face_waves(distance_m):
    """Gauge signal built as eps_i_face(t + a/c0) + eps_r_face(t - a/c0); after
    separating and shifting back, both face waves must come out (analytic check)."""
    spec = SyntheticSpec(incident_gauge_distance_m=distance_m)
    test, truth = make_synthetic_test(spec)
    time_s = test.time_s
    delay = distance_m / spec.wave_speed_m_s
    separation = separate_incident_reflected(time_s, test.incident_bar_strain, distance_m,
                                             spec.wave_speed_m_s)
    grid = time_s[time_s <= time_s[-1] - delay]
    incident_face = shift_wave(time_s, separation.incident, +delay, grid)
    reflected_face = shift_wave(time_s, separation.reflected, -delay, grid)
    tolerance = 1e-3 * spec.incident_amplitude
    np.testing.assert_allclose(incident_face, truth.incident_face(grid), atol=tolerance)
    np.testing.assert_allclose(reflected_face, truth.reflected_face(grid), atol=tolerance)
    # The reflected window starts in the quiet gap between the pulse end and foot + 2a/c0.
    pulse_end = spec.incident_gauge_arrival_s + spec.pulse_duration_s
    assert pulse_end < separation.split_time_s < spec.incident_gauge_arrival_s + 2 * delay
    assert separation.pulse_duration_s == pytest.approx(spec.pulse_duration_s, rel=0.02)


def test_foot_is_back_extrapolated_from_the_threshold_crossing():
    spec = SyntheticSpec()
    test, _ = make_synthetic_test(spec)
    foot = detect_pulse_foot(test.time_s, test.incident_bar_strain, 100e-6)
    threshold_crossing = test.time_s[foot.threshold_index]
    # A 2% crossing of a 150 us half sine is ~1 us late; the extrapolated foot is not.
    assert threshold_crossing - spec.incident_gauge_arrival_s > 0.5e-6
    assert foot.foot_time_s == pytest.approx(spec.incident_gauge_arrival_s, abs=0.05e-6)
    assert foot.polarity == -1.0


@pytest.mark.parametrize("seed", range(5))
def test_foot_detection_is_robust_to_noise_and_isolated_spikes(seed):
    spec = SyntheticSpec(noise_std=5e-6, seed=seed)  # 0.5% of the incident amplitude
    test, _ = make_synthetic_test(spec)
    signal = test.incident_bar_strain.copy()
    # A spike of 10% of the pulse before it arrives must not trigger the detection.
    signal[np.searchsorted(test.time_s, 5e-6)] = -1e-4
    foot = detect_pulse_foot(test.time_s, signal, 100e-6)
    assert foot.foot_time_s == pytest.approx(spec.incident_gauge_arrival_s, abs=0.5e-6)


def test_overlapping_incident_and_reflected_waves_are_refused():
    # 2a/c0 = 122 us < 150 us pulse: the reflection arrives while the pulse is still there.
    test, _ = make_synthetic_test(SyntheticSpec(incident_gauge_distance_m=0.3))
    with pytest.raises(ReductionError, match="overlap.*further from the specimen"):
        separate_incident_reflected(test.time_s, test.incident_bar_strain, 0.3, C0_STEEL)


def test_records_too_short_at_either_end_are_refused():
    test, _ = make_synthetic_test(SyntheticSpec())
    late_start = test.time_s > 60e-6
    with pytest.raises(ReductionError, match="starts after the incident pulse"):
        separate_incident_reflected(test.time_s[late_start], test.incident_bar_strain[late_start],
                                    0.6, C0_STEEL)
    early_end = test.time_s < 200e-6
    with pytest.raises(ReductionError, match="ends .* before the reflected wave"):
        separate_incident_reflected(test.time_s[early_end], test.incident_bar_strain[early_end],
                                    0.6, C0_STEEL)
    with pytest.raises(ReductionError, match="distance_m is 0"):
        separate_incident_reflected(test.time_s, test.incident_bar_strain, 0.0, C0_STEEL)


def test_tensile_incident_pulse_gives_a_warning():
    test, _ = make_synthetic_test(SyntheticSpec())
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        separate_incident_reflected(test.time_s, -test.incident_bar_strain, 0.6, C0_STEEL)
    assert any("tensile" in str(w.message) for w in caught)


def test_early_baseline_sees_an_offset_larger_than_the_threshold():
    test, _ = make_synthetic_test(SyntheticSpec(gauge_offsets=(-5e-5, 0.0, 0.0)))
    assert early_baseline(test.time_s, test.incident_bar_strain) == pytest.approx(-5e-5)


def test_record_baseline_is_the_pre_trigger_median():
    time_s = np.arange(100) * 1e-6
    signal = np.full(100, 3e-5)
    signal[60:] = -1e-3  # the pulse
    assert record_baseline(signal, time_s, 62e-6) == pytest.approx(3e-5)
    assert record_baseline(signal, time_s, 10e-6) == 0.0  # too few quiet samples to trust


def test_truth_peak_is_the_chosen_one_without_delay():
    truth = SyntheticTruth(SyntheticSpec(peak_stress_MPa=321.0, time_to_peak_s=33e-6))
    assert truth.peak_stress_MPa == pytest.approx(321.0, rel=1e-9)
    assert truth.time_to_peak_s == pytest.approx(33e-6, rel=1e-6)


def test_curved_foot_of_a_bent_edge():
    """The reflected wave of a 230 MPa synthetic test bends up from its foot (the incident
    wave minus a rising force): a line through 2-20% of its peak puts the foot 0.7 us late,
    the cubic of the measured alignment 0.02 us; a straight-ish edge gives a slope ratio
    near 1, an edge that starts flat a small one."""
    spec = SyntheticSpec(peak_stress_MPa=230.0)
    test, _ = make_synthetic_test(spec)
    separation = separate_incident_reflected(test.time_s, test.incident_bar_strain, 0.6, C0_STEEL)
    true_foot = spec.incident_gauge_arrival_s + 2 * 0.6 / C0_STEEL
    line = detect_pulse_foot(test.time_s, separation.reflected, 150e-6)
    cubic = detect_pulse_foot(test.time_s, separation.reflected, 150e-6, curved=True)
    assert line.foot_time_s - true_foot > 0.5e-6
    assert cubic.foot_time_s == pytest.approx(true_foot, abs=50e-9)
    assert cubic.foot_slope_ratio > 0.8
    t = np.arange(2000) * 0.1e-6
    flat = np.where(t > 50e-6, ((t - 50e-6) / 50e-6) ** 3, 0.0)     # starts with zero slope
    assert detect_pulse_foot(t, flat, 100e-6, curved=True).foot_slope_ratio < 0.2
