"""Analytic synthetic SHPB tests in the measured-data format.

The specimen response is *chosen* (interface forces and specimen strain as closed-form
functions of time) and the bar waves are derived from it with the same 1D theory the
reduction inverts, so every reduced quantity has an exact expected value:

    eps_i_face(t) = -amplitude sin(pi (t - t_face)/T)         on 0 <= t - t_face <= T
    P1(t) = (1 + imbalance) F(t - t_face),  P2(t) = (1 - imbalance) F(t - t_face - delay)
    eps_r_face = -P1/(AE) - eps_i_face,      eps_t_face = -P2/(AE)    (Eq. 2.1 inverted)
    incident gauge:    eps_i_face(t + a_i/c0) + eps_r_face(t - a_i/c0)
    transmitted gauge: eps_t_face(t - a_t/c0)

F rises as a quarter sine to the peak force at ``time_to_peak_s`` (the force that gives
``peak_stress_MPa`` through Eq. 2.3) and then decays as a half Gaussian, like the load
drop at fracture. The specimen strain grows linearly at ``strain_rate_per_s`` until
``time_to_peak_s`` and then ``post_peak_strain_rate_factor`` times faster (crack
opening under the gauge).

What a lab record has on top, each optional: the second passage of the waves
(``second_passage_fraction``: the incident-gauge record repeats, scaled, 2L/c0 after the
first pass, and the transmitted wave comes back inverted from the free far end of its bar),
a transmitted bar unlike the incident one (``transmitted_bar_*``) and Pochhammer-Chree
dispersion (``dispersive_bars``, with ``bar_poisson_ratio``): the incident pulse is the
half sine at its gauge and disperses on its way to the specimen, the reflected and
transmitted waves disperse on their way from it to the gauges. The interface forces, the
stress and the strain rate stay the closed forms above in every case.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Optional, Tuple

import numpy as np
from scipy.optimize import minimize_scalar

from . import jsonio
from .data import GAUGES_FILE, TEST_FILE, ShpbTest, TestSetup, write_test
from .errors import PeriShpbError
from .waves import bar_area, bar_wave_speed

TRUTH_FILE = "synthetic_truth.json"

# One line per SyntheticSpec field, used for the ``peri-shpb synth`` help.
FIELD_HELP = {
    "bar_youngs_modulus_Pa": "Young's modulus E of the bars (Pa)",
    "bar_density_kg_m3": "density of the bars (kg/m^3)",
    "bar_diameter_m": "diameter of the bars (m)",
    "specimen_diameter_m": "disc diameter D (m)",
    "specimen_thickness_m": "disc thickness B (m)",
    "incident_gauge_distance_m": "incident gauge to specimen face (m)",
    "transmitted_gauge_distance_m": "transmitted gauge to specimen face (m)",
    "incident_amplitude": "magnitude of the compressive half-sine incident strain (-)",
    "pulse_duration_s": "length of the half-sine incident pulse (s)",
    "incident_gauge_arrival_s": "foot of the incident pulse at the incident gauge (s)",
    "peak_stress_MPa": "peak splitting tensile stress (MPa)",
    "time_to_peak_s": "time from incident arrival at the specimen to peak load (s)",
    "post_peak_decay_s": "Gaussian decay time of the load after the peak (s)",
    "strain_rate_per_s": "specimen strain rate before the peak (1/s)",
    "post_peak_strain_rate_factor": "specimen strain rate after the peak / before (-)",
    "force_imbalance": "f in P1 = (1+f) F, P2 = (1-f) F (-)",
    "transmitted_delay_s": "delay of P2 behind P1 (s)",
    "sample_interval_s": "sampling interval of the record (s)",
    "record_duration_s": "record length (s); default: long enough for all waves",
    "noise_std": "standard deviation of white noise added to every gauge (strain)",
    "gauge_offsets": "zero offsets of the incident, transmitted, specimen gauges (strain)",
    "seed": "random seed of the noise",
    "nominal_strain_rate_per_s": "strain_rate_per_s to write into test.json (1/s)",
    "second_passage_fraction": "amplitude of the waves' second passage, 2L/c0 later, relative "
                               "to the first (0: none)",
    "incident_bar_length_m": "incident bar length L (m), for the second passage",
    "transmitted_bar_length_m": "transmitted bar length (m), for the second passage",
    "transmitted_bar_youngs_modulus_Pa": "Young's modulus of the transmitted bar, if not the "
                                         "incident bar's (Pa)",
    "transmitted_bar_density_kg_m3": "density of the transmitted bar, if not the incident "
                                     "bar's (kg/m^3)",
    "transmitted_bar_diameter_m": "diameter of the transmitted bar, if not the incident bar's (m)",
    "bar_poisson_ratio": "Poisson's ratio of the bars, written to test.json (-)",
    "dispersive_bars": "1: the bar waves disperse (Pochhammer-Chree, bar_poisson_ratio)",
}


@dataclass(frozen=True)
class SyntheticSpec:
    """Parameters of a synthetic test. Defaults follow the study (steel bars, 19 mm,
    10 mm x 5 mm ZrB2-SiC disc, about 50 1/s and 400 MPa)."""

    bar_youngs_modulus_Pa: float = 190e9
    bar_density_kg_m3: float = 7850.0
    bar_diameter_m: float = 0.019
    specimen_diameter_m: float = 0.010
    specimen_thickness_m: float = 0.005
    incident_gauge_distance_m: float = 0.6
    transmitted_gauge_distance_m: float = 0.3
    incident_amplitude: float = 1.0e-3        # magnitude of the compressive incident strain
    pulse_duration_s: float = 150e-6          # half-sine length
    incident_gauge_arrival_s: float = 20e-6   # pulse foot at the incident gauge (record t=0)
    peak_stress_MPa: float = 400.0
    time_to_peak_s: float = 40e-6             # from incident arrival at the specimen face
    post_peak_decay_s: float = 15e-6
    strain_rate_per_s: float = 50.0
    post_peak_strain_rate_factor: float = 3.0
    force_imbalance: float = 0.0              # P1 = (1+f) F, P2 = (1-f) F
    transmitted_delay_s: float = 0.0          # P2 lags P1 by this time
    sample_interval_s: float = 0.1e-6         # 10 MS/s, a usual SHPB digitiser
    record_duration_s: Optional[float] = None  # default: long enough for all waves
    noise_std: float = 0.0                    # white noise on every gauge, strain
    gauge_offsets: Tuple[float, float, float] = (0.0, 0.0, 0.0)  # zero offsets, strain
    seed: int = 0
    nominal_strain_rate_per_s: Optional[float] = None  # copied into test.json if given
    second_passage_fraction: float = 0.0      # second pass of the waves, 2L/c0 later
    incident_bar_length_m: float = 1.2
    transmitted_bar_length_m: float = 1.2
    transmitted_bar_youngs_modulus_Pa: Optional[float] = None   # None: the incident bar's
    transmitted_bar_density_kg_m3: Optional[float] = None
    transmitted_bar_diameter_m: Optional[float] = None
    bar_poisson_ratio: Optional[float] = None  # written into test.json if given
    dispersive_bars: int = 0                  # 1: Pochhammer-Chree dispersion of the waves

    def __post_init__(self):
        positive = ("bar_youngs_modulus_Pa", "bar_density_kg_m3", "bar_diameter_m",
                    "specimen_diameter_m", "specimen_thickness_m", "incident_amplitude",
                    "pulse_duration_s", "time_to_peak_s", "post_peak_decay_s",
                    "sample_interval_s")
        non_negative = ("incident_gauge_distance_m", "transmitted_gauge_distance_m",
                        "incident_gauge_arrival_s", "noise_std", "post_peak_strain_rate_factor")
        for name in positive:
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)!r}")
        for name in non_negative:
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"{name} must not be negative, got {getattr(self, name)!r}")
        if not abs(self.force_imbalance) < 1.0:
            raise ValueError("force_imbalance must be between -1 and 1")
        for name in ("transmitted_bar_youngs_modulus_Pa", "transmitted_bar_density_kg_m3",
                     "transmitted_bar_diameter_m"):
            if getattr(self, name) is not None and not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)!r}")
        if self.bar_poisson_ratio is not None and not -1.0 < self.bar_poisson_ratio < 0.5:
            raise ValueError(f"bar_poisson_ratio must lie in (-1, 0.5), got "
                             f"{self.bar_poisson_ratio!r}")
        if self.dispersive_bars not in (0, 1):
            raise ValueError("dispersive_bars is 0 or 1")
        if self.dispersive_bars and self.bar_poisson_ratio is None:
            raise ValueError("dispersive_bars needs bar_poisson_ratio")
        if not 0.0 <= self.second_passage_fraction <= 1.0:
            raise ValueError("second_passage_fraction must be between 0 and 1")
        if self.second_passage_fraction > 0.0:
            # the first reflection must have passed the incident gauge before the second
            # incident pass reaches it, and the transmitted gauge must lie on its bar
            shortest = (self.incident_gauge_distance_m
                        + 0.5 * self.wave_speed_m_s * self.pulse_duration_s)
            if not self.incident_bar_length_m > shortest:
                raise ValueError(f"incident_bar_length_m must exceed {shortest:g} m (gauge "
                                 "distance + c0 T/2) for the second passage to follow the first")
            if not self.transmitted_bar_length_m > self.transmitted_gauge_distance_m:
                raise ValueError("transmitted_bar_length_m must exceed "
                                 "transmitted_gauge_distance_m")

    @property
    def transmitted_bar(self):
        """(E, rho, d) of the transmitted bar."""
        return tuple(getattr(self, f"bar_{p}") if getattr(self, f"transmitted_bar_{p}") is None
                     else getattr(self, f"transmitted_bar_{p}")
                     for p in ("youngs_modulus_Pa", "density_kg_m3", "diameter_m"))

    @property
    def transmitted_wave_speed_m_s(self) -> float:
        youngs, density, _ = self.transmitted_bar
        return bar_wave_speed(youngs, density)

    @property
    def wave_speed_m_s(self) -> float:
        return bar_wave_speed(self.bar_youngs_modulus_Pa, self.bar_density_kg_m3)

    @property
    def face_arrival_s(self) -> float:
        """Foot of the incident wave at the specimen face (record clock)."""
        return self.incident_gauge_arrival_s + self.incident_gauge_distance_m / self.wave_speed_m_s

    @property
    def peak_force_N(self) -> float:
        """Force F reaches at its peak: Eq. 2.3 solved for P."""
        return (self.peak_stress_MPa * 1e6 * math.pi * self.specimen_diameter_m
                * self.specimen_thickness_m / 2.0)

    def duration_s(self) -> float:
        if self.record_duration_s is not None:
            return self.record_duration_s
        # Everything of interest happens at the faces within ~1.3 pulse lengths of the
        # arrival; the reflected and transmitted gauges see it up to max(a)/c0 later.
        longest_trip = max(self.incident_gauge_distance_m / self.wave_speed_m_s,
                           self.transmitted_gauge_distance_m / self.transmitted_wave_speed_m_s)
        duration = (self.face_arrival_s + 1.3 * self.pulse_duration_s + self.transmitted_delay_s
                    + longest_trip)
        if self.second_passage_fraction > 0.0:
            # up to the end of the second pass's reflection at the incident gauge
            duration = max(duration, self.incident_gauge_arrival_s + 1.3 * self.pulse_duration_s
                           + 2.0 * (self.incident_bar_length_m + self.incident_gauge_distance_m)
                           / self.wave_speed_m_s)
        return duration


@dataclass(frozen=True)
class SyntheticTruth:
    """The exact answers for a SyntheticSpec, as functions of record time."""

    spec: SyntheticSpec
    peak_time_s: float = field(init=False)
    peak_stress_MPa: float = field(init=False)

    def __post_init__(self):
        peak_time, peak_stress = self._locate_peak()
        object.__setattr__(self, "peak_time_s", peak_time)
        object.__setattr__(self, "peak_stress_MPa", peak_stress)

    # -- specimen response at the faces
    def _force_shape(self, since_arrival):
        s = self.spec
        t = np.asarray(since_arrival, dtype=float)
        rising = s.peak_force_N * np.sin(0.5 * math.pi * np.clip(t, 0.0, None) / s.time_to_peak_s)
        after_peak = (t - s.time_to_peak_s) / s.post_peak_decay_s
        falling = s.peak_force_N * np.exp(-0.5 * after_peak ** 2)
        return np.where(t < 0.0, 0.0, np.where(t <= s.time_to_peak_s, rising, falling))

    def p1(self, time_s):
        return (1.0 + self.spec.force_imbalance) * self._force_shape(
            np.asarray(time_s) - self.spec.face_arrival_s)

    def p2(self, time_s):
        return (1.0 - self.spec.force_imbalance) * self._force_shape(
            np.asarray(time_s) - self.spec.face_arrival_s - self.spec.transmitted_delay_s)

    def load(self, time_s):
        return 0.5 * (self.p1(time_s) + self.p2(time_s))

    def stress_MPa(self, time_s):
        s = self.spec
        return 2.0 * self.load(time_s) / (math.pi * s.specimen_diameter_m
                                          * s.specimen_thickness_m) / 1e6

    def specimen_strain(self, time_s):
        s = self.spec
        t = np.clip(np.asarray(time_s, dtype=float) - s.face_arrival_s, 0.0, None)
        linear_part = np.minimum(t, s.time_to_peak_s)
        after_peak = np.clip(t - s.time_to_peak_s, 0.0, None)
        return s.strain_rate_per_s * (linear_part + s.post_peak_strain_rate_factor * after_peak)

    # -- bar waves at the faces
    def incident_face(self, time_s):
        s = self.spec
        t = np.asarray(time_s, dtype=float) - s.face_arrival_s
        inside = (t >= 0.0) & (t <= s.pulse_duration_s)
        return np.where(inside, -s.incident_amplitude * np.sin(math.pi * t / s.pulse_duration_s),
                        0.0)

    def _axial_stiffness(self):
        return bar_area(self.spec.bar_diameter_m) * self.spec.bar_youngs_modulus_Pa

    def _transmitted_axial_stiffness(self):
        youngs, _, diameter = self.spec.transmitted_bar
        return bar_area(diameter) * youngs

    def reflected_face(self, time_s):
        """(Without dispersion: with it, the face waves are the dispersed ones.)"""
        return -self.p1(time_s) / self._axial_stiffness() - self.incident_face(time_s)

    def transmitted_face(self, time_s):
        return -self.p2(time_s) / self._transmitted_axial_stiffness()

    # -- scalar answers
    @property
    def strain_rate_per_s(self) -> float:
        return self.spec.strain_rate_per_s

    @property
    def time_to_peak_s(self) -> float:
        return self.peak_time_s - self.spec.face_arrival_s

    def _locate_peak(self):
        s = self.spec
        start = s.face_arrival_s
        end = start + s.time_to_peak_s + abs(s.transmitted_delay_s) + 6.0 * s.post_peak_decay_s
        dense = np.linspace(start, end, 20001)
        i = int(np.argmax(self.stress_MPa(dense)))
        lo, hi = dense[max(i - 1, 0)], dense[min(i + 1, dense.size - 1)]
        best = minimize_scalar(lambda t: -float(self.stress_MPa(t)), bounds=(lo, hi),
                               method="bounded", options={"xatol": 1e-13})
        return float(best.x), float(-best.fun)

    def to_json_dict(self) -> dict:
        return {
            "spec": asdict(self.spec),
            "face_arrival_s": self.spec.face_arrival_s,
            "peak_stress_MPa": self.peak_stress_MPa,
            "peak_time_s": self.peak_time_s,
            "time_to_peak_s": self.time_to_peak_s,
            "strain_rate_per_s": self.strain_rate_per_s,
        }


def _first_pass(spec: SyntheticSpec, truth: SyntheticTruth, time_s):
    """The three gauge records of the first passage of the waves."""
    delay_i = spec.incident_gauge_distance_m / spec.wave_speed_m_s
    delay_t = spec.transmitted_gauge_distance_m / spec.transmitted_wave_speed_m_s
    if not spec.dispersive_bars:
        incident = truth.incident_face(time_s + delay_i) + truth.reflected_face(time_s - delay_i)
        transmitted = truth.transmitted_face(time_s - delay_t)
        return incident, transmitted, truth.specimen_strain(time_s)
    from .dispersion import FORWARD, PochhammerChreeDispersion

    steps = np.diff(time_s)
    if time_s.size < 2 or np.ptp(steps) > 1e-9 * steps.mean():
        raise ValueError("dispersive_bars needs a uniform time grid")
    dt = float(steps.mean())
    nu = spec.bar_poisson_ratio
    bar_i = PochhammerChreeDispersion(nu, 0.5 * spec.bar_diameter_m, spec.wave_speed_m_s)
    _, _, diameter_t = spec.transmitted_bar
    bar_t = PochhammerChreeDispersion(nu, 0.5 * diameter_t, spec.transmitted_wave_speed_m_s)
    a_i, a_t = spec.incident_gauge_distance_m, spec.transmitted_gauge_distance_m
    # The half sine passes the incident gauge undispersed and reaches the face dispersed over
    # a_i (sample j of `at_face` is the face wave at t_j + delay_i); P1 is the closed form, so
    # the reflected face wave is what is left, and it disperses on its way to the gauge.
    at_gauge = truth.incident_face(time_s + delay_i)
    at_face = bar_i.propagate(at_gauge, dt, a_i, FORWARD)
    reflected_face = (-truth.p1(time_s - delay_i) / truth._axial_stiffness()
                      - np.interp(time_s - 2.0 * delay_i, time_s, at_face, left=0.0))
    incident = at_gauge + bar_i.propagate(reflected_face, dt, a_i, FORWARD)
    transmitted = bar_t.propagate(truth.transmitted_face(time_s - delay_t), dt, a_t, FORWARD)
    return incident, transmitted, truth.specimen_strain(time_s)


def gauge_signals(spec: SyntheticSpec, time_s):
    """The three noise-free gauge records (incident, transmitted, specimen) at ``time_s``."""
    truth = SyntheticTruth(spec)
    time_s = np.asarray(time_s, dtype=float)
    incident, transmitted, specimen = _first_pass(spec, truth, time_s)
    if spec.second_passage_fraction > 0.0:
        # The reflected wave comes back from the striker end as a second incident pass (and
        # reflects again), 2L/c0 after the first; the transmitted wave returns inverted from
        # the free far end of its bar. Shifted copies of the first pass, scaled.
        f = spec.second_passage_fraction
        round_trip_i = 2.0 * spec.incident_bar_length_m / spec.wave_speed_m_s
        back_t = (2.0 * (spec.transmitted_bar_length_m - spec.transmitted_gauge_distance_m)
                  / spec.transmitted_wave_speed_m_s)
        incident = incident + f * np.interp(time_s - round_trip_i, time_s, incident, left=0.0)
        transmitted = transmitted - f * np.interp(time_s - back_t, time_s, transmitted,
                                                  left=0.0)
    return incident, transmitted, specimen


def make_synthetic_test(spec: Optional[SyntheticSpec] = None):
    """Build an in-memory synthetic test; returns (ShpbTest, SyntheticTruth)."""
    spec = spec or SyntheticSpec()
    samples = int(math.floor(spec.duration_s() / spec.sample_interval_s)) + 1
    time_s = np.arange(samples) * spec.sample_interval_s
    signals = np.array(gauge_signals(spec, time_s))
    signals += np.asarray(spec.gauge_offsets, dtype=float)[:, None]
    if spec.noise_std > 0.0:
        signals += np.random.default_rng(spec.seed).normal(0.0, spec.noise_std, signals.shape)
    setup = TestSetup(
        specimen_diameter_m=spec.specimen_diameter_m,
        specimen_thickness_m=spec.specimen_thickness_m,
        bar_youngs_modulus_Pa=spec.bar_youngs_modulus_Pa,
        bar_density_kg_m3=spec.bar_density_kg_m3,
        bar_diameter_m=spec.bar_diameter_m,
        incident_gauge_distance_m=spec.incident_gauge_distance_m,
        transmitted_gauge_distance_m=spec.transmitted_gauge_distance_m,
        strain_rate_per_s=spec.nominal_strain_rate_per_s,
        bar_poisson_ratio=spec.bar_poisson_ratio,
        transmitted_bar_youngs_modulus_Pa=spec.transmitted_bar_youngs_modulus_Pa,
        transmitted_bar_density_kg_m3=spec.transmitted_bar_density_kg_m3,
        transmitted_bar_diameter_m=spec.transmitted_bar_diameter_m,
    )
    test = ShpbTest(setup=setup, time_s=time_s, incident_bar_strain=signals[0],
                    transmitted_bar_strain=signals[1], specimen_strain=signals[2])
    return test, SyntheticTruth(spec)


def write_synthetic_test(directory, spec: Optional[SyntheticSpec] = None,
                         overwrite: bool = False) -> SyntheticTruth:
    """Write a synthetic test directory (plus synthetic_truth.json); returns the truth."""
    directory = Path(directory)
    existing = [name for name in (GAUGES_FILE, TEST_FILE) if (directory / name).exists()]
    if existing and not overwrite:
        raise PeriShpbError(f"{directory / existing[0]}: already exists (use overwrite/--force)")
    test, truth = make_synthetic_test(spec)
    write_test(directory, test)
    (directory / TRUTH_FILE).write_text(jsonio.dumps(truth.to_json_dict(), indent=2) + "\n",
                                        encoding="utf-8")
    return truth
