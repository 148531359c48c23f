"""``peri-shpb study``: the paper's ZrB2-SiC study, end to end (doc/study.rst).

For every test of a tests.csv (strain rate, measured peak splitting stress), the dynamic
Brazilian-disc deck examples/brazil/in.brazil_<rate> is run in LAMMPS and reduced like a
lab test. The stages:

1. baseline: G_c = 43.80 J/m^2 at every rate; the pulse amplitude is tuned (secant) until
   the specimen gauge sees the test's strain rate within RATE_TOL;
2. inversion: per test, the rate-independent G_c and the pulse amplitude that give both the
   measured peak (within PEAK_TOL) and the test's strain rate: a two-unknown Broyden
   iteration on (log amplitude, log G_c) started from the baseline runs;
3. fit of G_dc = a rate + b to the inverted values (least squares, standard errors);
4. re-simulation with the fitted law, and leave-one-out predictions (law fitted on the
   other tests), each run with the test's own pulse;
5. figures, fracture measures, DIR/report.md and DIR/study.json (study_report.py).

Every run lives in DIR/runs/<resolution>/<rate>/<stage>-<amplitude>-<G_c>/ and is reused when its
result.json exists, so an interrupted study resumes where it stopped. Runs of different
tests go in parallel (one LAMMPS per `ranks` cores).
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
import re
import shutil
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from . import jsonio
from .data import check_summary_rates, load_summary
from .errors import PeriShpbError
from .lammps import run_deck
from .reduce import summary_dict
from .resources import examples_dir
from .simulate import (BASELINE_GC, DEFAULT_CONTACT, DEFAULT_HORIZON_M,  # noqa: F401
                       PAPER_HORIZON_M, RESOLUTION_HORIZON, SUMMARY_PULSE_S,
                       discretisation_tag, discretisation_variables, horizon_of, log_counts,
                       next_pulse, reduce_run, resolve_horizon, spacing)


def deck_dir() -> Path:
    """examples/brazil: the per-rate decks and their include (resources.data_root)."""
    return examples_dir() / "brazil"


def default_data() -> Path:
    """The paper's Table 2, examples/brazil/data/tests.csv."""
    return deck_dir() / "data" / "tests.csv"


def __getattr__(name):
    # DECK_DIR, INCLUDE and DEFAULT_DATA were module constants: found when asked for
    if name == "DECK_DIR":
        return deck_dir()
    if name == "INCLUDE":
        return deck_dir() / "brazil.include"
    if name == "DEFAULT_DATA":
        return default_data()
    raise AttributeError(name)


EQ_4_1 = (27.13, 43.80)              # the paper's fitted law G_dc = a rate + b
PULSE_DURATION_S = SUMMARY_PULSE_S   # half-sine; the peak comes on its rising half
PEAK_TOL = 0.01
RATE_TOL = 0.03                      # the simulated gauge rate scatters by about 2%
MAX_RUNS = 10                        # inversion runs per test
SPECIMEN_E_PA, SPECIMEN_NU = 500e9, 0.25
SOUND_SPEED = math.sqrt(500e9 / 4750.0)
CFL = 0.5                            # brazil.include's default time step, dx/c0 units
DUMP_INTERVAL_S = 1e-6               # damage dumps of the fitted-law runs
POST_FAILURE_S = 10e-6               # fitted-law runs go on after failure: the crack runs through


@dataclass
class StudyTest:
    rate: float
    peak_MPa: float
    label: str
    paper_peak_MPa: float | None = None


def load_study_tests(csv_path: Path, rates: list[float] | None = None) -> list[StudyTest]:
    """The tests of a tests.csv, optionally only those at `rates` (matched to 0.1%)."""
    summary = load_summary(csv_path)
    check_summary_rates(summary, "the study")
    paper = {}
    with open(csv_path, newline="", encoding="utf-8-sig") as handle:
        for row in csv.DictReader(handle):
            value = (row.get("paper_simulated_peak_MPa") or "").strip()
            if value:
                paper[float(row["strain_rate_per_s"])] = float(value)
    tests = [StudyTest(float(r), float(p), f"{r:g}", paper.get(float(r)))
             for r, p in zip(summary.strain_rate_per_s, summary.peak_stress_MPa)]
    if rates:
        chosen = []
        for rate in rates:
            match = [t for t in tests if abs(t.rate / rate - 1) < 1e-3]
            if not match:
                raise PeriShpbError(f"no test at {rate:g} 1/s in {csv_path} (it has "
                                    f"{', '.join(t.label for t in tests)})")
            chosen.append(match[0])
        tests = chosen
    return sorted(tests, key=lambda t: t.rate)


