"""``peri-shpb simulate``: the dynamic Brazilian-disc test of the paper in LAMMPS, with the
pulse amplitude chosen so that the specimen gauge sees a target strain rate.

A run is examples/shpb/in.shpb at one resolution; its bar and specimen gauge records are
read as a test (rundir.load_run, as `reduce` reads a run directory) and reduced exactly as a
lab test would be; the final directory also holds the test in the measured-data format
(gauges.csv + test.json, see doc/data_format.rst). The amplitude is found by a secant iteration on
log(rate) against log(amplitude), reusing every run.
"""

from __future__ import annotations

import math
import re
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import jsonio
from .data import ShpbTest, TestSetup, load_test, write_test
from .effects import BASELINE_GC, BASELINE_MATERIAL, EFFECTS, clash  # noqa: F401 (re-exported)
from .rundir import load_run, read_bar_record
from .errors import PeriShpbError
from .lammps import run_deck
from .rate_match import plausible_rate
from .reduce import ReductionOptions, reduce_test, summary_dict, write_reduction
from .resources import examples_dir


def deck_path() -> Path:
    """examples/shpb/in.shpb, the deck of simulate (found by resources.data_root)."""
    return examples_dir() / "shpb" / "in.shpb"


def include_path() -> Path:
    """examples/brazil/brazil.include, the deck the per-rate decks and in.shpb include."""
    return examples_dir() / "brazil" / "brazil.include"


def __getattr__(name):
    # DECK and INCLUDE were module constants: found when asked for, not at import
    if name == "DECK":
        return deck_path()
    if name == "INCLUDE":
        return include_path()
    raise AttributeError(name)

# particle spacing (m) of the disc, shared with `study`. At the default horizon of 1.2 mm they
# are m = 3, 4 and 5 spacings to the horizon (quick, default, fine; 6 357, 14 909 and 28 581
# particles). The study's calibrated G_c is converged in the grid from m = 4 on, at whole m
# (doc/study.rst). paper and paper-fine are whole configurations (CONFIGURATIONS).
SPECIMEN_VOLUME_M3 = math.pi * 0.005 ** 2 * 0.005
# The paper's discretisation (its section 3.2): 120 000 elements over the disc, a horizon of
# 1.01 element diagonals (0.260 mm; m = 1.75 spacings)
PAPER_ELEMENTS = 120000
PAPER_SPACING_M = (SPECIMEN_VOLUME_M3 / PAPER_ELEMENTS) ** (1 / 3)
PAPER_HORIZON_M = 1.01 * math.sqrt(3.0) * PAPER_SPACING_M
RESOLUTIONS = {"quick": 4e-4, "default": 3e-4, "fine": 2.4e-4, "paper": PAPER_SPACING_M,
               "paper-fine": PAPER_HORIZON_M / 2.5}

# the horizon held fixed under refinement (m); None anywhere below means 3 spacings, the
# horizon of the original model, which moves with the grid (--horizon 3dx)
DEFAULT_HORIZON_M = 1.2e-3

# Resolutions that are a whole discretisation: their own horizon and fix peri/dg keywords
# (the quadrature and surface correction; doc/fix_peri_dg.rst). A family of 1.75 spacings
# holds 26 partners with all-in/all-out volumes, whose bulk stiffness is 25% above the
# continuum's (sum |xi| V over the family against pi delta^4); partial volumes and the
# isotropic correction give the continuum's stiffness at any ratio (doc/study.rst measures
# it). paper-fine is the paper's horizon at 2.5 spacings (357 161 particles, 19.7 M bonds;
# 3 spacings would be about 605 000 and 120 M bonds): is the paper's discretisation
# converged?
PAPER_DG = "quadrature gauss 3 correction isotropic"
CONFIGURATIONS = {"paper": dict(horizon=PAPER_HORIZON_M, dg=PAPER_DG),
                  "paper-fine": dict(horizon=PAPER_HORIZON_M, dg=PAPER_DG)}
# the horizon argument's default: the resolution's own horizon if it has one, else
# DEFAULT_HORIZON_M
RESOLUTION_HORIZON = "resolution"


def resolve_horizon(resolution: str, horizon):
    """The horizon a run uses (m; None: 3 spacings): `horizon`, unless it is
    RESOLUTION_HORIZON, the resolution's own horizon (CONFIGURATIONS) or DEFAULT_HORIZON_M."""
    if isinstance(horizon, str) and horizon == RESOLUTION_HORIZON:
        return CONFIGURATIONS.get(resolution, {}).get("horizon", DEFAULT_HORIZON_M)
    return horizon


