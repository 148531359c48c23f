"""Eqs. 2.1-2.3 reduction against analytic synthetic tests with known answers."""

import dataclasses
import json
import math

import numpy as np
import pytest

from peri_shpb.data import load_test, load_test_set, write_summary
from peri_shpb.errors import ReductionError
from peri_shpb.reduce import (REDUCED_COLUMNS, ReductionOptions, equilibrium_ratio,
                              interface_forces, reduce_test, refine_peak, splitting_stress_MPa,
                              summarise_test_set, summary_dict, write_reduction)
from peri_shpb.synthetic import SyntheticSpec, make_synthetic_test


def _relative_to_peak(measured, expected):
    return np.max(np.abs(measured - expected)) / np.max(np.abs(expected))


# Gauge distances (incident, transmitted) and responses spanning the study's range.
CASES = {
    "study defaults": {},
    "near gauges": dict(incident_gauge_distance_m=0.45, transmitted_gauge_distance_m=0.1),
    "far gauges": dict(incident_gauge_distance_m=1.0, transmitted_gauge_distance_m=0.9),
    "slow, weak": dict(strain_rate_per_s=13.48, peak_stress_MPa=230.85, time_to_peak_s=60e-6,
                       pulse_duration_s=180e-6, incident_gauge_distance_m=0.7),
    "fast, strong": dict(strain_rate_per_s=53.61, peak_stress_MPa=498.14, time_to_peak_s=25e-6,
                         incident_amplitude=1.4e-3),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_reduce_recovers_the_analytic_answers(case):
    test, truth = make_synthetic_test(SyntheticSpec(**CASES[case]))
    r = reduce_test(test)
    t = r.time_s
    assert _relative_to_peak(r.P1_N, truth.p1(t)) < 1e-3
    assert _relative_to_peak(r.P2_N, truth.p2(t)) < 1e-3
    assert _relative_to_peak(r.stress_MPa, truth.stress_MPa(t)) < 1e-3
    assert r.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=1e-3)
    assert r.strain_rate_per_s == pytest.approx(truth.strain_rate_per_s, rel=5e-3)
    assert r.time_to_peak_s == pytest.approx(truth.time_to_peak_s,
                                             abs=truth.spec.sample_interval_s)
    assert r.incident_arrival_s == pytest.approx(truth.spec.face_arrival_s,
                                                 abs=truth.spec.sample_interval_s)
    assert r.equilibrium_ratio_at_peak == pytest.approx(1.0, abs=1e-3)
    np.testing.assert_array_equal(r.specimen_strain, test.specimen_strain[: t.size])


@pytest.mark.parametrize("distances", [(0.45, 0.1), (0.8, 0.6), (1.0, 0.05)])
def test_waves_are_shifted_to_the_interfaces(distances):
    incident_m, transmitted_m = distances
    test, truth = make_synthetic_test(SyntheticSpec(incident_gauge_distance_m=incident_m,
                                                    transmitted_gauge_distance_m=transmitted_m))
    r = reduce_test(test)
    t = r.time_s
    for measured, expected in [(r.incident_strain, truth.incident_face(t)),
                               (r.reflected_strain, truth.reflected_face(t)),
                               (r.transmitted_strain, truth.transmitted_face(t))]:
        assert np.max(np.abs(measured - expected)) < 1e-3 * truth.spec.incident_amplitude
    # The grid ends where the furthest gauge stops seeing the faces.
    longest = max(incident_m, transmitted_m) / truth.spec.wave_speed_m_s
    assert t[-1] <= test.time_s[-1] - longest < t[-1] + truth.spec.sample_interval_s


def test_wrong_gauge_distance_is_detected_by_these_checks():
    """Negative control: the tolerances above are tight enough to see a 5 cm mistake."""
    test, truth = make_synthetic_test(SyntheticSpec())
    wrong = dataclasses.replace(test, setup=dataclasses.replace(
        test.setup, incident_gauge_distance_m=0.55, transmitted_gauge_distance_m=0.25))
    r = reduce_test(wrong)
    assert _relative_to_peak(r.P1_N, truth.p1(r.time_s)) > 1e-2
    assert _relative_to_peak(r.P2_N, truth.p2(r.time_s)) > 1e-2


def test_equilibrium_ratio_follows_an_imposed_imbalance_and_guards_small_P2():
    test, truth = make_synthetic_test(SyntheticSpec(force_imbalance=0.1))
    r = reduce_test(test)
    assert r.equilibrium_ratio_at_peak == pytest.approx(1.1 / 0.9, rel=2e-3)
    usable = np.abs(r.P2_N) >= 0.05 * np.max(np.abs(r.P2_N))
    assert np.all(np.isnan(r.equilibrium_ratio[~usable]))
    np.testing.assert_allclose(r.equilibrium_ratio[usable], 1.1 / 0.9, rtol=2e-2)
    assert r.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=1e-3)