def deck_for(rate: float) -> tuple[Path, dict]:
    """The per-rate deck of examples/brazil, or the shared include for any other rate."""
    include = deck_dir() / "brazil.include"
    deck = deck_dir() / f"in.brazil_{rate:g}"
    if deck.exists():
        return deck, {"include": include}
    return include, {"rate": rate}


def time_to_peak_estimate(test: StudyTest) -> float:
    """Elastic estimate: the centre strain at the peak is sigma (1 + 3 nu) / E."""
    return test.peak_MPa * 1e6 * (1 + 3 * SPECIMEN_NU) / (SPECIMEN_E_PA * test.rate)


def numbers(line: str):
    try:
        return [float(v) for v in line.split()]
    except ValueError:
        return None


def fmt(value: float) -> str:
    return f"{value:.6g}"


class Progress:
    """One line per finished run, with the study's overall count and elapsed time."""

    def __init__(self, quiet: bool = False):
        self.quiet = quiet
        self.lock = threading.Lock()
        self.done = self.reused = 0
        self.start = time.time()
        self.stage = ""
        self.expected = self.stage_done = 0

    def begin_stage(self, name: str, expected_runs: int):
        self.stage, self.expected, self.stage_done = name, expected_runs, 0
        self.say(f"== {name} (about {expected_runs} runs)")

    def say(self, text: str):
        if not self.quiet:
            with self.lock:
                print(text, flush=True)

    def run_finished(self, text: str, reused: bool):
        with self.lock:
            self.done += 1
            self.reused += reused
            self.stage_done += 1
            elapsed = time.time() - self.start
            if not self.quiet:
                print(f"  [{self.stage} {self.stage_done}/~{self.expected} | study "
                      f"{elapsed / 60:5.1f} min, {self.done} runs, {self.reused} reused] {text}",
                      flush=True)


@dataclass
class Run:
    """One LAMMPS run of a test: its inputs and its reduced result."""
    rate: float
    amplitude_Pa: float
    gc: float
    stage: str
    directory: str
    strain_rate_per_s: float
    peak_stress_MPa: float
    time_to_peak_s: float | None
    equilibrium_ratio_at_peak: float | None
    particles: int
    bonds: int
    wall_s: float
    steps: int
    failed: bool                   # the disc split before the run's time limit

    def errors(self, test: StudyTest) -> tuple[float, float]:
        return self.strain_rate_per_s / test.rate - 1, self.peak_stress_MPa / test.peak_MPa - 1