def configuration_dg(resolution: str) -> str:
    """fix peri/dg keywords of a resolution ('' for fix peri/dg's defaults)."""
    return CONFIGURATIONS.get(resolution, {}).get("dg", "")


BAR = dict(bar_youngs_modulus_Pa=190e9, bar_density_kg_m3=7850.0, bar_diameter_m=0.019)
SPECIMEN = dict(specimen_diameter_m=0.010, specimen_thickness_m=0.005)
GAUGE_DISTANCE_M = 0.6

# the baseline model that compare, diagnose and study measure the data against
# (BASELINE_MATERIAL, BASELINE_GC): the static material of potentials/ZrB2-SiC.peri,
# rate-independent G_c (K_IC = 4.68 MPa m^0.5, Eq 3.12); the effects that extend it are the
# registry of the effects package


# bar-specimen contacts a run can use (fix shpb/bar contact; doc/fix_shpb_bar.rst): Hertz's
# line contact on the disc's true surface (the default, independent of where lattice rows
# meet the bars), or the original penalty on particle centres
CONTACTS = ("hertz", "penalty")
DEFAULT_CONTACT = "hertz"


def horizon_of(dx: float, horizon: float | None) -> float:
    """The horizon in m of a discretisation (None: 3 spacings)."""
    return 3 * dx if horizon is None else horizon


def parse_horizon(text: str) -> float | None | str:
    """--horizon: a length in m, '3dx' for the original 3 spacings, or 'resolution' for the
    resolution's own (RESOLUTION_HORIZON)."""
    if str(text).strip().lower() == "3dx":
        return None
    if str(text).strip().lower() == RESOLUTION_HORIZON:
        return RESOLUTION_HORIZON
    try:
        return float(text)
    except ValueError:
        raise PeriShpbError(f"--horizon {text}: give the horizon in m (e.g. 1.2e-3), 3dx "
                            "(3 particle spacings) or resolution (the resolution's own)") \
            from None


def discretisation_variables(dx: float, horizon: float | None, contact: str,
                             resolution: str | None = None) -> dict:
    """brazil.include's variables of a discretisation: spacing, horizon (None: 3 dx, deck
    value 0), contact law, and a configuration's fix peri/dg keywords (`resolution`);
    checked, so that a bad value fails before any run."""
    if contact not in CONTACTS:
        raise PeriShpbError(f"unknown contact '{contact}': use {', '.join(CONTACTS)}")
    if horizon is not None:
        if not (isinstance(horizon, (int, float)) and math.isfinite(horizon)
                and 1e-5 <= horizon <= 5e-3):
            raise PeriShpbError(f"--horizon {horizon}: give the horizon in m, between 1e-5 "
                                "and 5e-3 (the disc is 10 mm across)")
        if horizon < 1.0 * dx:
            raise PeriShpbError(f"--horizon {horizon:g} m is below the spacing {dx:g} m: a "
                                "particle would have no bonds")
    variables = dict(dx=dx, horizon=0 if horizon is None else horizon, contact_law=contact)
    dg = configuration_dg(resolution) if resolution is not None else ""
    if dg:
        variables["dg"] = dg
    return variables


def lattice_variables(origin: tuple[float, float]) -> dict:
    """brazil.include's lattice_ox and lattice_oy for an origin (x, y) in spacings; the
    deck's default (0, 0) gives none, so a run at the origin is the run it always was."""
    try:
        ox, oy = (float(o) for o in origin)
    except (TypeError, ValueError):
        raise PeriShpbError(f"lattice origin {origin!r}: give two numbers (x, y), in "
                            "spacings") from None
    for name, o in (("x", ox), ("y", oy)):
        if not (math.isfinite(o) and 0.0 <= o < 1.0):
            raise PeriShpbError(f"lattice origin {name} = {o:g}: give it in spacings, "
                                "0 <= o < 1 (a whole spacing is the same lattice)")
    return {k: v for k, v in (("lattice_ox", ox), ("lattice_oy", oy)) if v != 0.0}


def discretisation_tag(resolution: str, horizon: float | None, contact: str) -> str:
    """The name of a discretisation's run directory: the resolution, then what differs from
    its default (the resolution's own horizon, or DEFAULT_HORIZON_M; contact
    DEFAULT_CONTACT)."""
    tag = resolution
    own = resolve_horizon(resolution, RESOLUTION_HORIZON)
    if horizon is None:
        tag += "-h3dx"
    elif horizon != own:
        tag += f"-h{horizon * 1e3:g}mm"
    if contact != DEFAULT_CONTACT:
        tag += f"-{contact}"
    return tag


