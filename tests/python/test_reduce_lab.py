"""Lab records: every case built from a synthetic record with a known answer (the second
passage, a misplaced gauge, a wave speed 1% off, a dispersed pulse, volts, unequal bars,
noise and its filter) and the loading-branch measures of summary.json."""

import dataclasses
import math

import numpy as np
import pytest

from peri_shpb.data import BridgeSettings, bridge_strain, bridge_volts, load_test, write_test
from peri_shpb.errors import ReductionError
from peri_shpb.reduce import ReductionOptions, reduce_test, summary_dict
from peri_shpb.synthetic import SyntheticSpec, make_synthetic_test
from peri_shpb.waves import lowpass

C0 = math.sqrt(190e9 / 7850.0)


def _relative_to_peak(measured, expected):
    return np.max(np.abs(measured - expected)) / np.max(np.abs(expected))


def _with_setup(test, **changes):
    """The same record with test.json edited (a lab's wrong entry)."""
    return dataclasses.replace(test, setup=dataclasses.replace(test.setup, **changes))


# --------------------------------------------------------------------------- second passage


@pytest.mark.parametrize("peak, fraction", [(230.0, 0.70), (150.0, 0.66)])
def test_second_passage_is_not_read_as_the_reflection(peak, fraction):
    """1.2 m bars: the wave passes the incident gauge again 2L/c0 = 488 us later. Searched
    over the whole record (main before this change) these records read 240.1 MPa at
    150 1/s and 226.3 MPa at 150 1/s; within the first passage, the true 50 1/s tests."""
    spec = SyntheticSpec(peak_stress_MPa=peak, second_passage_fraction=fraction)
    test, truth = make_synthetic_test(spec)
    r = reduce_test(test)
    assert r.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=1e-3)
    assert r.strain_rate_per_s == pytest.approx(50.0, rel=5e-3)
    assert r.time_to_peak_s == pytest.approx(truth.time_to_peak_s, abs=0.1e-6)
    # the first passage: from the arrival, one pulse duration (+5%) long, ending before the
    # second pass reaches the specimen face (2L/c0 - 2a/c0 = 244 us after the arrival)
    assert r.first_passage_s[0] == pytest.approx(spec.face_arrival_s, abs=0.1e-6)
    assert r.first_passage_s[1] - r.first_passage_s[0] == pytest.approx(
        1.05 * spec.pulse_duration_s, rel=0.02)
    second_pass = spec.face_arrival_s + 2 * (1.2 - 0.6) / C0
    assert r.first_passage_s[1] < second_pass
    assert np.all(r.reflected_strain[r.time_s > r.first_passage_s[1]] == 0.0)
    # negative control: a window long enough to let the second pass in reads it
    trapped = reduce_test(test, ReductionOptions(passage_margin=2.0))
    assert trapped.peak_stress_MPa > 1.04 * truth.peak_stress_MPa
    assert trapped.strain_rate_per_s == pytest.approx(150.0, rel=5e-3)


# --------------------------------------------------------------------------- alignment

# A specimen soft against the bars at first (230 MPa): its reflected wave rises from its foot.
SOFT = dict(peak_stress_MPa=230.0)


def test_misplaced_incident_gauge_is_corrected_by_the_measured_alignment():
    """The gauge sits 5 mm further than test.json says: the nominal shift moves eps_i and
    eps_r 1.02 us the wrong way each, the measured one finds the true travel time."""
    test, truth = make_synthetic_test(SyntheticSpec(incident_gauge_distance_m=0.605, **SOFT))
    wrong = _with_setup(test, incident_gauge_distance_m=0.600)
    nominal = reduce_test(wrong)
    assert abs(nominal.peak_stress_MPa / truth.peak_stress_MPa - 1) > 0.03     # +4.2%
    assert abs(nominal.equilibrium_ratio_at_peak - 1) > 0.05                    # 1.084
    measured = reduce_test(wrong, ReductionOptions(alignment="measured"))
    assert measured.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=2e-3)
    assert measured.equilibrium_ratio_at_peak == pytest.approx(1.0, abs=5e-3)
    travel = measured.alignment["incident_bar"]
    assert travel.travel_time_s == pytest.approx(0.605 / C0, abs=50e-9)
    # with a from test.json, the gauge error shows as a wave speed 0.6/0.605 of c0
    assert travel.wave_speed_m_s == pytest.approx(C0 * 0.600 / 0.605, rel=3e-4)
    assert summary_dict(measured)["alignment"]["method"] == "measured"


