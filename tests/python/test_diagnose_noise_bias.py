"""diagnose's measured features on the footing of simulated ones: the bias the gauge noise
gives them (the peak of a noisy record reads high) is estimated from the noisy copies of
the bootstrap and taken off (diagnose.measure_waveform_test)."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "python"))
import peri_shpb.diagnose as D  # noqa: E402
from peri_shpb.features import FEATURES  # noqa: E402
from peri_shpb.synthetic import SyntheticSpec, make_synthetic_test  # noqa: E402

PEAK = FEATURES.index("peak_stress_MPa")
NOISE = 2e-5          # 2% of the incident amplitude


def features_of(test):
    reduction = D.reduce_smoothed(test)
    return D.feature_vector(reduction, 2.0 * reduction.time_to_peak_s + 5e-6)


def clean_peak():
    """The noiseless record and its peak: what every noisy one is compared with."""
    clean, _ = make_synthetic_test(SyntheticSpec(noise_std=0.0, seed=0))
    return clean, features_of(clean)[PEAK]


def noisy_measurement(seed: int, noise_bias: str = "bootstrap"):
    """A synthetic test at NOISE, and diagnose's measurement of it (the copies' seed is the
    test's)."""
    test, _ = make_synthetic_test(SyntheticSpec(noise_std=NOISE, seed=seed))
    return test, D.measure_waveform_test(test, seed=seed, noise_bias=noise_bias)


def test_the_bias_taken_off_is_the_copies_mean_shift():
    test, measured = noisy_measurement(1)
    raw = features_of(test)
    finite = np.isfinite(raw)
    assert np.allclose((measured.values + measured.noise_bias)[finite], raw[finite])
    assert measured.noise_bias[PEAK] > 0          # a noisy peak reads high


def test_taking_the_bias_off_brings_a_noisy_peak_closer_to_the_noiseless_one():
    _, truth = clean_peak()
    raw, corrected = [], []
    for seed in range(1, 9):
        _, measured = noisy_measurement(seed)
        corrected.append(measured.values[PEAK] - truth)
        raw.append(measured.values[PEAK] + measured.noise_bias[PEAK] - truth)
    # measured 2026-12-24: +6.55 MPa read high on average (sd 2.0) before, +3.68 (sd 2.4)
    # after; copies at sqrt(2) times the noise see (sqrt 2 - 1) of a bias that grows as the
    # noise, so a noisy maximum is only partly corrected, and never over-corrected
    assert np.mean(raw) > 4.0
    assert 0.0 < np.mean(corrected) < 0.7 * np.mean(raw)
    rms = lambda e: math.sqrt(np.mean(np.square(e)))  # noqa: E731
    assert rms(corrected) < rms(raw)


def test_the_noise_carries_the_bias_estimates_own_scatter(monkeypatch):
    test, _ = make_synthetic_test(SyntheticSpec(noise_std=NOISE, seed=2))
    spreads = []
    real_nanstd = np.nanstd

    def recording(a, axis=None):
        out = real_nanstd(a, axis=axis)
        spreads.append(out)
        return out

    monkeypatch.setattr(D.np, "nanstd", recording)
    measured = D.measure_waveform_test(test, seed=2, noise_bias="bootstrap")
    assert measured.noise == pytest.approx(spreads[-1] * math.sqrt(1 + 1 / D.BOOTSTRAP),
                                           nan_ok=True)


# --noise-bias simulated: the measured features stay as recorded and every simulated record
# gets the test's noise instead (diagnose.simulated_features)

def test_simulated_mode_leaves_the_measured_features_as_recorded():
    test, measured = noisy_measurement(1, "simulated")
    raw = features_of(test)
    finite = np.isfinite(raw)
    assert np.allclose(measured.values[finite], raw[finite])
    assert measured.noise_bias[PEAK] > 0          # still estimated, for the report
    assert measured.sample_interval_s == pytest.approx(np.median(np.diff(test.time_s)))


def test_a_clean_record_with_the_tests_noise_reads_as_the_noisy_records_do():
    clean, truth = clean_peak()
    against_clean, against_simulated = [], []
    for seed in range(1, 17):
        _, measured = noisy_measurement(seed, "simulated")
        simulated = D.simulated_features(clean, measured)
        # the same draws for every run of the test: a second read is identical
        assert np.array_equal(simulated, D.simulated_features(clean, measured),
                              equal_nan=True)
        against_clean.append(measured.values[PEAK] - truth)
        against_simulated.append(measured.values[PEAK] - simulated[PEAK])
    # the noisy peaks read about 6 MPa above the clean record's (over 40 seeds +5.86 +-
    # 0.36); against the clean record with the same noise added, +0.59 +- 0.35: within
    # its scatter of zero, where the bootstrap left +3.68 of +6.55 (above)
    assert np.mean(against_clean) > 4.0
    spread = np.std(against_simulated) / math.sqrt(len(against_simulated))
    assert abs(np.mean(against_simulated)) < 3 * spread
    assert abs(np.mean(against_simulated)) < 0.3 * np.mean(against_clean)


def test_an_unknown_noise_bias_mode_is_refused(tmp_path):
    from peri_shpb.errors import PeriShpbError
    with pytest.raises(PeriShpbError, match="--noise-bias must be one of bootstrap, simulated"):
        D.diagnose(tmp_path, tmp_path / "out", noise_bias="median")