# a spacing given as a number (in m) must lie within these: a 10 mm disc with 5 to 200
# particles across
SPACING_LIMITS_M = (5e-5, 2e-3)


def spacing(resolution: str) -> float:
    """The particle spacing of a resolution: one of the names of RESOLUTIONS, or a spacing in
    metres (e.g. '2.4e-4', for a convergence study at a fixed horizon); a clear error
    otherwise."""
    if resolution in RESOLUTIONS:
        return RESOLUTIONS[resolution]
    try:
        value = float(resolution)
    except (TypeError, ValueError):
        raise PeriShpbError(f"unknown resolution '{resolution}': use {', '.join(RESOLUTIONS)} "
                            "or a particle spacing in m") from None
    low, high = SPACING_LIMITS_M
    if not low <= value <= high:
        raise PeriShpbError(f"resolution {resolution}: a particle spacing in m must lie between "
                            f"{low:g} and {high:g} (a spacing in mm given for m?)")
    return value


def log_counts(log: str) -> tuple[int, int]:
    """Particles and bonds of a run, from its LAMMPS log."""
    return (int(re.search(r"Created (\d+) atoms", log).group(1)),
            int(re.search(r"fix peri/dg: (\d+) bonds", log).group(1)))


def reduce_run(workdir: Path, rate: float | None, into: Path | None = None,
               export: bool = False):
    """A finished run reduced like a lab test, read straight from the run's files
    (rundir.load_run, what `reduce RUNDIR` reads); the reduction (reduced.csv, summary.json)
    is written into `into` (default the run's directory), and with `export` the test in the
    measured-data format (gauges.csv + test.json) too. Returns the Reduction."""
    into = Path(into or workdir)
    test = load_run(Path(workdir), rate)
    reduction = reduce_test(test, ReductionOptions())
    if export:
        write_test(into, test)
    write_reduction(reduction, into)
    return reduction


def parse_effects(items) -> dict:
    """{name: value} from NAME=VALUE strings, checked against EFFECTS."""
    effects = {}
    for item in items or ():
        name, sep, text = str(item).partition("=")
        name = name.strip()
        if not sep or name not in EFFECTS:
            raise PeriShpbError(f"--effect '{item}': expected NAME=VALUE with NAME one of "
                                f"{', '.join(EFFECTS)}")
        try:
            value = float(text)
        except ValueError:
            raise PeriShpbError(f"--effect '{item}': '{text}' is not a number") from None
        effect = EFFECTS[name]
        if not (math.isfinite(value) and value > effect.lower):
            raise PeriShpbError(f"--effect {name}: the value must be "
                                f"{'>= 0' if effect.lower < 0 else '> 0'} ({effect.unit}), "
                                f"got {value:g}")
        if name in effects:
            raise PeriShpbError(f"--effect {name} given twice")
        effects[name] = value
    why = clash(effects)
    if why:
        raise PeriShpbError(f"--effect {why}")
    return effects


def effect_variables(effects: dict, dx: float) -> dict:
    return {EFFECTS[n].variable: EFFECTS[n].to_deck(v, dx) for n, v in effects.items()}


@dataclass
class RunResult:
    amplitude_Pa: float
    directory: Path
    summary: dict
    particles: int
    bonds: int
    wall_s: float