def test_misplaced_transmitted_gauge_shows_in_the_fitted_lag_and_is_corrected():
    test, truth = make_synthetic_test(SyntheticSpec(transmitted_gauge_distance_m=0.305, **SOFT))
    wrong = _with_setup(test, transmitted_gauge_distance_m=0.300)
    nominal = reduce_test(wrong)
    # P2 comes 5 mm / c0 = 1.016 us late: the least-squares lag of P2 behind P1 sees it
    assert nominal.transmitted_lag_s == pytest.approx(0.005 / C0, abs=20e-9)
    measured = reduce_test(wrong, ReductionOptions(alignment="measured"))
    assert abs(measured.transmitted_lag_s) < 50e-9
    assert measured.alignment["transmitted_bar"].travel_time_s == pytest.approx(0.305 / C0,
                                                                               abs=50e-9)
    assert measured.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=2e-3)


def test_wave_speed_one_percent_off_is_measured():
    """test.json's density is 2% high (c0 1% low), its modulus right: the nominal shifts are
    1.2 us off (peak -5.2%), the measured wave speeds are the true c0 of both bars."""
    test, truth = make_synthetic_test(SyntheticSpec(**SOFT))
    wrong = _with_setup(test, bar_density_kg_m3=7850.0 * 1.01 ** 2)
    nominal = reduce_test(wrong)
    assert nominal.alignment["incident_bar"].nominal_wave_speed_m_s == pytest.approx(C0 / 1.01)
    assert abs(nominal.peak_stress_MPa / truth.peak_stress_MPa - 1) > 0.04
    measured = reduce_test(wrong, ReductionOptions(alignment="measured"))
    for bar in ("incident_bar", "transmitted_bar"):
        assert measured.alignment[bar].wave_speed_m_s == pytest.approx(C0, rel=5e-4)
    assert measured.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=2e-3)
    assert measured.equilibrium_ratio_at_peak == pytest.approx(1.0, abs=5e-3)


def test_measured_alignment_on_a_noisy_filtered_record():
    """0.3% gauge noise, 1 MHz low-pass: the travel time is measured to 0.25 us (the nominal
    error it corrects is 1.0 us)."""
    spec = SyntheticSpec(incident_gauge_distance_m=0.605, noise_std=3e-6, seed=5, **SOFT)
    test, truth = make_synthetic_test(spec)
    wrong = _with_setup(test, incident_gauge_distance_m=0.600)
    r = reduce_test(wrong, ReductionOptions(alignment="measured", lowpass_Hz=1e6))
    assert r.alignment["incident_bar"].travel_time_s == pytest.approx(0.605 / C0, abs=0.25e-6)
    assert r.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=1e-2)


@pytest.mark.parametrize("peak, message", [(310.0, "starts flat"), (400.0, "no clear foot")])
def test_measured_alignment_refuses_a_reflected_wave_without_a_clear_foot(peak, message):
    """A specimen stiff against the bars reflects little at first (310 MPa) or even a wave of
    the incident's sign (400 MPa, the study's defaults): no foot to measure, an error that
    says so rather than a travel time 0.6 us (310 MPa) or 12 us (400 MPa) off."""
    test, _ = make_synthetic_test(SyntheticSpec(peak_stress_MPa=peak))
    with pytest.raises(ReductionError, match=message):
        reduce_test(test, ReductionOptions(alignment="measured"))
    assert reduce_test(test).peak_stress_MPa == pytest.approx(peak, rel=1e-3)   # nominal works