def test_delayed_transmitted_force():
    test, truth = make_synthetic_test(SyntheticSpec(transmitted_delay_s=4e-6))
    r = reduce_test(test)
    assert _relative_to_peak(r.P2_N, truth.p2(r.time_s)) < 1e-3
    assert r.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=1e-3)
    assert r.peak_stress_MPa < 400.0  # the delay lowers the mean of P1 and P2
    assert r.time_to_peak_s == pytest.approx(truth.time_to_peak_s, abs=0.1e-6)
    assert r.equilibrium_ratio_at_peak > 1.0  # P1 leads P2


def test_strain_rate_windows():
    spec = SyntheticSpec(post_peak_strain_rate_factor=3.0)
    test, truth = make_synthetic_test(spec)
    default = reduce_test(test, ReductionOptions(window_basis="strain"))
    t0, t1 = default.strain_rate_window_s
    arrival = spec.face_arrival_s
    assert t0 == pytest.approx(arrival + 0.1 * spec.time_to_peak_s, abs=0.2e-6)
    assert t1 == pytest.approx(arrival + 0.9 * spec.time_to_peak_s, abs=0.2e-6)
    narrow = reduce_test(test, ReductionOptions(window_lo=0.3, window_hi=0.6,
                                                window_basis="strain"))
    assert narrow.strain_rate_per_s == pytest.approx(spec.strain_rate_per_s, rel=1e-6)
    assert narrow.strain_rate_window_s[1] - narrow.strain_rate_window_s[0] < (t1 - t0) / 2
    # Up to the peak but never past it, even with window_hi = 1.
    full = reduce_test(test, ReductionOptions(window_lo=0.0, window_hi=1.0,
                                              window_basis="strain"))
    assert full.strain_rate_window_s[1] <= full.peak_time_s
    # An explicit window after the peak sees the faster crack-opening rate.
    after = (arrival + 60e-6, arrival + 80e-6)
    explicit = reduce_test(test, ReductionOptions(window_time_s=after))
    assert explicit.strain_rate_per_s == pytest.approx(3.0 * spec.strain_rate_per_s, rel=1e-6)
    assert explicit.strain_rate_window_s == pytest.approx(after, abs=0.1e-6)


def test_stress_window_is_the_loading_branch_and_ignores_a_crack_at_the_gauge():
    """Default basis: the samples before the peak whose stress is 10-90% of the peak. A crack
    that opens under the gauge just before the peak (a jump in its reading) leaves it alone,
    while the strain basis, defined by the strain at peak stress, is thrown off."""
    spec = SyntheticSpec()
    test, truth = make_synthetic_test(spec)
    r = reduce_test(test)
    t0, t1 = r.strain_rate_window_s
    s0, s1 = np.interp([t0, t1], r.time_s, r.stress_MPa)
    assert s0 == pytest.approx(0.1 * r.peak_stress_MPa, rel=0.05)
    assert s1 == pytest.approx(0.9 * r.peak_stress_MPa, rel=0.05)
    assert t1 < r.peak_time_s
    assert r.strain_rate_per_s == pytest.approx(truth.strain_rate_per_s, rel=1e-6)

    jump_at = r.peak_time_s - 0.5e-6
    cracked = test.specimen_strain + np.where(test.time_s > jump_at, 0.05, 0.0)
    broken = dataclasses.replace(test, specimen_strain=cracked)
    assert reduce_test(broken).strain_rate_per_s == pytest.approx(truth.strain_rate_per_s,
                                                                  rel=1e-6)
    try:
        off = reduce_test(broken, ReductionOptions(window_basis="strain")).strain_rate_per_s
        assert abs(off / truth.strain_rate_per_s - 1) > 0.1
    except ReductionError:
        pass    # or it finds no window at all


def test_noisy_offset_signals_are_still_reduced_well():
    # The incident offset is 4% of the pulse, of its sign: larger than the 2% threshold.
    spec = SyntheticSpec(noise_std=2e-6, gauge_offsets=(-4e-5, -1e-5, 3e-5), seed=3)
    test, truth = make_synthetic_test(spec)
    r = reduce_test(test)
    assert r.notes and "baseline" in r.notes[0]
    assert r.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=1e-2)
    assert r.strain_rate_per_s == pytest.approx(truth.strain_rate_per_s, rel=1e-2)
    assert r.time_to_peak_s == pytest.approx(truth.time_to_peak_s, abs=1e-6)
    assert _relative_to_peak(r.stress_MPa, truth.stress_MPa(r.time_s)) < 2e-2


def test_compressive_strains_give_positive_loads_and_eq_2_3():
    p1, p2 = interface_forces([-1e-4], [2e-5], [-5e-5], area_m2=2e-4, youngs_modulus_Pa=2e11)
    assert p1[0] == pytest.approx(3200.0) and p2[0] == pytest.approx(2000.0)
    assert splitting_stress_MPa(1000.0 * math.pi / 2, 0.01, 0.005)[()] == pytest.approx(20.0)


def test_equilibrium_ratio_guard():
    ratio = equilibrium_ratio(np.array([1.0, 2.0, 3.0]), np.array([0.04, 1.0, 0.0]))
    assert np.isnan(ratio[0]) and ratio[1] == 2.0 and np.isnan(ratio[2])