class RunCache:
    """Runs of the study, each in its own directory, reused when already done."""

    def __init__(self, root: Path, resolution: str, ranks: int, progress: Progress,
                 horizon: float | None | str = RESOLUTION_HORIZON,
                 contact: str = DEFAULT_CONTACT, extra_variables: dict | None = None):
        self.root, self.resolution, self.ranks, self.progress = Path(root), resolution, ranks, \
            progress
        self.dx = spacing(resolution)
        self.horizon = horizon = resolve_horizon(resolution, horizon)
        # extra_variables: more brazil.include variables for every run (benchmarks), part
        # of the run directories' name
        self.discretisation = dict(discretisation_variables(self.dx, horizon, contact,
                                                            resolution),
                                   **(extra_variables or {}))
        self.tag = discretisation_tag(resolution, horizon, contact) + "".join(
            f"-{k}-{v}".replace(" ", "_") for k, v in sorted((extra_variables or {}).items()))

    def directory(self, rate: float, stage: str, amplitude: float, gc: float) -> Path:
        return (self.root / "runs" / self.tag / f"{rate:g}"
                / f"{stage}-{fmt(amplitude / 1e6)}MPa-{fmt(gc)}")

    def run(self, test: StudyTest, stage: str, amplitude: float, gc: float,
            dumps: bool = False) -> Run:
        amplitude, gc = float(fmt(amplitude)), float(fmt(gc))   # the key is what is run
        workdir = self.directory(test.rate, stage, amplitude, gc)
        result_file = workdir / "result.json"
        if result_file.exists():
            values = json.loads(result_file.read_text())
            for key in ("strain_rate_per_s", "peak_stress_MPa"):   # null: not computed
                values[key] = jsonio.nan_for_none(values[key])
            run = Run(**values)
            self._report(test, run, reused=True)
            return run
        if workdir.exists():                   # an interrupted run: start it again
            shutil.rmtree(workdir)
        deck, variables = deck_for(test.rate)
        dt = CFL * self.dx / SOUND_SPEED
        tmax = min(PULSE_DURATION_S, 2.0 * time_to_peak_estimate(test) + 15e-6)
        variables.update(**self.discretisation, amp=amplitude, gc=gc, dur=PULSE_DURATION_S,
                         tmax=tmax,
                         cfl=CFL, ndump=max(1, round(DUMP_INTERVAL_S / dt)) if dumps
                         else 10 ** 9, tpost=POST_FAILURE_S if dumps else 0.0)
        log, wall = run_deck(deck, workdir, variables, nranks=self.ranks, quiet=True)
        summary = summary_dict(reduce_run(workdir, test.rate))
        # the thermo lines: step time P1 P2 sigma broken
        thermo = np.array([row for row in (numbers(line) for line in re.findall(
            r"^\s+\d+(?:\s+\S+){5}\s*$", log, re.M)) if row is not None])
        particles, bonds = log_counts(log)
        final_step = int(thermo[-1, 0]) if len(thermo) else 0
        run = Run(rate=test.rate, amplitude_Pa=amplitude, gc=gc, stage=stage,
                  directory=str(workdir.relative_to(self.root)),
                  strain_rate_per_s=summary["strain_rate_per_s"] or float("nan"),
                  peak_stress_MPa=summary["peak_stress_MPa"] or float("nan"),
                  time_to_peak_s=summary["time_to_peak_s"],
                  equilibrium_ratio_at_peak=summary["equilibrium_ratio_at_peak"],
                  particles=particles, bonds=bonds, wall_s=wall, steps=final_step,
                  failed=bool(len(thermo) and thermo[-1, 4] < 0.2 * thermo[:, 4].max()))
        tmp = result_file.with_suffix(".tmp")
        tmp.write_text(jsonio.dumps(asdict(run), indent=2) + "\n")
        tmp.replace(result_file)                # result.json appears only when complete
        self._report(test, run, reused=False)
        return run

    def _report(self, test: StudyTest, run: Run, reused: bool):
        d_rate, d_peak = run.errors(test)
        self.progress.run_finished(
            f"{test.label} 1/s: pulse {run.amplitude_Pa / 1e6:7.2f} MPa, G_c {run.gc:8.2f} "
            f"-> rate {run.strain_rate_per_s:6.2f} ({d_rate:+.1%}), peak "
            f"{run.peak_stress_MPa:6.1f} MPa ({d_peak:+.1%} of measured)"
            + ("" if run.failed else ", not split") + ("" if reused else f", {run.wall_s:.0f} s"),
            reused)


# --------------------------------------------------------------------------- the stages


def baseline_stage(cache: RunCache, test: StudyTest, pulse_Pa: float) -> Run:
    """The rate-independent G_c of the quasi-static toughness, driven by the test's own
    incident pulse (the one the inversion found), as the paper drove its simulations by
    the measured incident waves. Its strain rate is whatever that pulse gives it."""
    return cache.run(test, "baseline", pulse_Pa, BASELINE_GC)


LAW_MAX_RUNS = 6                     # pulse-tuning runs per test of a given law


def law_stage(cache: RunCache, test: StudyTest, gc: float, pulse_Pa: float,
              stage: str = "law", max_runs: int = LAW_MAX_RUNS) -> list[Run]:
    """A given G_c (a law evaluated at the test's rate, as the paper ran Eq 4.1) with the
    incident pulse tuned until the strain rate is the test's within RATE_TOL, from pulse_Pa
    (simulate.next_pulse's limited secant; at most LAW_MAX_RUNS runs). Its peak is the
    law's prediction; the last run is the nearest in rate only when the tuning converged, so
    take the prediction from nearest_in_rate. max_runs = 1 is one run at pulse_Pa (a
    comparison at a fixed pulse)."""
    runs = [cache.run(test, stage, pulse_Pa, gc)]
    while len(runs) < max_runs and not abs(runs[-1].errors(test)[0]) <= RATE_TOL:
        pulse = next_pulse([(r.amplitude_Pa, r.strain_rate_per_s) for r in runs], test.rate)
        runs.append(cache.run(test, stage, pulse, gc))
    return runs