def test_transmitted_load_is_immune_to_the_incident_gauge_distance():
    """P2 alone does not use the incident gauge: --load transmitted reads the true peak of a
    balanced test where the mean of P1 and P2 is 2.4% off (the study's defaults)."""
    test, truth = make_synthetic_test(SyntheticSpec(incident_gauge_distance_m=0.605))
    wrong = _with_setup(test, incident_gauge_distance_m=0.600)
    assert abs(reduce_test(wrong).peak_stress_MPa / truth.peak_stress_MPa - 1) > 0.02
    p2_only = reduce_test(wrong, ReductionOptions(load="transmitted"))
    assert p2_only.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=1e-3)
    np.testing.assert_allclose(p2_only.load_N, p2_only.P2_N)
    p1_only = reduce_test(test, ReductionOptions(load="incident"))
    np.testing.assert_allclose(p1_only.load_N, p1_only.P1_N)


# --------------------------------------------------------------------------- dispersion

DISPERSIVE = dict(pulse_duration_s=60e-6, time_to_peak_s=15e-6, post_peak_decay_s=6e-6,
                  incident_amplitude=1.2e-3, bar_poisson_ratio=0.29, dispersive_bars=1,
                  record_duration_s=900e-6)


def test_dispersed_pulse_is_corrected():
    """A 60 us pulse on 19 mm bars, dispersed over 0.6 m and 0.3 m: uncorrected, the peak is
    4.4% low and 1.4 us early; corrected (Pochhammer-Chree, the same module as the deck
    tests'), the closed-form P1, P2 and stress come back."""
    test, truth = make_synthetic_test(SyntheticSpec(**DISPERSIVE))
    raw = reduce_test(test)
    fixed = reduce_test(test, ReductionOptions(dispersion=True))
    inside = (fixed.time_s >= fixed.first_passage_s[0]) & (fixed.time_s <= fixed.first_passage_s[1])
    t = fixed.time_s[inside]
    assert raw.peak_stress_MPa < 0.97 * truth.peak_stress_MPa
    assert abs(raw.time_to_peak_s - truth.time_to_peak_s) > 1e-6
    assert _relative_to_peak(raw.stress_MPa[inside], truth.stress_MPa(t)) > 0.05
    assert fixed.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=5e-4)
    assert fixed.time_to_peak_s == pytest.approx(truth.time_to_peak_s, abs=0.1e-6)
    assert _relative_to_peak(fixed.stress_MPa[inside], truth.stress_MPa(t)) < 2e-3
    assert _relative_to_peak(fixed.P1_N[inside], truth.p1(t)) < 2e-3
    assert _relative_to_peak(fixed.P2_N[inside], truth.p2(t)) < 2e-3
    assert any("dispersion" in note for note in fixed.notes)


def test_dispersion_needs_poisson_and_uniform_sampling():
    test, _ = make_synthetic_test(SyntheticSpec())
    with pytest.raises(ReductionError, match="'bar_poisson_ratio'"):
        reduce_test(test, ReductionOptions(dispersion=True))
    with_nu = _with_setup(test, bar_poisson_ratio=0.29)
    jitter = with_nu.time_s + np.where(np.arange(with_nu.time_s.size) % 2, 0.03e-6, 0.0)
    with pytest.raises(ReductionError, match="uniformly sampled"):
        reduce_test(dataclasses.replace(with_nu, time_s=jitter), ReductionOptions(dispersion=True))


# --------------------------------------------------------------------------- low-pass


def test_lowpass_is_zero_phase_with_half_gain_at_the_cutoff():
    dt = 0.1e-6
    t = np.arange(20000) * dt
    cutoff = 2e5
    middle = slice(5000, 15000)        # away from the record's ends
    for frequency, gain in ((cutoff / 10, 1.0), (cutoff, 0.5), (4 * cutoff, 1 / (1 + 4 ** 8))):
        wave = np.sin(2 * np.pi * frequency * t)
        out = lowpass(t, wave, cutoff, order=4)
        fitted = np.linalg.lstsq(wave[middle, None], out[middle], rcond=None)[0][0]
        assert fitted == pytest.approx(gain, rel=1e-2, abs=1e-5)
    pulse = np.exp(-0.5 * ((t - 1e-3) / 20e-6) ** 2)
    assert t[np.argmax(lowpass(t, pulse, cutoff))] == pytest.approx(1e-3, abs=dt)   # no delay
    with pytest.raises(ReductionError, match="Nyquist frequency 5e\\+06 Hz"):
        lowpass(t, pulse, 6e6)