def test_peak_refinement_removes_sample_quantisation():
    time_s = np.arange(0.0, 10.0, 1.0)
    peak_time, peak_value = refine_peak(time_s, 5.0 - 0.3 * (time_s - 4.37) ** 2)
    assert peak_time == pytest.approx(4.37, abs=1e-12)
    assert peak_value == pytest.approx(5.0, abs=1e-12)
    # A maximum on the edge of the record is returned as sampled.
    assert refine_peak(time_s, time_s) == (9.0, 9.0)


def test_compressive_specimen_gauge_is_refused():
    test, _ = make_synthetic_test(SyntheticSpec())
    flipped = dataclasses.replace(test, specimen_strain=-test.specimen_strain)
    with pytest.raises(ReductionError, match="not tensile"):
        reduce_test(flipped)


def test_options_are_validated():
    with pytest.raises(ValueError, match="window_lo < window_hi"):
        ReductionOptions(window_lo=0.9, window_hi=0.1)


def test_written_files(make_test_dir):
    directory, truth = make_test_dir(nominal_strain_rate_per_s=50.0)
    r = reduce_test(load_test(directory))
    csv_path, json_path = write_reduction(r, directory)
    assert csv_path.read_text().splitlines()[0] == ",".join(REDUCED_COLUMNS)
    table = np.loadtxt(csv_path, delimiter=",", skiprows=1)
    np.testing.assert_allclose(table[:, 3], r.stress_MPa, rtol=1e-9, atol=1e-9)
    assert np.max(table[:, 3]) == pytest.approx(truth.peak_stress_MPa, rel=1e-3)
    summary = json.loads(json_path.read_text())
    assert list(summary)[:4] == ["strain_rate_per_s", "peak_stress_MPa", "time_to_peak_s",
                                 "equilibrium_ratio_at_peak"]
    assert summary["peak_stress_MPa"] == pytest.approx(truth.peak_stress_MPa, rel=1e-3)
    assert summary["nominal_strain_rate_per_s"] == 50.0


def test_summary_turns_nan_into_null():
    test, _ = make_synthetic_test(SyntheticSpec())
    r = reduce_test(test)
    r.equilibrium_ratio_at_peak = math.nan
    assert json.loads(json.dumps(summary_dict(r)))["equilibrium_ratio_at_peak"] is None


def test_summarise_test_set_combines_summary_rows_and_reduced_tests(make_test_dir, tmp_path):
    make_test_dir("set/slow", strain_rate_per_s=20.0, peak_stress_MPa=300.0)
    make_test_dir("set/fast", strain_rate_per_s=45.0, peak_stress_MPa=450.0)
    write_summary(tmp_path / "set" / "tests.csv", [13.48], [230.85])
    points = summarise_test_set(load_test_set(tmp_path / "set"))
    # tests.csv first, then the directories in name order (fast, slow).
    np.testing.assert_allclose(points.strain_rate_per_s, [13.48, 45.0, 20.0], rtol=5e-3)
    np.testing.assert_allclose(points.peak_stress_MPa, [230.85, 450.0, 300.0], rtol=1e-3)


def test_smoothing_removes_the_noise_bias_of_the_peak(make_test_dir):
    """White gauge noise biases the peak of the splitting stress upwards (the maximum of a
    noisy curve); a 1 us moving average, short against the 30 us rise, removes most of it
    and leaves a clean record unchanged to 0.1%."""

    noisy, truth = make_test_dir("noisy", noise_std=2e-5, sample_interval_s=2e-8, seed=4)
    clean, _ = make_test_dir("clean", sample_interval_s=2e-8)
    raw = reduce_test(load_test(noisy)).peak_stress_MPa
    smooth = reduce_test(load_test(noisy), ReductionOptions(smoothing_s=1e-6)).peak_stress_MPa
    expected = truth.to_json_dict()["peak_stress_MPa"]
    assert abs(smooth / expected - 1) < 0.25 * abs(raw / expected - 1)
    assert raw > expected
    clean_smooth = reduce_test(load_test(clean), ReductionOptions(smoothing_s=1e-6))
    assert clean_smooth.peak_stress_MPa == pytest.approx(expected, rel=1e-3)
    with pytest.raises(ValueError, match="smoothing_s"):
        ReductionOptions(smoothing_s=-1.0)


def test_a_record_without_a_transmitted_wave_has_no_equilibrium_ratio():
    """A run whose transmitted bar never moves (a pulse too weak to reach it in the record):
    P2 is zero throughout, and the ratio at the peak is NaN, not a division by zero."""
    test, _ = make_synthetic_test(SyntheticSpec())
    silent = dataclasses.replace(test, transmitted_bar_strain=np.zeros_like(
        test.transmitted_bar_strain))
    r = reduce_test(silent)
    assert math.isnan(r.equilibrium_ratio_at_peak)
    assert r.peak_stress_MPa > 0