def nearest_in_rate(runs: list[Run], test: StudyTest) -> Run:
    """The run whose strain rate is nearest the test's (a non-finite rate is farthest)."""
    def miss(run):
        d_rate = run.errors(test)[0]
        return abs(d_rate) if math.isfinite(d_rate) else math.inf
    return min(runs, key=miss)


def law_predictions(cache: RunCache, tests: list[StudyTest], gc_of_rate, jobs: int = 1,
                    pulse_scale: float = 1.0, start_pulses: dict | None = None,
                    max_runs: int = LAW_MAX_RUNS) -> list:
    """Each test run with the G_c a law gives at its rate (gc_of_rate), its pulse tuned to
    its strain rate (law_stage) from start_pulses[rate] if given, else from the inversion's
    start times pulse_scale: one row per test with the predicted peak against the measured
    and the paper's simulated peak."""
    def predict(test):
        pulse = (start_pulses or {}).get(test.rate) or pulse_scale * inversion_start(
            test, cache.resolution, cache.horizon)[0]
        gc = float(gc_of_rate(test.rate))
        runs = law_stage(cache, test, gc, pulse, max_runs=max_runs)
        run = nearest_in_rate(runs, test)
        d_rate, d_peak = run.errors(test)
        paper = test.paper_peak_MPa
        return dict(rate=test.rate, gc=gc, strain_rate=run.strain_rate_per_s,
                    rate_converged=bool(abs(d_rate) <= RATE_TOL), pulse_Pa=run.amplitude_Pa,
                    peak_MPa=run.peak_stress_MPa, measured_MPa=test.peak_MPa,
                    paper_MPa=paper, error_vs_measured=d_peak,
                    error_vs_paper=(run.peak_stress_MPa / paper - 1) if paper else None,
                    failed=run.failed, runs=len(runs), wall_s=sum(r.wall_s for r in runs),
                    particles=run.particles, bonds=run.bonds)
    return parallel_map(predict, tests, jobs)


def best_run(runs: list[Run], test: StudyTest) -> Run:
    """The run closest to the targets, each error in units of its tolerance."""
    def distance(run):
        d_rate, d_peak = run.errors(test)
        return max(abs(d_rate) / RATE_TOL, abs(d_peak) / PEAK_TOL)
    return min(runs, key=distance)


# Starting point of the inversion, per resolution: G_c = G_START (peak / 230.85 MPa)^2 (PMB
# strength goes like sqrt(G_c)) and a pulse of PULSE_START per 1/s of the test's rate, both
# read off earlier studies at that resolution (finer ones start from 'default'). Only a
# start: the iteration owns the answer, the start only sets how many runs it takes.
# (hertz contact, horizon 1.2 mm: m = 3, 4, 5 spacings to it)
STARTS = {"quick": (1100.0, 6.0e6), "default": (1750.0, 6.2e6), "fine": (1850.0, 6.3e6)}
PRIOR_JACOBIAN = np.array([[1.0, 0.0],     # d ln rate / d (ln pulse, ln G_c)
                           [0.3, 0.45]])   # d ln peak / d (ln pulse, ln G_c)


def inversion_start(test: StudyTest, resolution: str,
                    horizon: float | None = DEFAULT_HORIZON_M) -> tuple[float, float]:
    """(pulse, G_c) to start from. A resolution without its own start takes the default's,
    its G_c scaled by the critical-stretch rule (G_c ~ horizon at a fixed strength)."""
    if resolution in STARTS:
        g_start, pulse_start = STARTS[resolution]
    else:
        g_start, pulse_start = STARTS["default"]
        if horizon is not None:
            g_start *= horizon / DEFAULT_HORIZON_M
    return pulse_start * test.rate, g_start * (test.peak_MPa / 230.85) ** 2


# What physics allows of d(ln rate, ln peak)/d(ln pulse, ln G_c); an estimate outside is
# noise. Runs closer than MIN_SPREAD in a logarithm say nothing about the slope along it: the
# simulated rate and peak scatter by 1-2% from run to run.
JACOBIAN_BOUNDS = (np.array([[0.5, -0.5], [-0.5, 0.2]]), np.array([[2.0, 0.5], [1.0, 1.0]]))
MIN_SPREAD = 0.08