def test_lowpass_removes_the_noise_bias_of_the_peak():
    """As the box-car of --smooth (test_reduce.py), in a lab's terms: a 300 kHz cutoff."""
    noisy, truth = make_synthetic_test(SyntheticSpec(noise_std=2e-5, sample_interval_s=2e-8,
                                                     seed=4))
    clean, _ = make_synthetic_test(SyntheticSpec(sample_interval_s=2e-8))
    raw = reduce_test(noisy).peak_stress_MPa
    filtered = reduce_test(noisy, ReductionOptions(lowpass_Hz=3e5)).peak_stress_MPa
    assert raw > 1.05 * truth.peak_stress_MPa
    assert abs(filtered / truth.peak_stress_MPa - 1) < 0.25 * abs(raw / truth.peak_stress_MPa - 1)
    assert reduce_test(clean, ReductionOptions(lowpass_Hz=3e5)).peak_stress_MPa == \
        pytest.approx(truth.peak_stress_MPa, rel=1e-3)
    with pytest.raises(ValueError, match="lowpass_Hz .* Hz"):
        ReductionOptions(lowpass_Hz=-5.0)


# --------------------------------------------------------------------------- volts


def test_bridge_conversion_known_values():
    """V_r = 0.5 V / (10 V x 100) = 5e-4 with a gauge factor of 2: quarter bridge
    eps = 4 V_r / (GF (1 - 2 V_r)), half 2 V_r / (GF (1 - V_r)), full with Poisson arms
    2 V_r / (GF ((1 + nu) - V_r (1 - nu)))."""
    common = dict(gauge_factor=2.0, excitation_V=10.0, gain=100.0)
    expected = {"quarter": 1.001001001e-3, "half": 5.002501251e-4, "full": 3.847189628e-4}
    for bridge, strain in expected.items():
        settings = BridgeSettings(bridge=bridge, poisson_ratio=0.3, **common)
        assert bridge_strain(0.5, settings) == pytest.approx(strain, rel=1e-9)
        assert bridge_volts(strain, settings) == pytest.approx(0.5, rel=1e-9)
    inverted = BridgeSettings(bridge="quarter", gauge_factor=2.0, excitation_V=10.0, gain=-100.0)
    assert bridge_strain(-0.5, inverted) == pytest.approx(expected["quarter"], rel=1e-9)


def test_volts_record_is_converted_and_reduced(tmp_path):
    test, truth = make_synthetic_test(SyntheticSpec(nominal_strain_rate_per_s=50.0))
    bar = BridgeSettings(gauge_factor=2.1, bridge="half", excitation_V=10.0, gain=200.0)
    disc = BridgeSettings(gauge_factor=2.0, bridge="quarter", excitation_V=5.0, gain=500.0)
    lab = _with_setup(test, bridges=(bar, bar, disc))
    write_test(tmp_path, lab)
    header = (tmp_path / "gauges.csv").read_text().splitlines()[0]
    assert header == "time_s,incident_bar_V,transmitted_bar_V,specimen_V"
    volts = np.loadtxt(tmp_path / "gauges.csv", delimiter=",", skiprows=1)
    # half bridge: V = x/(2 + x) x 10 V x 200 with x = 2.1 eps; quarter: x/(4 + 2x) x 5 V x 500
    x = 2.1 * test.incident_bar_strain
    np.testing.assert_allclose(volts[:, 1], x / (2 + x) * 2000, rtol=1e-9, atol=1e-12)
    x = 2.0 * test.specimen_strain
    np.testing.assert_allclose(volts[:, 3], x / (4 + 2 * x) * 2500, rtol=1e-9, atol=1e-12)
    assert np.min(volts[:, 1]) == pytest.approx(-2.1e-3 / (2 - 2.1e-3) * 2000, rel=1e-6)
    loaded = load_test(tmp_path)
    assert loaded.signal_units == ("V", "V", "V")
    for name in ("incident_bar_strain", "transmitted_bar_strain", "specimen_strain"):
        np.testing.assert_allclose(getattr(loaded, name), getattr(test, name), rtol=1e-9,
                                   atol=1e-15)
    r = reduce_test(loaded)
    assert r.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=1e-3)
    assert r.strain_rate_per_s == pytest.approx(50.0, rel=5e-3)
    assert "converted from volts" in r.notes[0]


