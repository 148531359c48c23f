"""``peri-shpb diagnose``: what the baseline model gets wrong against measured data, which
extension of the model explains it, and how much that gains on held-out tests.

1. Every test of DATA is simulated with the baseline model (as ``compare`` does): a test with
   waveforms is driven by its own incident wave, a summary row gets a pulse tuned to its
   strain rate.
2. Each test becomes a vector of features (FEATURES of features.py, plus the reflected and
   transmitted waves at the specimen faces averaged in WAVE_BINS windows of the loading);
   their measurement noise is estimated from the data (the quiet part of each gauge record
   before the pulse, propagated through the reduction by adding noise of that size again
   and re-reducing; for a summary table, the scatter of its peaks about a line in the rate,
   or with --summary-noise local about their neighbours).
3. Each candidate effect of simulate.EFFECTS is fitted by a one-parameter search of the
   misfit (selection.py), each evaluation being one simulation of every test.
4. The cause is the significant extension with the largest held-out (leave-one-out) gain,
   or 'none' (selection.select_cause).

DIR/report.json and DIR/report.md (with DIR/figures/) hold the result; DIR/runs/ every run,
reused when the command is run again on the same DATA.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import json
import math
import os
import shutil
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.stats import trim_mean

from . import jsonio, rate_match
from .compare import max_rms_percent
from .data import check_summary_rates, load_test, test_set_contents
from .effects import Discrepancy, Search, clash
from .errors import PeriShpbError, ReductionError
from .features import FEATURES, features, loading_branch, slope
from .reduce import ReductionOptions, reduce_test
from .selection import (SIGNIFICANT_DELTA_CHI2, SUMMARY_NOISE, SUMMARY_NOISE_HOW, ExtensionFit,
                        FirstOrderRefit, fit_extension, feature_slope,
                        gauss_newton_covariance, minimise, misfit, out_of_reach,
                        select_cause)
from .simulate import (BASELINE_GC, BASELINE_MATERIAL, DEFAULT_CONTACT, EFFECTS,
                       RESOLUTION_HORIZON, SUMMARY_PULSE_S, default_tmax, discretisation_tag,
                       discretisation_variables, resolve_horizon, run_once, simulate,
                       simulate_measured, spacing)

# every record, measured or simulated, is reduced with the same low-pass filter
SMOOTHING_S = 1e-6
WAVE_BINS = 8
# a simulation of a waveform test runs the measured span of the features (2 t_peak + 5 us) after
# the pulse reaches the disc (plus 5 us): a run that has not peaked by then is far off anyway
SIMULATED_SPAN_FACTOR = 1.0
# floors of sigma for the simulation's own scatter (relative to the measured value; the
# waves relative to the measured incident peak): the peak of runs 0.05% apart in G_c
# differs by 0.6%, the rate by about 2% (doc/study.rst)
MODEL_FLOOR = {"peak_stress_MPa": 0.01, "time_to_peak_s": 0.02, "strain_rate_per_s": 0.02,
               "loading_rate_MPa_per_us": 0.02, "stress_strain_slope_GPa": 0.03,
               "equilibrium_ratio_at_peak": 0.02}
WAVE_FLOOR = 0.01
BOOTSTRAP = 24
# how the gauge noise's bias of the measured features is dealt with (diagnose --noise-bias)
NOISE_BIAS = {
    "bootstrap": "the noisy copies' mean shift from the record taken off the measured features",
    "simulated": "each test's gauge noise added to every simulated record of it (the same "
                 f"draws for every run), the trimmed mean of {BOOTSTRAP} such copies' features "
                 "compared with the measured features as recorded"}
# simulated since 2026-12-24: no false positive in 20 null sets against one with the
# bootstrap's, whose correction has the strain rate's bias the wrong way round and gives the
# apparent modulus a spurious one (doc/peri_shpb_diagnose.rst, "A known defect")
DEFAULT_NOISE_BIAS = "simulated"
# a sensitivity of the peak to the rate measured at one value of an effect stands for values
# up to this factor away (diagnose.Simulator.known_sensitivity)
NEAR_SENSITIVITY = 1.5
# relative noise of a summary table's peaks when it has too few rows to estimate it
DEFAULT_SUMMARY_NOISE = 0.05
WAVE_KEYS = tuple(f"{w}_{k}" for w in ("reflected", "transmitted") for k in range(WAVE_BINS))


# how diagnose searches each effect (bounds, step, what the baseline is in its parameter):
# the registry's, one entry per effect (effects/)
CANDIDATES = {name: effect.search for name, effect in EFFECTS.items()}


# --------------------------------------------------------------------------- features


def wave_bins(reduction, span_s: float) -> np.ndarray:
    """Mean reflected and transmitted strain at the specimen faces in WAVE_BINS equal
    windows of [0, span_s] after the incident arrival; NaN where the record does not
    reach."""
    t = reduction.time_s - reduction.incident_arrival_s
    edges = np.linspace(0.0, span_s, WAVE_BINS + 1)
    out = []
    for wave in (reduction.reflected_strain, reduction.transmitted_strain):
        for lo, hi in zip(edges[:-1], edges[1:]):
            inside = (t >= lo) & (t < hi)
            out.append(float(np.mean(wave[inside])) if inside.sum() >= 2 and t[-1] >= hi
                       else math.nan)
    return np.array(out)


# The apparent modulus and the strain rate are fitted on the elastic part of the loading
# branch: near the peak a crack may cross the centre gauge, and whether it has by 90% of
# the peak turns on details no feature should hinge on (the gauge's slope jumps from
# hundreds of GPa to one).
ELASTIC_BRANCH = (0.1, 0.6)


def feature_vector(reduction, span_s: float) -> np.ndarray:
    values = features(reduction, *ELASTIC_BRANCH)
    branch = loading_branch(reduction, *ELASTIC_BRANCH)
    strain, stress = reduction.specimen_strain[branch], reduction.stress_MPa[branch]
    values["strain_rate_per_s"] = slope(reduction.time_s[branch], strain)
    # strain regressed on stress, then inverted: after the 1 us filter the gauge's noise is
    # mostly in the strain, and regressing stress on a noisy strain biases the slope to zero
    values["stress_strain_slope_GPa"] = 1.0 / slope(stress, strain) / 1e3
    return np.concatenate([[values[k] for k in FEATURES], wave_bins(reduction, span_s)])


def reduce_smoothed(test):
    return reduce_test(test, ReductionOptions(smoothing_s=SMOOTHING_S))


@dataclass
class MeasuredTest:
    """A test as diagnose sees it: features, their noise, the floor of sigma."""
    name: str
    kind: str                  # "waveforms" or "summary"
    rate: float
    values: np.ndarray
    noise: np.ndarray
    sigma: np.ndarray
    span_s: float | None = None
    path: Path | None = None
    gauge_noise: dict | None = None
    incident_peak: float | None = None
    noise_bias: np.ndarray | None = None   # taken off values: what the noise added to them
    # the features of the noisy copies [copy, feature], from which the noise is estimated
    noise_samples: np.ndarray | None = None
    sample_interval_s: float | None = None     # of the record: the gauge noise is per sample
    noise_seed: int = 0        # of the noise added to its simulated records ("simulated")


def gauge_noise(test, quiet_until_s: float) -> dict:
    """Standard deviation of each raw gauge before the incident pulse reaches the incident
    gauge (every gauge is at rest then: what it reads is its noise)."""
    quiet = test.time_s < quiet_until_s
    if quiet.sum() < 20:
        raise PeriShpbError(f"{test.path}: fewer than 20 samples before the incident pulse; the "
                            "noise cannot be estimated (record the quiet time before it)")
    return {name: float(np.std(getattr(test, name)[quiet]))
            for name in ("incident_bar_strain", "transmitted_bar_strain", "specimen_strain")}


GAUGE_NAMES = ("incident_bar_strain", "transmitted_bar_strain", "specimen_strain")


def read_window_end(reduction, span_s: float) -> float:
    """The last record time the reduction and the features of a test read: the first
    passage (or the features' span) after the incident arrival, plus the longer gauge-to-face
    travel time, plus a margin of a quarter pulse and 20 us (filters, feet)."""
    travel = max(a.travel_time_s for a in reduction.alignment.values())
    end = max(reduction.first_passage_s[1], reduction.incident_arrival_s + span_s)
    return end + travel + 0.25 * reduction.incident_pulse_duration_s + 20e-6


def cropped(test, end_s: float):
    """The test with its record cut after end_s (the same object when nothing is cut)."""
    n = int(np.searchsorted(test.time_s, end_s, side="right"))
    if n >= test.time_s.size:
        return test
    return dataclasses.replace(test, time_s=test.time_s[:n],
                               **{name: getattr(test, name)[:n] for name in GAUGE_NAMES})


def same_features(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.array_equal(np.isnan(a), np.isnan(b)) and
                np.allclose(a[~np.isnan(a)], b[~np.isnan(b)], rtol=1e-9, atol=0.0))


def features_with_noise(record, added: dict, span: float) -> np.ndarray | None:
    """The features of `record` with `added` ({gauge: samples}) added to its gauges, None
    where the reduction fails on the noisy copy: one noisy copy of the bootstrap or of a
    simulated record (simulated_features)."""
    copy = dataclasses.replace(record, **{name: getattr(record, name) + samples
                                          for name, samples in added.items()})
    try:
        return feature_vector(reduce_smoothed(copy), span)
    except ReductionError:
        return None


def feature_floor(values: np.ndarray, incident_peak: float) -> np.ndarray:
    """The floor of sigma for the simulation's own scatter, per feature of a waveform
    test (absolute): MODEL_FLOOR of each feature's value, WAVE_FLOOR of the incident peak
    for the waves."""
    return np.array([MODEL_FLOOR[k] * abs(v) for k, v in zip(FEATURES, values)]
                    + [WAVE_FLOOR * incident_peak] * len(WAVE_KEYS))


def measure_waveform_test(test, seed: int, say=None, copies: int = BOOTSTRAP,
                          noise_bias: str = DEFAULT_NOISE_BIAS) -> MeasuredTest:
    """Features of a test and their noise: `copies` copies with noise of each gauge's own
    level added, reduced again. `noise_bias` (NOISE_BIAS): "bootstrap" takes the copies'
    mean shift off the features; "simulated" leaves them as recorded, for the simulated
    records get the same noise (simulated_features). The copies are reduced over the part
    of the record the reduction reads (read_window_end; checked to give the same features),
    so that a long record costs the time and memory of its first passage; `say` gets
    progress lines."""
    say = say or (lambda text: None)
    reduction = reduce_smoothed(test)
    span = min(2.0 * reduction.time_to_peak_s + 5e-6,
               reduction.time_s[-1] - reduction.incident_arrival_s)
    values = feature_vector(reduction, span)
    noise = gauge_noise(test, reduction.separation.foot.foot_time_s)
    window = cropped(test, read_window_end(reduction, span))
    if window is not test and not same_features(
            feature_vector(reduce_smoothed(window), span), values):
        window = test                 # the cut would change the features: use it all
    size = test.time_s.size
    say(f"  {test.name}: {size} samples; noise from {copies} noisy copies of the "
        f"{window.time_s.size} the reduction reads")
    rng = np.random.default_rng(seed)
    samples = []
    for k in range(copies):
        # the noise is drawn for the whole record, as always, and cut with it
        features = features_with_noise(window, {
            name: rng.normal(0.0, level, size)[:window.time_s.size]
            for name, level in noise.items()}, span)
        if features is not None:
            samples.append(features)
        if (k + 1) % 8 == 0 and k + 1 < copies:
            say(f"  {test.name}: noisy copy {k + 1}/{copies}")
    if len(samples) < copies // 2:
        raise PeriShpbError(f"{test.path}: the reduction fails on most noisy copies of the "
                            "test; its noise is too large to diagnose")
    samples = np.array(samples)
    # noise biases some features (the peak of a noisy record reads high, a noisy regressor
    # flattens a slope), and simulated records have none: the copies' mean shift from the
    # record estimates that bias, which is taken off (bootstrap bias correction); its own
    # scatter, spread / sqrt(copies), joins the noise. At 1% gauge noise the shift reaches
    # 0.8 sigma (P1/P2 and the strain rate of a weak disc; 0.3 sigma for the peak)
    spread = np.nanstd(samples, axis=0)
    bias = np.nan_to_num(np.nanmean(samples, axis=0) - values)
    if noise_bias == "bootstrap":
        values = values - bias
        spread = spread * math.sqrt(1.0 + 1.0 / len(samples))
    else:
        # the simulated side is a (trimmed) mean of `copies` noisy copies: its own scatter
        spread = spread * math.sqrt(1.0 + 1.0 / copies)
    incident_peak = float(np.max(np.abs(reduction.incident_strain)))
    floor = feature_floor(values, incident_peak)
    sigma = np.sqrt(np.nan_to_num(spread) ** 2 + floor ** 2)
    # the strain rate the G_c laws are evaluated at: the lab's, else the reduced one
    rate = test.setup.strain_rate_per_s or reduction.strain_rate_per_s
    return MeasuredTest(test.name, "waveforms", float(rate), values, spread, sigma, span,
                        test.path, noise, incident_peak, bias, samples,
                        float(np.median(np.diff(test.time_s))), seed)


# the copies' mean with this fraction cut off each end: a measured feature is one draw, whose
# expectation is the mean (a noisy peak's is above its median), but the apparent modulus,
# the inverse of a slope, has tails that would rule a plain mean
SIMULATED_TRIM = 0.1


def simulated_features(record, test: MeasuredTest, copies: int = BOOTSTRAP) -> np.ndarray:
    """The features of a simulated record as a noisy measurement of it would read them:
    the trimmed mean (SIMULATED_TRIM) over `copies` copies with the test's gauge noise
    added (per sample, scaled to the record's sampling), each copy's draws fixed by the
    test's seed and the copy's index, so that every run of the test gets the same noise and
    the misfit profile stays smooth."""
    dt = float(np.median(np.diff(record.time_s)))
    scale = math.sqrt(test.sample_interval_s / dt) if test.sample_interval_s else 1.0
    rows = []
    for k in range(copies):
        features = features_with_noise(record, {
            name: np.random.default_rng([test.noise_seed, k, g]).normal(
                0.0, level * scale, record.time_s.size)
            for g, (name, level) in enumerate(sorted(test.gauge_noise.items()))}, test.span_s)
        if features is not None:
            rows.append(features)
    if len(rows) < copies // 2:
        return np.full(len(FEATURES) + len(WAVE_KEYS), math.nan)
    rows = np.array(rows)
    out = np.full(rows.shape[1], math.nan)
    for j in range(rows.shape[1]):        # a feature no copy has stays NaN
        finite = rows[np.isfinite(rows[:, j]), j]
        if finite.size:
            out[j] = trim_mean(finite, SIMULATED_TRIM)
    return out


def measure_summary(summary, estimator: str = "line") -> tuple[list, float, str, dict]:
    """The summary rows as tests, with the relative noise of their peaks estimated from the
    table by `estimator` (selection.SUMMARY_NOISE); also every estimator's value, for the
    report."""
    rates = np.asarray(summary.strain_rate_per_s, dtype=float)
    peaks = np.asarray(summary.peak_stress_MPa, dtype=float)
    estimates = {name: f(rates, peaks) for name, f in SUMMARY_NOISE.items()}
    scatter = estimates[estimator]
    how = (SUMMARY_NOISE_HOW[estimator].format(n=rates.size) if scatter is not None else
           f"fewer than four rows: the documented default of {DEFAULT_SUMMARY_NOISE:.0%}")
    scatter = scatter if scatter is not None else DEFAULT_SUMMARY_NOISE
    rows = []
    for k, (rate, peak) in enumerate(zip(rates, peaks)):
        noise = np.array([scatter * peak])
        sigma = np.sqrt(noise ** 2 + (MODEL_FLOOR["peak_stress_MPa"] * peak) ** 2)
        rows.append(MeasuredTest(f"summary_{k + 1}", "summary", float(rate), np.array([peak]),
                                 noise, sigma))
    return rows, scatter, how, estimates


# --------------------------------------------------------------------------- runs


def run_window(span_s: float, effects: dict) -> dict:
    """Specimen time a simulation of a waveform test covers: exactly the features' window
    (plus 5 us), failure or not, since nothing after it is used. With bar dispersion the
    gauge records lose their last ~10 us to the continuation of the FFT (fix shpb/bar), so
    those runs go on for `span` after failure or the cap, as all runs once did."""
    tmax = SIMULATED_SPAN_FACTOR * span_s + 5e-6
    if "bar_dispersion" in effects:
        return {"tmax": tmax, "tpost": span_s}
    return {"tmax": tmax, "tmin": tmax, "tpost": 0.0}


def interpolate(points: list, u: float) -> float:
    """y at u from the two points (u_i, y_i) nearest to u, linear, extrapolated no further
    than one spread of the two past the nearer; the nearest's y when there is one point or
    the two coincide."""
    points = sorted(points, key=lambda point: abs(point[0] - u))
    if len(points) == 1 or abs(points[1][0] - points[0][0]) < 1e-9:
        return points[0][1]
    (u0, y0), (u1, y1) = points[:2]
    t = min(max((u - u0) / (u1 - u0), -1.0), 2.0)
    return y0 + t * (y1 - y0)


def check_search(thorough: bool, surrogate: bool):
    if thorough and surrogate:
        raise PeriShpbError("--thorough and --surrogate exclude each other: the long search "
                            "tunes every row, the surrogate tunes none")


def check_choice(option: str, value: str, registry: dict):
    """A sub-model picked by name: `value` must name an entry of `registry`."""
    if value not in registry:
        raise PeriShpbError(f"{option} must be one of {', '.join(registry)}, not {value}")


class Simulator:
    """Runs (and caches in DIR/runs) the simulation of a test for a set of effects."""

    def __init__(self, out: Path, resolution: str, nranks: int, jobs: int, quiet: bool,
                 horizon: float | None | str = RESOLUTION_HORIZON,
                 contact: str = DEFAULT_CONTACT, thorough: bool = False,
                 surrogate: bool = False, noise_bias: str = DEFAULT_NOISE_BIAS):
        # thorough: a summary row's run is tuned to RATE_TOLERANCE and its peak taken as it
        # is (the long search); its runs live apart, since their features differ.
        # surrogate: summary rows are read off a Gaussian process of the runs (surrogate.py)
        check_search(thorough, surrogate)
        self.thorough = thorough
        self.noise_bias = noise_bias
        horizon = resolve_horizon(resolution, horizon)
        self.root = out / "runs" / (discretisation_tag(resolution, horizon, contact)
                                    + ("-thorough" if thorough else ""))
        self.resolution, self.nranks, self.quiet = resolution, nranks, quiet
        self.discretisation = dict(horizon=horizon, contact=contact)
        self.pool = ThreadPoolExecutor(max_workers=jobs)
        self.lock = threading.Lock()
        self.made = self.reused = 0
        self.lammps_runs = 0
        self.tuned = {}        # test name -> [(effects, pulse amplitude, strain rate reached)]
        self.rates = {}        # test name -> its target strain rate
        self.sensitivities = {}  # test name -> [(effects, d ln peak / d ln rate measured)]
        self.surrogate_std = []  # every standard deviation a summary row was read with
        self.started = time.time()
        self.jobs = jobs
        self.surfaces = None
        if surrogate:
            if importlib.util.find_spec("sklearn") is None:
                raise PeriShpbError("--surrogate needs scikit-learn: apt-get install "
                                    "python3-sklearn (tools/setup.sh installs it)")
            from .surrogate import FamilySurfaces
            # simulate()'s first guess: about 5 MPa of pulse per 1/s of strain rate
            self.surfaces = FamilySurfaces(lambda rate: 5e6 * rate)
            self.load_surrogate_runs()

    def waveform_features(self, test: MeasuredTest, where: Path) -> np.ndarray:
        """The features of a waveform test's run in `where`, as the noise-bias mode reads
        them (NOISE_BIAS)."""
        record = load_test(where)
        if self.noise_bias == "simulated":
            return simulated_features(record, test)
        return feature_vector(reduce_smoothed(record), test.span_s)

    def directory(self, test: MeasuredTest, effects: dict) -> Path:
        tag = "baseline" if not effects else "_".join(f"{n}-{v:.6g}"
                                                       for n, v in sorted(effects.items()))
        return self.root / row_directory(test) / tag

    def remember_pulse(self, test: MeasuredTest, effects: dict, where: Path):
        """remember() what a finished evaluation of a summary row left in summary.json."""
        try:
            info = json.loads((where / "summary.json").read_text())
        except (OSError, ValueError):
            return
        self.remember(test, effects, info)

    def remember(self, test: MeasuredTest, effects: dict, info: dict):
        """Note the pulse a summary row's evaluation was tuned to, and the sensitivity of
        its peak to the rate when its runs measure one (`info`: its summary.json)."""
        try:
            amp, got = float(info["pulse_amplitude_Pa"]), float(info["strain_rate_per_s"])
            runs = rate_match.points_of(info.get("runs", []))
        except (KeyError, TypeError, ValueError, AttributeError):
            return
        s = rate_match.sensitivity(runs, test.rate)
        with self.lock:
            if math.isfinite(amp) and math.isfinite(got) and amp > 0 and got > 0:
                self.tuned.setdefault(test.name, []).append((dict(effects), amp, got))
                self.rates[test.name] = test.rate
            if s is not None:
                self.sensitivities.setdefault(test.name, []).append((dict(effects), s))

    def known_sensitivity(self, test: MeasuredTest, effects: dict) -> tuple[float | None, str]:
        """The sensitivity of this row's peak to the rate measured by an earlier evaluation
        of the same model: the baseline's for the baseline; for one effect, that of the
        nearest value of the same effect no more than a factor NEAR_SENSITIVITY away (it
        moves with the value: 0.0-0.14 for rate_gc_linear at 51 J/m^2 per 1/s, 0.14-0.95
        for bar_dispersion at 13 mm). (None, '') when there is none."""
        with self.lock:
            known = list(self.sensitivities.get(test.name, ()))
        if not effects:
            same = [s for e, s in known if not e]
            return (float(np.median(same)), "the baseline's earlier runs") if same else \
                (None, "")
        if len(effects) != 1:
            return None, ""
        (name, value), = effects.items()
        near = [(abs(math.log(e[name] / value)), e[name], s) for e, s in known
                if set(e) == {name} and e[name] > 0 and value > 0]
        near = [n for n in near if n[0] <= math.log(NEAR_SENSITIVITY)]
        if not near:
            return None, ""
        _, at, s = min(near)
        return s, f"an earlier evaluation of this row at {name} = {at:.4g}"

    def start_amplitude(self, test: MeasuredTest, effects: dict) -> float | None:
        """The pulse an evaluation starts from. Every pulse already tuned is first scaled to
        its test's rate (the strain rate is nearly proportional to the pulse). Then, in
        ln(pulse) against ln(value) of the same single effect: interpolated between this
        test's two nearest evaluations; else this test's baseline pulse shifted as the other
        tests' pulses shifted from their baselines at this value (the rows of one evaluation
        run in parallel, so the first rows to finish guide the rest); else the baseline's;
        for a baseline not yet tuned, a power law in the rate through the other rows'.
        A good start saves pulse-tuning runs, most of the diagnosis's cost (3.6 LAMMPS runs
        per evaluation when every evaluation started from the baseline's pulse)."""
        with self.lock:
            tuned = {name: list(runs) for name, runs in self.tuned.items()}
            rates = dict(self.rates)

        def log_pulses(name):
            """(baseline ln pulse or None, [(ln value, ln pulse)] of this effect)."""
            base, same = None, []
            rate = rates.get(name, test.rate)
            for e, amp, got in tuned.get(name, ()):
                y = math.log(amp * rate / got)
                if not e:
                    base = y
                elif len(effects) == 1 and set(e) == set(effects):
                    (value,) = e.values()
                    if value > 0:
                        same.append((math.log(value), y))
            return base, same

        own_base, own = log_pulses(test.name)
        single = len(effects) == 1 and next(iter(effects.values())) > 0
        if single:
            u = math.log(next(iter(effects.values())))
            if own:
                return math.exp(interpolate(own, u))
            if own_base is not None:
                shifts = []
                for name in tuned:
                    base, same = log_pulses(name)
                    if name != test.name and base is not None and same:
                        shifts.append(interpolate(same, u) - base)
                if shifts:
                    return math.exp(own_base + float(np.median(shifts)))
        if own_base is not None:
            return math.exp(own_base)
        # no baseline for this row yet: ln(pulse) against ln(rate) through the rows that
        # have one (a power law: the baseline's weak disc needs more pulse per unit rate at
        # higher rates), or in proportion to the rate from a single row
        done = [(math.log(rates[name]), base) for name, (base, _) in
                ((name, log_pulses(name)) for name in tuned) if base is not None]
        if effects or not done:
            return None
        u, y = np.array(done).T
        if len(done) >= 2 and np.ptp(u) > 0.05:
            slope, offset = np.polyfit(u, y, 1)
            return math.exp(offset + slope * math.log(test.rate))
        return math.exp(float(np.median(y - u)) + math.log(test.rate))

    def one(self, test: MeasuredTest, effects: dict) -> np.ndarray:
        where = self.directory(test, effects)
        done = where / "features.json"
        if done.exists():
            with self.lock:
                self.reused += 1
            if test.kind == "waveforms":   # features from the run itself, as defined now
                return self.waveform_features(test, where)
            self.remember_pulse(test, effects, where)
            return np.array(json.loads(done.read_text())["features"], dtype=float)
        if where.exists():
            shutil.rmtree(where)           # an unfinished run: start it again
        if test.kind == "waveforms":
            simulate_measured(test.path, where, resolution=self.resolution, nranks=self.nranks,
                              material=BASELINE_MATERIAL, rate=test.rate, effects=effects,
                              quiet=True, **run_window(test.span_s, effects),
                              **self.discretisation)
            values = self.waveform_features(test, where)
            done.write_text(jsonio.dumps({"effects": effects, "features": [
                None if not math.isfinite(v) else v for v in values]}) + "\n")
        else:
            values = self.run_summary_row(test, effects, where)
        with self.lock:
            self.made += 1
        return np.array([math.nan if v is None else v for v in values], dtype=float)

    def run_summary_row(self, test: MeasuredTest, effects: dict, where: Path) -> np.ndarray:
        """Simulate a summary row: tune the pulse until rate_match accepts the runs, then
        its peak carried to the row's rate (rate_match.carried). features.json records the
        carried peak, the sensitivity used and where it came from."""
        amplitude = self.start_amplitude(test, effects)
        known, known_source = self.known_sensitivity(test, effects)

        def accept(history):
            return rate_match.accepted(rate_match.points_of([r.summary for r in history]),
                                       test.rate, known)

        try:
            simulate(test.rate, where, resolution=self.resolution, nranks=self.nranks,
                     material=BASELINE_MATERIAL, effects=effects, amplitude=amplitude,
                     duration=SUMMARY_PULSE_S,
                     tolerance=rate_match.RATE_TOLERANCE if self.thorough else
                     rate_match.RATE_ACCEPT, accept=None if self.thorough else accept,
                     max_runs=5, quiet=True, **self.discretisation)
        except PeriShpbError:
            # the closest run stands, with its rate noted in summary.json; without one no run
            # finished (a LAMMPS error): that error is the answer
            if not (where / "summary.json").exists():
                raise
        info = json.loads((where / "summary.json").read_text())
        self.remember(test, effects, info)
        with self.lock:
            self.lammps_runs += len(info["runs"])
        points = rate_match.points_of(info["runs"])
        match = (rate_match.uncorrected(points, test.rate) if self.thorough else
                 rate_match.carried(points, test.rate, known, known_source))
        peak = match.peak if match is not None else math.nan
        record = {"effects": effects, "features": [peak if math.isfinite(peak) else None]}
        if match is not None:
            record["rate_match"] = {"simulated_rate_per_s": match.run.rate,
                                    "simulated_peak_MPa": match.run.peak,
                                    "sensitivity": match.sensitivity, "source": match.source}
        (where / "features.json").write_text(jsonio.dumps(record) + "\n")
        return np.array([peak])

    def knows(self, effects: dict) -> bool:
        """Whether some summary row has tuned a pulse for this combination of effects (at
        any values): the baseline's, or an effect's own."""
        with self.lock:
            return any(set(e) == set(effects) for runs in self.tuned.values()
                       for e, _, _ in runs)

    # ------------------------------------------------------------ summary rows by surrogate

    def surrogate_root(self) -> Path:
        return self.root / f"surrogate-{SUMMARY_PULSE_TAG}"

    def load_surrogate_runs(self):
        """The surrogate's runs of an earlier diagnose in the same DIR, as its points."""
        for result in sorted(self.surrogate_root().glob("*/*/result.json")):
            try:
                info = json.loads(result.read_text())
                self.add_surrogate_point(info)
            except (OSError, ValueError, KeyError):
                continue
            self.reused += 1

    def add_surrogate_point(self, info: dict) -> bool:
        """The run's point joins its family's surface; False when it says nothing (a rate
        far from any row's: a cracked gauge)."""
        if not rate_match.plausible_rate(info["strain_rate_per_s"] or math.nan,
                                         info["target_strain_rate_per_s"]):
            return False
        self.surfaces.add(info["family"], info["z"], info["pulse_amplitude_Pa"],
                          info["strain_rate_per_s"], info["peak_stress_MPa"] or math.nan)
        return True

    def surrogate_run(self, test: MeasuredTest, effects: dict, family: str, z: float) -> bool:
        """One run of a summary row for the surrogate: no tuning, at the pulse the family's
        pulse law gives for the row's rate; its point joins the family's surface. False when
        it adds nothing: its rate is implausible, or the same run was made before (the pulse
        law has not moved since: running it again would give the same)."""
        amplitude = float(f"{self.surfaces.pulse(family, test.rate, z):.6g}")
        deck_effects = surrogate_deck_effects(family, z, test.rate, effects)
        where = self.surrogate_root() / family / (
            f"{test.rate:g}-{z:.6g}-{amplitude / 1e6:.6g}MPa")
        if (where / "result.json").exists():
            return False
        if where.exists():
            shutil.rmtree(where)           # an unfinished run
        duration = SUMMARY_PULSE_S
        result = run_once(amplitude, self.resolution, test.rate, where, self.nranks, duration,
                          default_tmax(duration, test.rate), BASELINE_MATERIAL, True,
                          deck_effects, **self.discretisation)
        info = {"family": family, "z": z, "effects": deck_effects, "row": test.name,
                "target_strain_rate_per_s": test.rate, "pulse_amplitude_Pa": amplitude,
                "strain_rate_per_s": result.summary["strain_rate_per_s"],
                "peak_stress_MPa": result.summary["peak_stress_MPa"], "wall_s": result.wall_s}
        tmp = where / "result.tmp"
        tmp.write_text(jsonio.dumps(info, indent=2) + "\n")
        tmp.replace(where / "result.json")      # result.json appears only when complete
        with self.lock:
            self.made += 1
            self.lammps_runs += 1
        return self.add_surrogate_point(info)

    def evaluate_rows(self, rows: list, effects: dict) -> list:
        """The peaks of the summary rows under `effects`, read off the family's surface;
        runs are made (`jobs` at a time) where its standard deviation is above STD_TARGET,
        at most SURROGATE_RUNS_PER_ROW per row and evaluation."""
        from .surrogate import STD_TARGET

        family, queries = row_queries(rows, effects)
        runs = [0] * len(rows)
        done = set()        # rows read as they are: out of runs, or a run that added nothing
        while True:
            _, std = self.surfaces.predict(family, queries)
            if all(s <= STD_TARGET or k in done for k, s in enumerate(std)):
                break
            chosen = self.surfaces.claim(family, queries, self.jobs, exclude=done)
            if not chosen:                 # another search's first run of this family
                self.surfaces.wait()
                continue
            futures = {k: self.pool.submit(self.surrogate_run, rows[k], effects, family,
                                           queries[k][1]) for k in chosen}
            try:
                for k, f in futures.items():
                    runs[k] += 1
                    if not f.result() or runs[k] >= SURROGATE_RUNS_PER_ROW:
                        done.add(k)
            finally:
                for k in chosen:
                    self.surfaces.release(family, queries[k])
        return self.read_rows(rows, effects)

    def read_rows(self, rows: list, effects: dict) -> list:
        """The summary rows' peaks off the surface as it stands, no run made; the standard
        deviations read are noted for the report."""
        family, queries = row_queries(rows, effects)
        mean, std = self.surfaces.predict(family, queries)
        with self.lock:
            self.surrogate_std.extend(float(x) for x in std)
        return [np.array([math.exp(m) if math.isfinite(m) else math.nan]) for m in mean]

    def read(self, tests: list, effects: dict) -> np.ndarray:
        """What evaluate() gave, read again without a new run: summary rows off the
        surface as it stands now (surrogate), the other tests from their finished runs."""
        rows = [t for t in tests if t.kind == "summary"]
        peaks = dict(zip((t.name for t in rows), self.read_rows(rows, effects))) if rows else {}
        return np.array([peaks[t.name] if t.kind == "summary" else self.one(t, effects)
                         for t in tests], dtype=object)

    def evaluate(self, tests: list, effects: dict) -> np.ndarray:
        """Features [test, feature] of every test under `effects`, the runs in parallel; the
        first evaluation of an effect on summary rows runs one row (the middle rate) before
        the others, so that they start from its pulse's shift (start_amplitude) instead of
        the baseline's pulse, which was 30% off the pulse the effect needs in the median of
        the first evaluations of Table 2 (specimen_modulus at 1 600 GPa needs three times
        the baseline's pulse per unit rate, rate_gc_linear at 50 J/m^2 per 1/s half)."""
        first = None
        summary = [k for k, t in enumerate(tests) if t.kind == "summary"]
        if self.surfaces is not None and summary:
            others = {k: self.pool.submit(self.one, t, effects) for k, t in enumerate(tests)
                      if t.kind != "summary"}
            peaks = dict(zip(summary, self.evaluate_rows([tests[k] for k in summary],
                                                         effects)))
            return np.array([peaks[k] if k in peaks else others[k].result()
                             for k in range(len(tests))], dtype=object)
        if effects and len(summary) > 1 and not self.knows(effects):
            first = sorted(summary, key=lambda k: tests[k].rate)[len(summary) // 2]
            leader = self.pool.submit(self.one, tests[first], effects)
            leader.result()
        futures = [self.pool.submit(self.one, t, effects) if k != first else leader
                   for k, t in enumerate(tests)]
        return np.array([f.result() for f in futures], dtype=object)


# a summary row's runs (tuned or the surrogate's) are driven by a half-sine of
# SUMMARY_PULSE_S and kept apart by it: runs of another pulse are other runs
SUMMARY_PULSE_TAG = f"pulse{SUMMARY_PULSE_S * 1e6:g}us"


def row_directory(test) -> str:
    """A test's folder of runs: a waveform test's by its name (its runs use its measured
    pulse), a summary row's by its name and the summary pulse."""
    return test.name if test.kind == "waveforms" else f"{test.name}-{SUMMARY_PULSE_TAG}"


# a summary row's surrogate makes at most this many runs per row for one evaluation (a run
# that lands far off its rate, or a cracked gauge, may need another)
SURROGATE_RUNS_PER_ROW = 3
# the family of the baseline and of every law of G_c (effects' gc_at_rate)
GC_FAMILY = "gc"


def surrogate_coordinate(effects: dict, rate: float) -> tuple[str, float]:
    """(family, z) of a summary row at `rate` under `effects` (surrogate.py): a law of G_c
    and the baseline are the G_c family at ln G_c(rate); any other effect is its own family
    at its search coordinate. With several effects, the last one is the coordinate and the
    others are held (a second cause searched beside the first): each held value makes a
    family of its own, named after it."""
    if not effects:
        return GC_FAMILY, math.log(BASELINE_GC)
    why = clash(effects)
    if why:
        raise PeriShpbError(f"the surrogate cannot run {why}")
    *held, (name, value) = effects.items()
    effect = EFFECTS[name]
    if effect.gc_at_rate is not None:
        family, z = GC_FAMILY, math.log(effect.gc_at_rate(value, rate))
    else:
        family, z = name, effect.search.to_u(value)
    return family + "".join(f"@{n}={v:.6g}" for n, v in sorted(held)), z


def row_queries(rows: list, effects: dict) -> tuple[str, list]:
    """The family of `effects` and each row's (ln rate, z) in it."""
    coordinates = [surrogate_coordinate(effects, t.rate) for t in rows]
    return coordinates[0][0], [(math.log(t.rate), z) for t, (_, z) in zip(rows, coordinates)]


def surrogate_deck_effects(family: str, z: float, rate: float, effects: dict) -> dict:
    """The effects a surrogate run of `family` at z plants: for the G_c family, the linear
    law through G_c = exp(z) at the row's rate (the deck evaluates the law at its rate, so
    the run is that of a rate-independent G_c) beside the held effects that are not laws of
    G_c; else the effects as given."""
    if family.split("@")[0] != GC_FAMILY:
        return dict(effects)
    deck = {n: v for n, v in effects.items() if EFFECTS[n].gc_at_rate is None}
    slope = (math.exp(z) - BASELINE_GC) / rate
    if abs(slope) >= 1e-12:
        deck["rate_gc_linear"] = slope
    return deck


def misfits_per_test(features: np.ndarray, measured: np.ndarray, sigma: np.ndarray):
    """chi^2 of each test's features [test, feature]."""
    return np.array([misfit(features[k], measured[k], sigma[k]) for k in range(len(features))])


def degrees_of_freedom(measured: np.ndarray) -> int:
    return int(np.isfinite(measured).sum()) - 1


def stack(rows) -> np.ndarray:
    """[test, feature] with NaN padding (summary rows have one feature, waveform tests
    more)."""
    width = max(len(r) for r in rows)
    return np.array([np.concatenate([np.asarray(r, dtype=float),
                                     np.full(width - len(r), np.nan)]) for r in rows])


# --------------------------------------------------------------------------- search


def start_value(name: str, tests: list, baseline: np.ndarray) -> float:
    """A first guess from the baseline's discrepancy: the start rule of the effect's entry
    in the registry (effects/<name>.py). An effect the registry does not hold is an error,
    not a silent default."""
    if name not in EFFECTS:
        raise PeriShpbError(f"diagnose has no start rule for effect {name!r}: add it to the "
                            "effects package (one file with its EFFECT, one line in MODULES)")
    return float(EFFECTS[name].start(Discrepancy(tests, baseline)))


def safe_start(candidate: Search, value: float) -> float:
    """A start inside the bounds: a guess from noisy features can be negative or NaN (a
    weak disc's apparent modulus rests on a few samples); then the middle of the range."""
    lo, hi = candidate.bounds
    if not math.isfinite(value) or (candidate.log and value <= 0):
        return math.sqrt(lo * hi) if candidate.log else 0.5 * (lo + hi)
    return float(np.clip(value, lo, hi))


def search(candidate: Search, tests: list, baseline: np.ndarray, measured, sigma,
           chi2_baseline: np.ndarray, simulator: Simulator, max_evaluations: int,
           report, stop_out_of_reach: bool = True, held: dict | None = None,
           start: float | None = None, step: float | None = None,
           refit: FirstOrderRefit | None = None, polish: bool = False
           ) -> tuple[ExtensionFit, dict]:
    """One effect's one-parameter search. `baseline` is the model it extends: the baseline
    model, or the baseline with the effects `held` at fixed values (a second cause searched
    beside the first, a joint fit's turn). `start` (parameter units) and `step` (coordinate)
    replace the start rule and the registry's step (a joint fit's next turn). With `refit`,
    every evaluation's features are those of the held cause re-fitted to first order.
    `polish`: a minimisation only (a joint fit's turn, from a model already significant),
    which no rule of significance or of the baseline's end stops early."""
    held = dict(held or {})
    if start is None:
        start = start_value(candidate.name, tests, baseline)
    u0 = candidate.to_u(safe_start(candidate, start))
    step = step or candidate.step
    evaluated = {}                 # u -> features [test, feature]
    shifts = {}                    # u -> the held cause's first-order shift (refit)
    lock = threading.Lock()

    def evaluate(u):
        value = candidate.to_value(u)
        # the searched effect last: the surrogate's coordinate (surrogate_coordinate)
        feats = stack(simulator.evaluate(tests, {**held, candidate.name: value}))
        if refit is not None:
            feats, shifts[u] = refit.apply(feats)
        total = float(misfits_per_test(feats, measured, sigma).sum())
        with lock:
            evaluated[u] = feats
            count = len(evaluated)
        report(candidate, value, total, count)
        return total

    def evaluate_many(us):
        with ThreadPoolExecutor(max_workers=len(us)) as pool:
            return list(pool.map(evaluate, us))

    base_total = float(np.sum(chi2_baseline))
    dof = degrees_of_freedom(measured)

    def give_up(totals):
        if polish:
            return None
        best = min(totals, key=totals.get)
        if min(totals) < best < max(totals) and \
                totals[best] > 2 * base_total + SIGNIFICANT_DELTA_CHI2:
            return "its bracketed best is more than twice the baseline's misfit"
        end = {-1: min(totals), 1: max(totals)}.get(candidate.baseline_end)
        if end is not None and best == end and totals[best] > base_total:
            return (f"every evaluation is worse than the baseline and the misfit falls towards "
                    f"the baseline's end of the range ({candidate.baseline})")
        if not stop_out_of_reach:
            return None
        return out_of_reach(totals, base_total, dof, max_evaluations - len(totals))

    _, stopped = minimise(evaluate_many, u0, step, candidate.u_bounds,
                          max_evaluations, tolerance=0.02, give_up=give_up)
    us = sorted(evaluated)
    fit = fit_extension(candidate.name, us, [evaluated[u] for u in us], measured, sigma,
                        chi2_baseline, dof=dof)
    fit.stopped, fit.held_shift = stopped, shifts
    return fit, evaluated


# --------------------------------------------------------------------------- causes

# a joint fit of two causes turns between them (each searched with the other held) until a
# turn moves its parameter by less than this in its coordinate, at most JOINT_TURNS turns;
# never fewer than JOINT_MIN_TURNS, so that each cause is searched at the other's joint value
# (the second stage fitted the second beside the first's first-order re-fit only: in CI's
# pair a+d one turn left d 2.9 sigma low, never searched again at the joint a)
JOINT_TOLERANCE = 0.02
JOINT_TURNS = 3
JOINT_MIN_TURNS = 2


@dataclass
class Stage:
    """The searches of one stage of a diagnosis: each effect of `held` searched beside the
    effects held with it, against the model `reference_effects` (its features [test,
    feature] `reference`, misfit per test chi2_reference)."""
    label: str
    held: dict                # searched name -> the effects held beside it
    reference_effects: dict
    fits: dict
    evaluations: dict         # name -> {u: features [test, feature]}
    reference: np.ndarray
    chi2_reference: np.ndarray
    refit: FirstOrderRefit | None = None         # the held cause re-fitted to first order
    stds: list = field(default_factory=list)    # the surrogate's reads, for the report


@dataclass
class FurtherCauses:
    """After the first cause: the search for a second (each other effect beside the first,
    held at its fit) and, when one is significant, the joint fit of the two."""
    first: str
    second_stage: Stage | None
    second: str
    reason: str
    turns: list = field(default_factory=list)   # the joint fit's stages, one effect each
    stopped: str = ""

    @property
    def causes(self) -> list:
        return [self.first] + ([self.second] if self.second != "none" else [])

    def last_fit(self, name: str) -> Stage | None:
        """The stage of the latest fit of a cause: its last turn of the joint fit, else the
        second stage (a joint fit whose first turn did not move the first cause leaves the
        second where the second stage fitted it)."""
        return next((t for t in reversed(self.stages) if name in t.fits), None)

    @property
    def stages(self) -> list:
        return [s for s in [self.second_stage, *self.turns] if s is not None]


def evaluated_value(stage: Stage, name: str) -> float:
    """The value of the stage's best evaluation of `name`: held there, its runs are real."""
    return CANDIDATES[name].to_value(stage.fits[name].best_u)


def further_causes(cause: str, names: list, first: Stage, run_stage, say, measured, sigma,
                   turns: int = JOINT_TURNS, base: dict | None = None) -> FurtherCauses:
    """A second cause: every other effect that can act beside `cause` is searched with
    `cause` held at its best evaluation and re-fitted to first order at each evaluation
    (selection.FirstOrderRefit, from the first stage's runs), against that model; the
    significance rule of the first stage picks one or none. Then the two are fitted jointly
    by turns with real runs, each searched with the other held at its latest value, from its
    latest value with half the registry's step, until a turn moves its parameter by less
    than JOINT_TOLERANCE (the other was fitted at that value already) once each has had a
    turn (JOINT_MIN_TURNS), or `turns` turns are made. The first turn starts the first cause
    where the first-order re-fit put it.
    `base`: the effects of the baseline model (known properties of the set-up), held in
    every run."""
    base = dict(base or {})
    others = [n for n in names if n != cause and clash([n, cause, *base]) is None]
    if not others:
        return FurtherCauses(cause, None, "none", f"no other extension can act beside {cause}")
    held = {**base, cause: evaluated_value(first, cause)}
    us = sorted(first.evaluations[cause])
    refit = FirstOrderRefit(us, [first.evaluations[cause][u] for u in us],
                            first.fits[cause].best_u, measured, sigma)
    say(f"second cause: {', '.join(others)}, each searched with {cause} held at "
        f"{held[cause]:.4g} {EFFECTS[cause].unit}, re-fitted to first order")
    second_stage = run_stage("second cause", others, lambda n: dict(held), dict(held),
                             refit=refit)
    second, reason = select_cause(list(second_stage.fits.values()))
    # the reference of this stage is the first cause's model, not the baseline
    reason = reason.replace("of the baseline misfit", f"of the misfit with {cause} alone")
    further = FurtherCauses(cause, second_stage, second, reason)
    if second == "none":
        return further
    fit = second_stage.fits[second]
    shift = fit.held_shift.get(fit.best_u, 0.0)
    candidate = CANDIDATES[cause]
    values = {cause: candidate.to_value(candidate.to_u(held[cause]) + shift),
              second: evaluated_value(second_stage, second)}
    say(f"joint fit of {cause} and {second}, from {values[cause]:.4g} and "
        f"{values[second]:.4g}")
    order = [cause, second]
    for turn in range(turns):
        name = order[turn % 2]
        other = order[(turn + 1) % 2]
        candidate = CANDIDATES[name]
        stage = run_stage(f"joint fit, turn {turn + 1}", [name],
                          lambda n, other=other: {**base, other: values[other]},
                          {**base, other: values[other], name: values[name]},
                          starts={name: values[name]}, steps={name: candidate.step / 2},
                          polish=True)
        further.turns.append(stage)
        moved = abs(stage.fits[name].best_u - candidate.to_u(values[name]))
        values[name] = evaluated_value(stage, name)
        if moved < JOINT_TOLERANCE and turn + 1 >= min(JOINT_MIN_TURNS, turns):
            further.stopped = (f"converged after {turn + 1} turn{'s' if turn else ''}: "
                               f"{name} moved by {moved:.3g} < {JOINT_TOLERANCE} in its "
                               "coordinate")
            break
    else:
        further.stopped = f"{turns} turns, the last still moving"
    return further


# --------------------------------------------------------------------------- errors


def feature_errors(tests: list, simulated: np.ndarray) -> dict:
    """Per feature, the max and RMS of |simulated - measured| / |measured| over the tests
    (%); the waves as RMS of the binned face-wave difference relative to the incident
    peak."""
    out = {}
    for j, key in enumerate(FEATURES):
        rel = [abs(simulated[k][j] - t.values[j]) / abs(t.values[j]) for k, t in enumerate(tests)
               if j < len(t.values) and math.isfinite(t.values[j]) and t.values[j] != 0
               and math.isfinite(simulated[k][j])]
        if rel:
            out[key] = max_rms_percent(rel)
    for w, wave in enumerate(("reflected_wave", "transmitted_wave")):
        rel = []
        for k, t in enumerate(tests):
            if t.kind != "waveforms":
                continue
            sl = slice(len(FEATURES) + w * WAVE_BINS, len(FEATURES) + (w + 1) * WAVE_BINS)
            diff = np.asarray(simulated[k][sl], dtype=float) - t.values[sl]
            ok = np.isfinite(diff)
            if ok.any():
                rel.append(math.sqrt(np.mean(diff[ok] ** 2)) / t.incident_peak)
        if rel:
            out[wave] = max_rms_percent(rel)
    return out


def gains(before: dict, after: dict) -> dict:
    return {k: {"max": before[k]["max_percent"] - after[k]["max_percent"],
                "rms": before[k]["rms_percent"] - after[k]["rms_percent"]}
            for k in before if k in after}


def inertia_share(tests: list, baseline: np.ndarray) -> float | None:
    """Slope of the baseline's peak against the strain rate over the measured one's: the
    part of the measured rate effect that the baseline (rate-independent G_c: inertia
    only) reproduces."""
    rates = np.array([t.rate for t in tests])
    if rates.size < 2 or np.ptp(rates) < 0.1 * np.mean(rates):
        return None
    measured_slope = np.polyfit(rates, [t.values[0] for t in tests], 1)[0]
    baseline_slope = np.polyfit(rates, [b[0] for b in baseline], 1)[0]
    return float(baseline_slope / measured_slope) if measured_slope else None


# --------------------------------------------------------------------------- command


class SearchesLeft:
    """How much of the searches is left, for the progress line: each search makes at most
    `max_evaluations` evaluations of every test, so what is left is at most the evaluations
    the unfinished searches have not reported, at the pace of the runs made so far (a
    search that converges or gives up ends sooner)."""

    def __init__(self, names, max_evaluations: int, tests: int, made_before: int,
                 clock=time.time, per_evaluation: bool = False):
        # per_evaluation: an evaluation costs what the evaluations so far cost on average,
        # not a run of every test (the surrogate runs only where it is uncertain)
        self.max_evaluations, self.tests, self.made_before = max_evaluations, tests, made_before
        self.left = {n: max_evaluations for n in names}
        self.clock, self.start = clock, clock()
        self.lock = threading.Lock()
        self.per_evaluation, self.reports = per_evaluation, 0

    def evaluated(self, name: str, count: int):
        with self.lock:
            self.left[name] = min(self.left[name], max(self.max_evaluations - count, 0))
            self.reports += 1

    def finished(self, name: str):
        with self.lock:
            self.left[name] = 0

    def runs_left(self) -> int:
        with self.lock:
            return sum(self.left.values()) * self.tests

    def seconds_left(self, made: int) -> float | None:
        """At most this long, at the pace of the runs made since the searches began."""
        done = made - self.made_before
        elapsed = self.clock() - self.start
        if done <= 0 or elapsed <= 0:
            return None
        return self.runs_left() / (done / elapsed)

    def describe(self, made: int) -> str:
        if self.per_evaluation:
            return self.describe_per_evaluation(made)
        seconds = self.seconds_left(made)
        if seconds is None:
            return ""
        return (f"; at most {self.runs_left()} test runs left, about "
                f"{seconds / 60:.0f} min at this pace")

    def describe_per_evaluation(self, made: int) -> str:
        done = made - self.made_before
        elapsed = self.clock() - self.start
        with self.lock:
            evaluations, reports = sum(self.left.values()), self.reports
        if done <= 0 or elapsed <= 0 or reports == 0:
            return ""
        per = done / reports
        seconds = evaluations * per / (done / elapsed)
        return (f"; at most {evaluations} evaluations left, {per:.1f} LAMMPS runs each so "
                f"far: about {seconds / 60:.0f} min at this pace")


def diagnose(data: Path, out: Path, resolution: str = "quick", nranks: int = 1,
             jobs: int | None = None, effects: list | None = None, max_evaluations: int = 5,
             quiet: bool = False, seed: int = 0,
             horizon: float | None | str = RESOLUTION_HORIZON,
             contact: str = DEFAULT_CONTACT, thorough: bool = False,
             surrogate: bool = False, max_causes: int = 2,
             baseline_effects: dict | None = None, summary_noise: str = "line",
             noise_bias: str = DEFAULT_NOISE_BIAS) -> dict:
    """`baseline_effects`: effects that are part of the baseline model, known properties of
    the set-up (the bars' dispersion for their diameter, say): in every run, and not among
    the candidates. `summary_noise`: how a summary table's noise is estimated
    (selection.SUMMARY_NOISE). `noise_bias`: how the gauge noise's bias of a waveform test's
    features is dealt with (NOISE_BIAS)."""
    check_search(thorough, surrogate)
    check_choice("--noise-bias", noise_bias, NOISE_BIAS)
    check_choice("--summary-noise", summary_noise, SUMMARY_NOISE)
    if max_causes not in (1, 2):
        raise PeriShpbError(f"--max-causes must be 1 or 2, not {max_causes}")
    horizon = resolve_horizon(resolution, horizon)
    discretisation_variables(spacing(resolution), horizon, contact)
    base = dict(baseline_effects or {})
    unknown = [n for n in [*(effects or []), *base] if n not in CANDIDATES]
    if unknown:
        raise PeriShpbError(f"unknown effect(s) {', '.join(unknown)}: use "
                            f"{', '.join(CANDIDATES)}")
    if clash(base):
        raise PeriShpbError(f"--baseline-effect {clash(base)}")
    in_base = [n for n in (effects or []) if n in base]
    if in_base:
        raise PeriShpbError(f"{', '.join(in_base)} is part of the baseline "
                            "(--baseline-effect): it cannot be a candidate too")
    names = [n for n in (effects or CANDIDATES) if n not in base and clash([n, *base]) is None]
    if not names:
        raise PeriShpbError("no candidate is left beside the baseline's effects "
                            f"({', '.join(base)})")
    if max_evaluations < 3:
        raise PeriShpbError("--max-evaluations must be at least 3 (the first bracket)")
    directories, summary = test_set_contents(data)
    if summary is not None:
        check_summary_rates(summary, "diagnose")
    count = len(directories) + (len(summary.strain_rate_per_s) if summary is not None else 0)
    if count < 2:
        raise PeriShpbError(f"{data}: one test; diagnose needs at least two: its held-out "
                            "check fits each extension without one test and predicts that "
                            "test, which one test cannot do (bin/peri-shpb compare sets one "
                            "test against the baseline)")
    t0 = time.time()
    simulator = None

    def say(text):
        if not quiet:
            # a waveform test's evaluation is one LAMMPS run; a summary row's tunes several
            tuning = f" ({simulator.lammps_runs} LAMMPS runs)" \
                if simulator and simulator.lammps_runs else ""
            runs = (f", {simulator.made} runs{tuning}, {simulator.reused} reused"
                    if simulator else "")
            print(f"[{time.time() - t0:6.0f} s{runs}] {text}", flush=True)

    # each test is read, measured and let go in turn: one record in memory at a time
    tests = []
    for k, directory in enumerate(directories):
        megabytes = sum(f.stat().st_size for f in directory.iterdir() if f.is_file()) / 1e6
        say(f"reading test {k + 1}/{len(directories)}, {directory.name} ({megabytes:.0f} MB)")
        tests.append(measure_waveform_test(load_test(directory), seed + k, say,
                                           noise_bias=noise_bias))
    noise_note = {"waveforms": "standard deviation of each gauge before the incident pulse, "
                               f"propagated through the reduction by {BOOTSTRAP} noisy copies",
                  "waveform_bias": {"mode": noise_bias, "how": NOISE_BIAS[noise_bias]}}
    if summary is not None:
        rows, scatter, how, estimates = measure_summary(summary, summary_noise)
        tests += rows
        noise_note["summary"] = {"relative_noise_of_peaks": scatter, "how": how,
                                 "estimator": summary_noise, "estimates": estimates}
    out = Path(out)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    jobs = jobs or max(1, (os.cpu_count() or 1) // nranks)
    simulator = Simulator(out, resolution, nranks, jobs, quiet, horizon, contact, thorough,
                          surrogate, noise_bias)

    say(f"diagnose: {len(tests)} tests ({sum(t.kind == 'waveforms' for t in tests)} with "
        f"waveforms) at resolution {resolution}; {len(names)} extensions; output in {out}")
    measured = stack([t.values for t in tests])
    sigma = stack([t.sigma for t in tests])
    baseline = stack(simulator.evaluate(tests, base))
    chi2_base = misfits_per_test(baseline, measured, sigma)
    error_before = feature_errors(tests, baseline)
    say(f"baseline: misfit {chi2_base.sum():.1f} over {int(np.isfinite(measured).sum())} "
        f"features; peak error {error_before['peak_stress_MPa']['rms_percent']:.1f}% RMS")

    dof = degrees_of_freedom(measured)

    def run_stage(label: str, searched: list, held_of, reference_effects: dict,
                  starts: dict | None = None, steps: dict | None = None,
                  refit: FirstOrderRefit | None = None, polish: bool = False) -> Stage:
        """One-parameter searches of `searched` in parallel, each extending the model
        `reference_effects` (held_of(name): the effects held beside it); on a surrogate,
        every evaluation is then read again off the surfaces as they ended (a row read
        early, from fewer points, would sit in a misfit profile beside rows read from more:
        Table 2's linear law had misfit 8.0 at a = 94 read early, 21.2 at 109 read late).
        Later stages hold effects at values of their own, so their runs make families of
        their own and leave this stage's surfaces as they are."""
        reference = baseline if not reference_effects else \
            stack(simulator.evaluate(tests, reference_effects))
        if refit is not None:
            reference, _ = refit.apply(reference)
        chi2_ref = misfits_per_test(reference, measured, sigma)
        left = SearchesLeft(searched, max_evaluations, len(tests), simulator.made,
                            per_evaluation=simulator.surfaces is not None)
        against = "baseline" if not reference_effects else \
            "with " + ", ".join(f"{n} = {v:.4g}" for n, v in reference_effects.items())
        prefix = f"{label}: " if label else ""

        def report(candidate, value, total, count):
            left.evaluated(candidate.name, count)
            say(f"  {prefix}{candidate.name} = {value:.4g} {EFFECTS[candidate.name].unit}: "
                f"misfit {total:.1f} ({against} {chi2_ref.sum():.1f}), evaluation {count}"
                f"{left.describe(simulator.made)}")

        fits, evaluations = {}, {}
        with ThreadPoolExecutor(max_workers=len(searched)) as pool:
            futures = {n: pool.submit(search, CANDIDATES[n], tests, reference, measured, sigma,
                                      chi2_ref, simulator, max_evaluations, report,
                                      stop_out_of_reach=not thorough, held=held_of(n),
                                      start=(starts or {}).get(n), step=(steps or {}).get(n),
                                      refit=refit, polish=polish)
                       for n in searched}
            for n, f in futures.items():
                f.add_done_callback(lambda _, n=n: left.finished(n))
            for n, f in futures.items():
                fits[n], evaluations[n] = f.result()
        stage = Stage(label, {n: held_of(n) for n in searched}, dict(reference_effects),
                      fits, evaluations, reference, chi2_ref, refit=refit)
        if simulator.surfaces is not None and summary is not None:
            reread(stage)
        return stage

    def reread(stage: Stage):
        simulator.surrogate_std = []      # the report quotes the final reads

        def read(effects):
            features = stack(simulator.read(tests, effects))
            return (features, 0.0) if stage.refit is None else stage.refit.apply(features)

        stage.reference = read(stage.reference_effects)[0]
        stage.chi2_reference = misfits_per_test(stage.reference, measured, sigma)
        for n, held in stage.held.items():
            candidate = CANDIDATES[n]
            shifts, evaluations = {}, {}
            for u in stage.evaluations[n]:
                evaluations[u], shift = read({**held, n: candidate.to_value(u)})
                if stage.refit is not None:
                    shifts[u] = shift
            stage.evaluations[n] = evaluations
            us = sorted(evaluations)
            stopped = stage.fits[n].stopped
            stage.fits[n] = fit_extension(n, us, [evaluations[u] for u in us],
                                          measured, sigma, stage.chi2_reference, dof=dof)
            stage.fits[n].stopped, stage.fits[n].held_shift = stopped, shifts
        stage.stds = list(simulator.surrogate_std)

    first = run_stage("", names, lambda n: dict(base), dict(base))
    if simulator.surfaces is not None and summary is not None:
        # the first stage's reference is the baseline, read again with its evaluations
        baseline, chi2_base = first.reference, first.chi2_reference
        error_before = feature_errors(tests, baseline)
        say(f"every evaluation read again off the final surfaces: baseline misfit "
            f"{chi2_base.sum():.1f}")
    fits, evaluations = first.fits, first.evaluations
    cause, reason = select_cause(list(fits.values()))
    further = None
    if cause != "none" and max_causes >= 2:
        further = further_causes(cause, names, first, run_stage, say, measured, sigma,
                                 base=base)
    simulator.pool.shutdown()
    result = build_report(tests, baseline, chi2_base, fits, evaluations, cause,
                          reason, resolution, noise_note, error_before, further, max_causes,
                          base)
    result["wall_s"] = time.time() - t0
    if thorough:
        result["search"] = {"thorough": True, "rate_tolerance": rate_match.RATE_TOLERANCE}
    elif surrogate and summary is not None:
        from .surrogate import STD_TARGET
        stds = [x for stage in [first, *(further.stages if further else [])]
                for x in stage.stds]
        result["search"] = {
            "thorough": False, "surrogate": True, "std_target": STD_TARGET,
            "largest_std_read": max(stds) if stds else None,
            "median_std_read": float(np.median(stds)) if stds else None,
            "points": {f: len(s) for f, s in simulator.surfaces.peaks.items()},
            "stops_out_of_reach": True}
    elif summary is None:
        # waveform tests only: each is simulated at its own measured pulse, no rate to tune
        result["search"] = {"thorough": False, "waveform_tests_only": True}
    else:
        result["search"] = {"thorough": False, "rate_tolerance": rate_match.RATE_TOLERANCE,
                            "rate_accept_with_measured_sensitivity": rate_match.RATE_ACCEPT,
                            "stops_out_of_reach": True}
    result["runs"] = {"made": simulator.made, "reused": simulator.reused,
                      "lammps_runs": simulator.lammps_runs}
    (out / "report.json").write_text(jsonio.dumps(result, indent=2) + "\n")
    from .diagnose_report import write_report
    write_report(out, result, tests, baseline, evaluations, fits)
    say(f"cause: {cause}. {reason}")
    if further is not None:
        say(f"second cause: {further.second}. {further.reason}")
        if len(further.causes) == 2:
            say("joint fit: " + ", ".join(f"{n} = {v:.4g} {EFFECTS[n].unit}"
                                          for n, v in result["joint_parameters"].items())
                + f" ({further.stopped})")
    return result


def parameter_entry(candidate: Search, fit: ExtensionFit) -> dict:
    value = candidate.to_value(fit.u_fit)

    def in_units(sigma_u):       # a log coordinate's sigma is relative
        if sigma_u is None:
            return None
        return value * sigma_u if candidate.log else sigma_u

    lo, hi = candidate.u_bounds
    return {"value": value, "uncertainty": in_units(fit.u_sigma),
            "uncertainty_curvature": in_units(fit.u_sigma_curvature),
            "uncertainty_jackknife": in_units(fit.u_sigma_jackknife),
            "unit": EFFECTS[candidate.name].unit,
            "at_bound": bool(abs(fit.u_fit - lo) < 1e-9 or abs(fit.u_fit - hi) < 1e-9),
            "bracketed": fit.curvature is not None,
            "evaluations": [[candidate.to_value(u), float(chi2.sum())]
                            for u, chi2 in zip(fit.coordinate, fit.per_test_chi2)],
            "heldout_values": [candidate.to_value(u) for u in fit.heldout_u],
            "search_stopped": fit.stopped, "baseline": candidate.baseline}


def extension_entries(tests, fits: dict, evaluations: dict) -> tuple[dict, dict, dict]:
    """(parameters, extensions, error after) of each fit of a stage, for the report."""
    extensions, parameters, after_by = {}, {}, {}
    for name, fit in fits.items():
        parameters[name] = parameter_entry(CANDIDATES[name], fit)
        after_by[name] = feature_errors(tests, evaluations[name][fit.best_u])
        extensions[name] = {
            "misfit_baseline": fit.chi2_baseline, "misfit_fitted": fit.chi2_fit,
            "misfit_drop": fit.delta_chi2, "noise_scale": fit.scale,
            "scaled_misfit_drop": fit.scaled_delta_chi2, "heldout_misfit": fit.heldout_chi2,
            "heldout_gain": fit.heldout_gain, "significant": fit.significant,
            "error_after": after_by[name],
            "best_run_value": CANDIDATES[name].to_value(fit.best_u)}
    return parameters, extensions, after_by


def causes_entries(tests, cause: str, parameters: dict, further: FurtherCauses | None,
                   max_causes: int) -> dict:
    """report.json's causes, joint_parameters, second_cause and joint entries, and the
    features' errors after the causes' fit (None: the first cause's)."""
    entries = {"causes": [] if cause == "none" else [cause],
               "joint_parameters": {} if cause == "none" else
               {cause: parameters[cause]["value"]},
               "error_after_causes": None}
    if further is None:
        why = ("--max-causes 1" if max_causes < 2 else "no first cause")
        entries["second_cause"] = {"searched": False, "reason": why}
        return entries
    second = {"searched": further.second_stage is not None, "cause": further.second,
              "reason": further.reason}
    if further.second_stage is not None:
        stage = further.second_stage
        params, extensions, _ = extension_entries(tests, stage.fits, stage.evaluations)
        second.update(held=stage.reference_effects,
                      misfit_with_first_cause=float(stage.chi2_reference.sum()),
                      parameters=params, extensions=extensions)
    entries["second_cause"] = second
    entries["causes"] = further.causes
    if len(further.causes) == 2:
        joint = {}
        for name in further.causes:
            stage = further.last_fit(name)
            joint[name] = dict(parameter_entry(CANDIDATES[name], stage.fits[name]),
                               held=dict(stage.held[name]), fitted_in=stage.label)
        last = further.turns[-1]
        (name, fit), = last.fits.items()
        correlation = joint_correlation(tests, further, max(1.0, fit.chi2_fit / fit.dof))
        for n, entry in joint.items():
            # each turn fits its cause with the other held: its uncertainty is conditional,
            # and the marginal one is wider by 1 / sqrt(1 - rho^2)
            entry["uncertainty_held"] = entry["uncertainty"]
            widen = correlation["widening"]
            if entry["uncertainty"] is not None and widen is not None:
                entry["uncertainty"] = entry["uncertainty"] * widen
        entries["joint_parameters"] = {n: e["value"] for n, e in joint.items()}
        entries["joint"] = {
            "parameters": joint, "misfit": fit.chi2_fit, "stopped": further.stopped,
            "correlation": correlation["rho"],
            "uncertainty_gauss_newton": correlation["sigma"],
            "uncertainty_note": (
                "each parameter's uncertainty is that of its last turn, with the other held, "
                "widened by 1 / sqrt(1 - rho^2) for the correlation rho of the two in the "
                "Gauss-Newton covariance of the joint fit (the features' derivatives in each "
                "coordinate from its evaluations nearest the fit)"
                if correlation["rho"] is not None else
                "each parameter's uncertainty is that of its last turn, with the other held: "
                "their correlation could not be estimated (" + correlation["why"] + ")"),
            "turns": [{"effect": n, "held": t.held[n], "start": t.reference_effects[n],
                       "value": CANDIDATES[n].to_value(f.u_fit), "misfit": f.chi2_fit,
                       "evaluations": len(f.coordinate), "search_stopped": f.stopped}
                      for t in further.turns for n, f in t.fits.items()]}
        entries["error_after_causes"] = feature_errors(tests, last.evaluations[name][fit.best_u])
    return entries


def unrefitted(stage: Stage, name: str) -> dict:
    """A stage's evaluations of `name` as run: a second stage's are stored with the held
    cause re-fitted to first order (FirstOrderRefit), its shift at each taken off again."""
    if stage.refit is None:
        return stage.evaluations[name]
    shifts = stage.fits[name].held_shift
    return {u: np.asarray(f, dtype=float) - stage.refit.slope * shifts.get(u, 0.0)
            for u, f in stage.evaluations[name].items()}


def joint_correlation(tests, further: FurtherCauses, scale: float) -> dict:
    """The correlation of the two causes' coordinates at the joint fit, and their
    Gauss-Newton uncertainties (parameter units), from each cause's features' derivative in
    its own coordinate at its fit (selection.feature_slope over its last fit's runs);
    `scale` = max(1, chi^2 / dof) as for every uncertainty."""
    measured = stack([t.values for t in tests])
    sigma = stack([t.sigma for t in tests])
    slopes, us = [], {}
    for name in further.causes:
        stage = further.last_fit(name)
        runs = unrefitted(stage, name)
        us[name] = stage.fits[name].u_fit
        slopes.append(feature_slope(sorted(runs), [runs[u] for u in sorted(runs)], us[name]))
    covariance = gauss_newton_covariance(slopes, measured, sigma, scale)
    if covariance is None:
        return {"rho": None, "widening": None, "sigma": None,
                "why": "the two causes' derivatives are parallel or zero"}
    rho = float(covariance[0, 1] / math.sqrt(covariance[0, 0] * covariance[1, 1]))
    sigma_units = {}
    for k, name in enumerate(further.causes):
        candidate = CANDIDATES[name]
        sigma_u = math.sqrt(covariance[k, k])
        sigma_units[name] = candidate.to_value(us[name]) * sigma_u if candidate.log \
            else sigma_u
    return {"rho": rho, "widening": 1.0 / math.sqrt(max(1.0 - rho ** 2, 1e-12)),
            "sigma": sigma_units, "why": ""}


def build_report(tests, baseline, chi2_base, fits, evaluations, cause,
                 reason, resolution, noise_note, error_before,
                 further: FurtherCauses | None = None, max_causes: int = 2,
                 base: dict | None = None) -> dict:
    parameters, extensions, after_by = extension_entries(tests, fits, evaluations)
    causes = causes_entries(tests, cause, parameters, further, max_causes)
    error_after = causes.pop("error_after_causes") or (
        after_by[cause] if cause != "none" else error_before)
    return {
        "cause": cause,
        **causes,
        "parameters": parameters,
        "error_before": error_before,
        "error_after": error_after,
        "gain": gains(error_before, error_after),
        "evidence": {
            "rule": ("misfit = sum of squared (simulated - measured) / sigma over every feature "
                     "of every test; an extension is significant when its fit lowers the misfit "
                     f"by at least {SIGNIFICANT_DELTA_CHI2} (chi-square, 1 degree of freedom, "
                     "p = 0.001; scaled down when the fit's misfit per degree of freedom "
                     "exceeds 1) and its leave-one-out misfit is below the baseline's; the "
                     "cause is the significant extension with the largest held-out gain"),
            "reason": reason, "noise": noise_note, "extensions": extensions,
            "baseline_misfit_per_test": {t.name: float(c) for t, c in zip(tests, chi2_base)},
            "features": list(FEATURES) + list(WAVE_KEYS),
        },
        "inertia_share_of_rate_effect": inertia_share(tests, baseline),
        "resolution": resolution,
        "baseline_model": baseline_model(base or {}),
        "tests": [{"test": t.name, "kind": t.kind, "strain_rate_per_s": t.rate,
                   "measured": dict(zip(list(FEATURES) + list(WAVE_KEYS), map(_num, t.values))),
                   "sigma": dict(zip(list(FEATURES) + list(WAVE_KEYS), map(_num, t.sigma))),
                   "baseline": dict(zip(list(FEATURES) + list(WAVE_KEYS), map(_num, b))),
                   "gauge_noise": t.gauge_noise,
                   "noise_bias": None if t.noise_bias is None else dict(zip(
                       list(FEATURES) + list(WAVE_KEYS), map(_num, t.noise_bias)))}
                  for t, b in zip(tests, baseline)],
    }


def baseline_model(base: dict) -> dict:
    """What the baseline model is: the paper's law at zero rate, and the baseline effects."""
    model = {"material": BASELINE_MATERIAL, "gc_J_m2": BASELINE_GC,
             "specimen_modulus_GPa": base.get("specimen_modulus", 500.0),
             "contact": "hertz, no interface compliance" if "contact_compliance" not in base
             else f"hertz, interface compliance {base['contact_compliance']:g} "
                  f"{EFFECTS['contact_compliance'].unit}",
             "bar_dispersion": False if "bar_dispersion" not in base
             else f"{base['bar_dispersion']:g} {EFFECTS['bar_dispersion'].unit}",
             "effects": dict(base)}
    return model


def _num(v):
    v = float(v)
    return v if math.isfinite(v) else None