def read_bar_gauges(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Bar clock and strain of the first gauge of a fix shpb/bar output file."""
    _, time_s, strain = read_bar_record(Path(path))
    return time_s, strain


def assemble_test(workdir: Path, rate: float | None, stride: int = 5) -> ShpbTest:
    """The test of a run directory, on the bar clock (rundir.load_run)."""
    return load_run(Path(workdir), rate, stride)


def run_once(amplitude: float, resolution: str, rate: float, workdir: Path, nranks: int,
             duration: float, tmax: float, material: str, quiet: bool,
             effects: dict | None = None, horizon: float | None | str = RESOLUTION_HORIZON,
             contact: str = DEFAULT_CONTACT, fail_drop: float = 0.2) -> RunResult:
    dx = spacing(resolution)
    horizon = resolve_horizon(resolution, horizon)
    variables = dict(rate=rate, amp=amplitude, dur=duration, tmax=tmax, fail_drop=fail_drop,
                     material=material, include=include_path(),
                     **discretisation_variables(dx, horizon, contact, resolution),
                     **effect_variables(effects or {}, dx))
    log, wall = run_deck(deck_path(), workdir, variables, nranks=nranks,
                         label=f"amplitude {amplitude / 1e6:7.2f} MPa:", total_time=tmax,
                         quiet=quiet)
    shutil.copy(deck_path(), workdir / "in.shpb")
    shutil.copy(include_path(), workdir / "brazil.include")
    reduction = reduce_run(workdir, rate)
    particles, bonds = log_counts(log)
    return RunResult(amplitude, workdir, summary_dict(reduction), particles, bonds, wall)


# the pulse changes by at most this factor per tuning run; a strain rate far from the target
# (rate_match.plausible_rate) says nothing of the slope of the rate against the pulse
STEP_LIMIT = 2.0


def next_amplitude(history: list[RunResult], target: float) -> float:
    """The next pulse amplitude of a run history (next_pulse of its amplitudes and rates)."""
    return next_pulse([(r.amplitude_Pa, r.summary["strain_rate_per_s"]) for r in history],
                      target)


def next_pulse(points: list[tuple[float, float]], target: float) -> float:
    """Secant step on log(rate) = p log(amplitude) + q (a power law; p = 1 to start) through
    the last two (amplitude, strain rate) points, limited to a factor STEP_LIMIT per run: the
    simulated rate is not a smooth function of the pulse (a gauge crossed by a crack reads
    absurd rates), and an unlimited step from such a run sends the next pulse to a few MPa."""
    amplitude, rate = points[-1]
    if not (rate > 0 and math.isfinite(rate)):
        return amplitude * STEP_LIMIT

    slope = 1.0
    if len(points) > 1 and plausible_rate(rate, target) and plausible_rate(points[-2][1],
                                                                           target):
        prev_amplitude, prev_rate = points[-2]
        d_amp = math.log(amplitude / prev_amplitude)
        d_rate = math.log(rate / prev_rate)
        slope = d_rate / d_amp if d_amp != 0 and d_rate != 0 else 1.0
        slope = min(max(slope, 0.3), 3.0)
    factor = math.exp(math.log(target / rate) / slope)
    return amplitude * min(max(factor, 1 / STEP_LIMIT), STEP_LIMIT)


# the half-sine of a summary row (a table of peaks and rates, no measured pulse), in the
# study and in diagnose alike: long enough that the disc splits while the pulse still rises
# at every rate of Table 2. A 100 us pulse peaks before a tough disc at 13.48 1/s splits
# (G_c 980 J/m^2: peak 67 us after arrival, on the falling half), and its peak is then the
# pulse's, not the disc's: 17-26% below a 200 us pulse's at the same G_c and strain rate.
SUMMARY_PULSE_S = 200e-6


def default_tmax(duration: float, rate: float) -> float:
    """The specimen time a run at `rate` simulates unless told: failure comes at roughly a
    strain of 5e-4 in the disc, so allow for it and the rise, within the pulse."""
    return min(duration, 10e-6 + 3 * 5e-4 / rate)


def simulate(rate: float, out: Path, resolution: str = "default", nranks: int = 1,
             amplitude: float | None = None, duration: float = 100e-6,
             tmax: float | None = None, material: str = "ZrB2-SiC", tolerance: float = 0.02,
             max_runs: int = 6, quiet: bool = False, effects: dict | None = None,
             horizon: float | None | str = RESOLUTION_HORIZON,
             contact: str = DEFAULT_CONTACT, fail_drop: float = 0.2,
             accept=None) -> RunResult:
    """Run the test at `rate`, adjusting the pulse amplitude until the specimen gauge's strain
    rate is within `tolerance` of it (or, given `accept`, until accept(runs so far) is true;
    a run beyond `tolerance` is still an error); `out` ends up holding the final run in the
    measured-data format plus summary.json, the deck, the log and damage dumps. `effects` ({name: value},
    see EFFECTS) plant model extensions; the law of an rate_gc_* effect replaces the
    material's. `horizon` (m; None: 3 spacings; default the resolution's own) and `contact`
    (CONTACTS) complete the discretisation. A run ends once the splitting stress has fallen
    below `fail_drop` of its peak (brazil.include's fail_drop)."""
    dx = spacing(resolution)
    horizon = resolve_horizon(resolution, horizon)
    discretisation_variables(dx, horizon, contact)
    if rate <= 0:
        raise PeriShpbError("the target strain rate must be positive")
    tmax = tmax if tmax is not None else default_tmax(duration, rate)
    # first guess from the paper's loading (about 5 MPa of pulse per 1/s of strain rate)
    amp = amplitude if amplitude is not None else 5e6 * rate
    out = Path(out)
    runs_dir = out / "runs"
    history: list[RunResult] = []
    for k in range(max_runs):
        result = run_once(amp, resolution, rate, runs_dir / f"run{k + 1}", nranks, duration,
                          tmax, material, quiet, effects, horizon, contact, fail_drop)
        history.append(result)
        got = result.summary["strain_rate_per_s"]
        if not quiet:
            print(f"  run {k + 1}: amplitude {amp / 1e6:.2f} MPa -> strain rate {got:.3f} 1/s "
                  f"(target {rate:g}), peak {result.summary['peak_stress_MPa']:.1f} MPa, "
                  f"{result.wall_s:.0f} s", flush=True)
        done = accept(history) if accept is not None else abs(got / rate - 1) <= tolerance
        if done:
            break
        amp = next_amplitude(history, rate)
    best = min(history, key=lambda r: abs(r.summary["strain_rate_per_s"] / rate - 1))
    for item in best.directory.iterdir():
        target = out / item.name
        if item.is_file():
            shutil.copy(item, target)
    # DIR is a test in the measured-data format too, as a lab would hand it over
    write_test(out, load_run(best.directory, rate))
    info = dict(best.summary, resolution=resolution, particle_spacing_m=dx,
                horizon_m=horizon_of(dx, horizon), contact=contact,
                particles=best.particles, bonds=best.bonds, pulse_amplitude_Pa=best.amplitude_Pa,
                pulse_duration_s=duration, target_strain_rate_per_s=rate,
                effects={n: dict(value=v, unit=EFFECTS[n].unit)
                         for n, v in (effects or {}).items()},
                rate_within_tolerance=abs(best.summary["strain_rate_per_s"] / rate - 1) <= tolerance,
                runs=[dict(amplitude_Pa=r.amplitude_Pa, **r.summary, wall_s=r.wall_s)
                      for r in history])
    (out / "summary.json").write_text(jsonio.dumps(info, indent=2) + "\n")
    if not info["rate_within_tolerance"]:
        raise PeriShpbError(f"no amplitude within {max_runs} runs gave {rate:g} 1/s within "
                            f"{tolerance:.0%}; the closest is in {out}")
    return best


# --------------------------------------------------------------------------- a measured test


def check_matches_decks(setup: TestSetup, where: str):
    """The decks model the paper's set-up; a test on other bars or specimens needs its own."""
    expected = dict(BAR, **SPECIMEN)
    for key, value in expected.items():
        got = getattr(setup, key)
        if abs(got / value - 1) > 0.01:
            raise PeriShpbError(f"{where}: {key} is {got:g}, but the decks model {value:g} "
                                "(potentials/SHPB-bars.txt steel-19mm, a 10 x 5 mm disc); "
                                "edit examples/brazil/brazil.include for another set-up")


SMOOTHING_S = 1e-6


def measured_incident_pulse(test: ShpbTest, lead_s: float = 2e-6):
    """The incident wave of a measured test as a fix shpb/bar pulse table: (time from
    lead_s before its foot, compressive stress). It is the wave at the incident gauge; the
    bar carries it unchanged (without dispersion) to the specimen."""
    from .waves import bar_wave_speed, early_baseline, moving_average, separate_incident_reflected

    setup = test.setup
    c0 = bar_wave_speed(setup.bar_youngs_modulus_Pa, setup.bar_density_kg_m3)
    strain = test.incident_bar_strain - early_baseline(test.time_s, test.incident_bar_strain)
    separation = separate_incident_reflected(test.time_s, strain,
                                             setup.incident_gauge_distance_m, c0)
    start = separation.foot.foot_time_s - lead_s
    keep = (test.time_s >= start) & (test.time_s < separation.split_time_s)
    time = test.time_s[keep] - start
    # The gauge's electrical noise is not part of the mechanical wave: driven into the bar it
    # would shake a weak disc (1% of the incident wave is a quarter of the load at which
    # the baseline disc splits). A moving average over SMOOTHING_S removes it and leaves a
    # pulse of tens of microseconds as it was.
    stress = moving_average(time, -setup.bar_youngs_modulus_Pa * separation.incident[keep],
                            SMOOTHING_S)
    return time, stress, separation.pulse_duration_s


def waveform_residuals(measured, simulated) -> dict:
    """RMS differences of the interface waves (reflected, transmitted) and of the splitting
    stress, measured against simulated, on the measured grid from the incident arrival;
    relative to the measured incident peak and the measured peak stress."""
    def rel_time(red):
        return red.time_s - red.incident_arrival_s

    t = rel_time(measured)
    span = (t >= 0) & (t <= min(rel_time(simulated)[-1], t[-1]))
    scale = np.max(np.abs(measured.incident_strain))
    out = {}
    for name in ("incident", "reflected", "transmitted"):
        sim = np.interp(t[span], rel_time(simulated), getattr(simulated, f"{name}_strain"))
        diff = sim - getattr(measured, f"{name}_strain")[span]
        out[f"{name}_rms_rel"] = float(np.sqrt(np.mean(diff ** 2)) / scale)
    sim = np.interp(t[span], rel_time(simulated), simulated.stress_MPa)
    out["stress_rms_rel"] = float(np.sqrt(np.mean((sim - measured.stress_MPa[span]) ** 2))
                                  / measured.peak_stress_MPa)
    return out


def simulate_measured(test_dir: Path, out: Path, resolution: str = "default", nranks: int = 1,
                      material: str = BASELINE_MATERIAL, rate: float | None = None,
                      effects: dict | None = None, quiet: bool = False,
                      tpost: float = 0.0, tmax: float | None = None,
                      tmin: float = 0.0, horizon: float | None | str = RESOLUTION_HORIZON,
                      contact: str = DEFAULT_CONTACT,
                      lattice_origin: tuple[float, float] = (0.0, 0.0)) -> dict:
    """One run of a measured test, driven by its own incident wave: OUT gets the simulated
    test in the measured-data format and comparison.json (features of both, waveform
    residuals). The run stops `tpost` after the disc has failed (but not before `tmin`), or
    `tmax` of specimen time after the pulse reaches it (default: when the pulse is over).
    `lattice_origin` (x, y, in spacings, each in [0, 1)) moves the lattice against the
    disc: a replicate of the same test that differs only in an arbitrary choice."""
    dx = spacing(resolution)
    horizon = resolve_horizon(resolution, horizon)
    discretisation = discretisation_variables(dx, horizon, contact, resolution)
    discretisation.update(lattice_variables(lattice_origin))
    measured_test = load_test(test_dir)
    check_matches_decks(measured_test.setup, str(Path(test_dir) / "test.json"))
    measured = reduce_test(measured_test, ReductionOptions())
    rate = rate or measured_test.setup.strain_rate_per_s or measured.strain_rate_per_s
    time, stress, duration = measured_incident_pulse(measured_test)
    out = Path(out)
    workdir = out / "run"
    workdir.mkdir(parents=True, exist_ok=True)
    pulse_file = (workdir / "pulse.txt").resolve()   # LAMMPS runs in workdir
    np.savetxt(pulse_file, np.column_stack([time, stress]), fmt="%.9e",
               header=f"incident wave of {test_dir}: time (s), compressive stress (Pa)")
    # the table is the wave at the incident gauge: with bar dispersion the specimen gets it
    # dispersed over the gauge distance only (fix shpb/bar pulse_at)
    tmax = time[-1] if tmax is None else min(tmax, time[-1])
    variables = dict(**discretisation, rate=rate, pulse_file=pulse_file, pulse_table=1, tmax=tmax,
                     tmin=min(tmin, tmax), tpost=tpost, material=material, include=include_path(),
                     pulse_at=measured_test.setup.incident_gauge_distance_m,
                     **effect_variables(effects or {}, dx))
    log, wall = run_deck(deck_path(), workdir, variables, nranks=nranks, label="measured pulse:",
                         total_time=tmax, quiet=quiet)
    simulated = reduce_run(workdir, rate, into=out, export=True)
    from .features import features

    comparison = {"measured": summary_dict(measured), "simulated": summary_dict(simulated),
                  "features": {"measured": features(measured),
                               "simulated": features(simulated)},
                  "residuals": waveform_residuals(measured, simulated),
                  "strain_rate_of_gc_law_per_s": rate, "material": material,
                  "effects": effects or {}, "resolution": resolution,
                  "horizon_m": horizon_of(dx, horizon), "contact": contact, "wall_s": wall,
                  "pulse_duration_s": duration, "lattice_origin": list(lattice_origin)}
    (out / "comparison.json").write_text(jsonio.dumps(comparison, indent=2) + "\n")
    return comparison