# --------------------------------------------------------------------------- unequal bars


def test_unequal_bars():
    """An aluminium transmitted bar of 16 mm (a softer bar for a weak disc): its own E, A and
    c0 give P2; taken for a second steel bar, the same record reads 2.4 times the stress."""
    spec = SyntheticSpec(transmitted_bar_youngs_modulus_Pa=70e9,
                         transmitted_bar_density_kg_m3=2700.0, transmitted_bar_diameter_m=0.016)
    test, truth = make_synthetic_test(spec)
    assert test.setup.transmitted_bar.wave_speed_m_s == pytest.approx(math.sqrt(70e9 / 2700))
    r = reduce_test(test)
    assert _relative_to_peak(r.P2_N, truth.p2(r.time_s)) < 1e-3
    assert r.peak_stress_MPa == pytest.approx(truth.peak_stress_MPa, rel=1e-3)
    assert r.equilibrium_ratio_at_peak == pytest.approx(1.0, abs=1e-3)
    assert r.alignment["transmitted_bar"].travel_time_s == pytest.approx(
        0.3 / math.sqrt(70e9 / 2700))
    one_bar = _with_setup(test, transmitted_bar_youngs_modulus_Pa=None,
                          transmitted_bar_density_kg_m3=None, transmitted_bar_diameter_m=None)
    assert reduce_test(one_bar).peak_stress_MPa > 2.0 * truth.peak_stress_MPa


# --------------------------------------------------------------------------- summary measures


def test_loading_branch_measures_have_their_known_values():
    spec = SyntheticSpec(force_imbalance=0.1)
    test, truth = make_synthetic_test(spec)
    r = reduce_test(test)
    # force imbalance: P1 - P2 = 2 f F and (P1 + P2)/2 = F, so the RMS ratio is 2 f
    assert r.force_imbalance_rms == pytest.approx(0.2, rel=1e-3)
    # loading rate: the least-squares slope of the true stress over the same branch
    branch = (r.time_s >= r.loading_branch_s[0]) & (r.time_s <= r.loading_branch_s[1])
    t = r.time_s[branch]
    expected = np.polyfit(t, truth.stress_MPa(t), 1)[0] * 1e-6
    assert r.loading_rate_MPa_per_us == pytest.approx(expected, rel=1e-3)
    assert 8.0 < r.loading_rate_MPa_per_us < 16.0    # 400 MPa in 40 us, a quarter sine
    # the lag of P2 behind P1, fitted with its scale: the imposed delay
    delayed, _ = make_synthetic_test(SyntheticSpec(transmitted_delay_s=2e-6))
    assert reduce_test(delayed).transmitted_lag_s == pytest.approx(2e-6, abs=20e-9)
    summary = summary_dict(r)
    for key in ("loading_rate_MPa_per_us", "strain_rate_stderr_per_s", "force_imbalance_rms",
                "transmitted_lag_s", "first_passage_s", "options", "version"):
        assert key in summary
    assert summary["options"]["load"] == "mean" and summary["version"]["reduction"]


def test_strain_rate_standard_error_is_the_regression_error():
    """White noise sigma on the specimen gauge: the slope's standard error is
    sigma / sqrt(sum (t - mean t)^2) over the window; a clean record has ~0."""
    sigma = 2e-6
    test, truth = make_synthetic_test(SyntheticSpec())
    rng = np.random.default_rng(11)
    noisy = dataclasses.replace(test, specimen_strain=test.specimen_strain
                                + rng.normal(0.0, sigma, test.time_s.size))
    r = reduce_test(noisy)
    window = (r.time_s >= r.strain_rate_window_s[0]) & (r.time_s <= r.strain_rate_window_s[1])
    t = r.time_s[window]
    expected = sigma / np.sqrt(np.sum((t - t.mean()) ** 2))
    assert r.strain_rate_stderr_per_s == pytest.approx(expected, rel=0.15)
    assert abs(r.strain_rate_per_s - 50.0) < 4 * expected
    assert reduce_test(test).strain_rate_stderr_per_s < 1e-6 * expected