def bounded(jac: np.ndarray) -> np.ndarray:
    return np.clip(jac, *JACOBIAN_BOUNDS)


def response_plane(xs: np.ndarray, fs: np.ndarray):
    """Least-squares plane f = J x + c through all runs of a test, or None while the runs do
    not spread over both unknowns. The peak is a noisy function of its inputs (which bond
    breaks first is decided by chance: runs 0.05% apart in G_c differ by 0.6% in peak), so a
    regression over every run is steadier than a secant through the last two."""
    if len(xs) < 3 or np.min(np.ptp(xs, axis=0)) < MIN_SPREAD:
        return None
    design = np.column_stack([xs, np.ones(len(xs))])
    coeffs, *_ = np.linalg.lstsq(design, fs, rcond=None)
    jac = bounded(coeffs[:2].T)
    # the offset that puts the bounded plane through the runs' centroid
    return jac, fs.mean(axis=0) - jac @ xs.mean(axis=0)


def inversion_stage(cache: RunCache, test: StudyTest) -> list[Run]:
    """Find (pulse amplitude, G_c) giving the measured peak within PEAK_TOL and the test's
    strain rate within RATE_TOL. Unknowns x = (ln pulse, ln G_c), residual
    f = (ln rate/rate*, ln peak/peak*). Each step is a Newton step from the best run so far
    inside a trust region (0.5 in either logarithm, halved after every run that did not
    improve on the best), with the Jacobian of the least-squares plane through
    all runs once they spread over both unknowns (response_plane), before that the prior
    PRIOR_JACOBIAN with secant updates along steps long enough to measure a slope."""
    amp0, gc0 = inversion_start(test, cache.resolution, cache.horizon)
    x = np.array([math.log(amp0), math.log(gc0)])
    target = np.array([math.log(test.rate), math.log(test.peak_MPa)])
    runs: list[Run] = []
    xs, fs = [], []
    jac = PRIOR_JACOBIAN.copy()
    scale = np.array([RATE_TOL, PEAK_TOL])
    radius = 0.5
    for _ in range(MAX_RUNS):
        run = cache.run(test, "inversion", math.exp(x[0]), math.exp(x[1]))
        runs.append(run)
        d_rate, d_peak = run.errors(test)
        if abs(d_rate) <= RATE_TOL and abs(d_peak) <= PEAK_TOL:
            break
        xs.append(x.copy())
        fs.append(np.array([math.log(max(run.strain_rate_per_s, 1e-9)),
                            math.log(max(run.peak_stress_MPa, 1e-9))]) - target)
        best = int(np.argmin([np.max(np.abs(f) / scale) for f in fs]))
        plane = response_plane(np.array(xs), np.array(fs))
        if plane is not None:
            jac, offset = plane
            f_best = jac @ xs[best] + offset
        else:
            if len(xs) >= 2:
                dx, df = xs[-1] - xs[-2], fs[-1] - fs[-2]
                if np.linalg.norm(dx) >= MIN_SPREAD:
                    jac = bounded(jac + np.outer(df - jac @ dx, dx) / (dx @ dx))
            f_best = fs[best]
        # trust region: a step that did not give a new best run halves the next one
        # (never below 0.03: steps smaller than that drown in the run-to-run scatter)
        radius = 0.5 if best == len(xs) - 1 else max(0.5 * radius, 0.03)
        step = -np.linalg.solve(jac, f_best)
        step *= min(1.0, radius / max(np.max(np.abs(step)), 1e-12))
        x = xs[best] + step
        if any(np.allclose(x, old, atol=2e-3, rtol=0) for old in xs):
            x = xs[best] + 0.5 * step          # the model points at a run already made
    return runs


@dataclass
class LinearFit:
    a: float
    b: float
    sigma_a: float
    sigma_b: float
    covariance_ab: float
    residual_rms: float
    r_squared: float

    def __call__(self, rate):
        return self.a * np.asarray(rate) + self.b


def fit_linear(rates, values) -> LinearFit:
    """Least squares of values = a rate + b; standard errors from the residual scatter."""
    rates, values = np.asarray(rates, float), np.asarray(values, float)
    design = np.column_stack([rates, np.ones_like(rates)])
    coeffs, *_ = np.linalg.lstsq(design, values, rcond=None)
    residual = values - design @ coeffs
    dof = max(len(rates) - 2, 1)
    s2 = float(residual @ residual) / dof
    cov = s2 * np.linalg.inv(design.T @ design) if len(rates) > 2 else np.full((2, 2), np.nan)
    total = float(((values - values.mean()) ** 2).sum())
    return LinearFit(a=float(coeffs[0]), b=float(coeffs[1]), sigma_a=float(math.sqrt(cov[0, 0])),
                     sigma_b=float(math.sqrt(cov[1, 1])), covariance_ab=float(cov[0, 1]),
                     residual_rms=float(math.sqrt(np.mean(residual ** 2))),
                     r_squared=1 - float(residual @ residual) / total if total > 0 else 1.0)


def error_summary(relative_errors) -> dict:
    errors = np.abs(np.asarray(relative_errors, float))
    return {"max_percent": float(100 * errors.max()),
            "rms_percent": float(100 * math.sqrt(np.mean(errors ** 2)))}


def line_through_data(tests: list[StudyTest]) -> dict:
    """The data's own scatter: a straight line peak = c rate + d through the measured points,
    its errors and its leave-one-out prediction errors."""
    rates = np.array([t.rate for t in tests])
    peaks = np.array([t.peak_MPa for t in tests])
    line = fit_linear(rates, peaks)
    fitted = line(rates) / peaks - 1
    loo = []
    for k in range(len(tests)):
        keep = np.arange(len(tests)) != k
        if keep.sum() >= 2:
            loo.append(fit_linear(rates[keep], peaks[keep])(rates[k]) / peaks[k] - 1)
    return {"slope_MPa_s": line.a, "intercept_MPa": line.b,
            "errors_percent": [100 * e for e in fitted], "fit": error_summary(fitted),
            "leave_one_out": error_summary(loo) if loo else None,
            "leave_one_out_percent": [100 * e for e in loo]}


# --------------------------------------------------------------------------- the driver


@dataclass
class StudyOptions:
    out: Path
    resolution: str = "default"
    data: Path | None = None         # None: default_data(), the paper's Table 2
    rates: list[float] | None = None
    ranks: int = 1
    jobs: int | None = None
    quiet: bool = False
    figures: bool = True
    diagnose: str | None = None      # resolution of a diagnosis of the data (None: none)
    surrogate: bool = False          # the diagnosis reads its rows off the surrogate
    max_causes: int = 2              # the diagnosis's (diagnose --max-causes)
    summary_noise: str = "line"      # the diagnosis's (diagnose --summary-noise)
    horizon: float | None | str = RESOLUTION_HORIZON   # m; None: 3 spacings
    contact: str = DEFAULT_CONTACT              # bar-specimen contact (simulate.CONTACTS)


@dataclass
class TestResult:
    test: StudyTest
    baseline: list[Run] = field(default_factory=list)
    inversion: list[Run] = field(default_factory=list)
    fitted: Run | None = None
    loo: Run | None = None
    loo_gc: float | None = None


def parallel_map(function, items, jobs: int):
    if jobs <= 1 or len(items) <= 1:
        return [function(item) for item in items]
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(function, items))


def diagnose_data(out: Path, tests: list, options: StudyOptions, jobs: int) -> dict:
    """`diagnose` on the study's tests (their summary rows) into DIR/diagnosis: what the
    baseline gets wrong, which extension explains it, the gain; the digest for the report."""
    from .data import write_summary
    from .diagnose import diagnose

    data = out / "diagnosis" / "data"
    data.mkdir(parents=True, exist_ok=True)
    write_summary(data / "tests.csv", [t.rate for t in tests], [t.peak_MPa for t in tests])
    result = diagnose(data, out / "diagnosis", resolution=options.diagnose, nranks=options.ranks,
                      jobs=jobs, quiet=options.quiet, horizon=options.horizon,
                      contact=options.contact, surrogate=options.surrogate,
                      max_causes=options.max_causes, summary_noise=options.summary_noise)
    return {key: result[key] for key in ("cause", "causes", "joint_parameters",
                                         "second_cause", "parameters", "error_before",
                                         "error_after", "gain",
                                         "inertia_share_of_rate_effect", "resolution",
                                         "search", "runs")} | {
        "reason": result["evidence"]["reason"], "noise": result["evidence"]["noise"],
        "extensions": {n: {k: e[k] for k in ("misfit_baseline", "misfit_fitted",
                                             "scaled_misfit_drop", "heldout_gain",
                                             "significant")}
                       for n, e in result["evidence"]["extensions"].items()},
        "report": "diagnosis/report.md"}


def run_study(options: StudyOptions) -> dict:
    dx = spacing(options.resolution)
    options = dataclasses.replace(options, horizon=resolve_horizon(options.resolution,
                                                                   options.horizon))
    tests = load_study_tests(Path(options.data or default_data()), options.rates)
    if len(tests) < 2:
        raise PeriShpbError("the study needs at least two tests to fit G_dc = a rate + b")
    out = Path(options.out)
    out.mkdir(parents=True, exist_ok=True)
    jobs = options.jobs or max(1, (os.cpu_count() or 1) // options.ranks)
    progress = Progress(options.quiet)
    cache = RunCache(out, options.resolution, options.ranks, progress, options.horizon,
                     options.contact)
    horizon = horizon_of(dx, options.horizon)
    results = [TestResult(t) for t in tests]
    timings = {}
    progress.say(f"study: {len(tests)} tests ({', '.join(t.label for t in tests)} 1/s), "
                 f"resolution {options.resolution} (dx = {dx * 1e3:.3g} mm, horizon "
                 f"{horizon * 1e3:.3g} mm, contact {options.contact}), {jobs} run(s) at a time "
                 f"on {options.ranks} rank(s)"
                 f"; output in {out}")

    def stage(name, expected, function):
        progress.begin_stage(name, expected)
        start = time.time()
        parallel_map(function, results, jobs)
        timings[name] = time.time() - start

    def do_inversion(r):
        r.inversion = inversion_stage(cache, r.test)

    def do_baseline(r):
        r.baseline = [baseline_stage(cache, r.test, best_run(r.inversion, r.test).amplitude_Pa)]

    # The inversion runs first: it finds each test's incident pulse, which the baseline
    # then uses too (the report keeps the order: baseline, inversion).
    stage("inversion", 4 * len(tests), do_inversion)
    stage("baseline", len(tests), do_baseline)

    # the fit, and the leave-one-out fits; a line can go below zero at low rates and G_c must
    # stay positive: such a prediction runs at 1 J/m^2
    start = time.time()
    inverted = [best_run(r.inversion, r.test) for r in results]
    rates = np.array([t.rate for t in tests])
    gcs = np.array([run.gc for run in inverted])
    law = fit_linear(rates, gcs)
    loo_laws = []
    for k in range(len(tests)):
        keep = np.arange(len(tests)) != k
        loo_laws.append(fit_linear(rates[keep], gcs[keep]) if keep.sum() >= 2 else None)
    timings["fit"] = time.time() - start
    progress.say(f"== fit: G_dc = ({law.a:.2f} +- {law.sigma_a:.2f}) rate + "
                 f"({law.b:.1f} +- {law.sigma_b:.1f}) J/m^2 (Eq 4.1: {EQ_4_1[0]} rate + "
                 f"{EQ_4_1[1]})")

    def do_fitted(r):
        k = results.index(r)
        pulse = best_run(r.inversion, r.test).amplitude_Pa
        r.fitted = cache.run(r.test, "fitted", pulse, max(float(law(r.test.rate)), 1.0),
                             dumps=True)
        if loo_laws[k] is not None:
            r.loo_gc = max(float(loo_laws[k](r.test.rate)), 1.0)
            r.loo = cache.run(r.test, "loo", pulse, r.loo_gc)

    stage("fitted law and leave-one-out", 2 * len(tests), do_fitted)

    from .study_report import write_report
    start = time.time()
    study = write_report(out, options, results, law, loo_laws, dx, timings,
                         line_through_data(tests), figures=options.figures, progress=progress)
    timings["report"] = time.time() - start
    if options.diagnose:
        start = time.time()
        study["diagnosis"] = diagnose_data(out, tests, options, jobs)
        timings["diagnosis"] = time.time() - start
        from .study_report import diagnosis_section
        with open(out / "report.md", "a") as report:
            report.write("\n" + diagnosis_section(study["diagnosis"]))
    study["timings_s"] = timings
    (out / "study.json").write_text(jsonio.dumps(study, indent=2) + "\n")
    progress.say(f"study done in {(time.time() - progress.start) / 60:.1f} min: "
                 f"{out / 'report.md'}, {out / 'study.json'}")
    return study
