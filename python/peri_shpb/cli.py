"""The ``peri-shpb`` command line.

Each subcommand is one ``add_<name>_command(subparsers)`` function that builds its
parser and sets ``handler``; adding a subcommand (``simulate``, ``study``, ...) means
writing one such function and appending it to SUBCOMMANDS. Handlers return the exit
status. Input errors (PeriShpbError, which includes DataFormatError) become one line on
stderr and exit status 2, like argparse usage errors; anything else is a bug and keeps
its traceback.
"""

from __future__ import annotations

import argparse
import dataclasses
import re
import sys
import warnings
from pathlib import Path

from . import jsonio
from .errors import PeriShpbError

PROG = "peri-shpb"
EXIT_INPUT_ERROR = 2


# --------------------------------------------------------------------------- reduce

# Options of the reduction as the command line names them, for the messages of bad values.
REDUCE_FLAGS = {"threshold_fraction": "--threshold", "window_lo": "--window-lo",
                "window_hi": "--window-hi", "window_time_s": "--window-time",
                "smoothing_s": "--smooth", "lowpass_Hz": "--lowpass",
                "lowpass_order": "--lowpass-order", "align_tolerance": "--align-tolerance",
                "passage_margin": "--passage-margin"}


def add_reduction_options(parser):
    """The options of `reduce` and `reduce-batch`, one set so that the two cannot differ."""
    from .reduce import ALIGNMENTS, LOADS

    parser.add_argument("--window-lo", type=float, default=0.10, metavar="F",
                        help="strain-rate window start, fraction of the peak stress on the "
                             "loading branch (or of the specimen strain at peak stress with "
                             "--window-basis strain) (default 0.10)")
    parser.add_argument("--window-hi", type=float, default=0.90, metavar="F",
                        help="strain-rate window end, same fractions (default 0.90)")
    parser.add_argument("--window-basis", choices=["stress", "strain"], default="stress",
                        help="strain-rate window: the loading branch between the fractions of "
                             "the peak stress (default), or between the fractions of the "
                             "specimen strain at peak stress")
    parser.add_argument("--window-time", type=float, nargs=2, metavar=("T0", "T1"),
                        help="explicit strain-rate window on the record clock (s); overrides "
                             "--window-lo/--window-hi")
    parser.add_argument("--threshold", type=float, default=0.02, metavar="F",
                        help="pulse detection threshold, fraction of the incident peak "
                             "(default 0.02)")
    parser.add_argument("--lowpass", type=float, metavar="HZ",
                        help="zero-phase Butterworth low-pass of every gauge with this cutoff "
                             "(Hz) before anything else (default: none)")
    parser.add_argument("--lowpass-order", type=int, default=4, metavar="N",
                        help="order of the low-pass filter (default 4; run forward and "
                             "backward, so the gain at the cutoff is 1/2)")
    parser.add_argument("--smooth", type=float, default=0.0, metavar="T",
                        help="centred moving average (box-car) of every gauge over T seconds "
                             "(default 0: none)")
    parser.add_argument("--load", choices=list(LOADS), default="mean",
                        help="the load of Eq. 2.3: mean (P1+P2)/2 of Eq. 2.2 (default), "
                             "transmitted P2, or incident P1")
    parser.add_argument("--align", choices=list(ALIGNMENTS), default="nominal",
                        help="travel times gauge to specimen: nominal, a/c0 from test.json "
                             "(default), or measured from the waves' feet on the record")
    parser.add_argument("--align-tolerance", type=float, default=0.025, metavar="F",
                        help="largest relative difference of a measured travel time from "
                             "test.json's before --align measured refuses (default 0.025)")
    parser.add_argument("--dispersion", action="store_true",
                        help="correct the bar records for Pochhammer-Chree dispersion over the "
                             "gauge distances (needs bar_poisson_ratio in test.json)")
    parser.add_argument("--passage-margin", type=float, default=0.05, metavar="F",
                        help="the first passage ends (1 + F) incident-pulse durations after "
                             "the incident arrival (default 0.05)")
    parser.add_argument("--plot", action="store_true",
                        help="also write reduced.png and the paper's Figs 5, 6 and 9")


def reduction_options(args):
    """ReductionOptions from the parsed options; a bad value is a one-line input error that
    names the option."""
    from .reduce import ReductionOptions

    try:
        return ReductionOptions(
            threshold_fraction=args.threshold, window_lo=args.window_lo,
            window_hi=args.window_hi, window_basis=args.window_basis,
            window_time_s=tuple(args.window_time) if args.window_time else None,
            smoothing_s=args.smooth, lowpass_Hz=args.lowpass, lowpass_order=args.lowpass_order,
            load=args.load, alignment=args.align, align_tolerance=args.align_tolerance,
            dispersion=args.dispersion, passage_margin=args.passage_margin)
    except ValueError as err:
        message = str(err)
        for name, flag in REDUCE_FLAGS.items():
            message = re.sub(rf"\b{name}\b", f"{flag} ({name})", message, count=1)
        raise PeriShpbError(f"invalid option: {message}") from None


def add_reduce_command(subparsers):
    parser = subparsers.add_parser(
        "reduce", help="reduce a measured test directory (Eqs. 2.1-2.3)",
        description="Reduce DIR (gauges.csv + test.json): writes reduced.csv and summary.json "
                    "into DIR (or --out) and prints the summary. See doc/peri_shpb_reduce.rst.")
    parser.add_argument("directory", metavar="DIR", type=Path, help="test directory")
    parser.add_argument("--out", type=Path, metavar="OUT",
                        help="write the results into OUT (created) instead of DIR")
    add_reduction_options(parser)
    parser.set_defaults(handler=run_reduce)


def _write_results(reduction, where: Path, plot: bool):
    from .reduce import write_reduction

    write_reduction(reduction, where)
    if plot:
        from .plotting import PLOT_FILE, plot_paper_figures, plot_reduction
        plot_reduction(reduction, where / PLOT_FILE)
        plot_paper_figures(reduction, where)


def run_reduce(args) -> int:
    from .data import load_test
    from .reduce import reduce_test, summary_dict

    options = reduction_options(args)
    reduction = reduce_test(load_test(args.directory), options)
    _write_results(reduction, args.out or args.directory, args.plot)
    print(jsonio.dumps(summary_dict(reduction), indent=2))
    return 0


def add_reduce_batch_command(subparsers):
    parser = subparsers.add_parser(
        "reduce-batch", help="reduce every test of a folder into OUT, with OUT/tests.csv",
        description="Reduce every test directory of DATA (a sub-directory with gauges.csv and "
                    "test.json) with the same options: OUT/<test>/ gets its reduced.csv and "
                    "summary.json (and figures with --plot), OUT/tests.csv one line per test "
                    "(the summary format the study and compare read). A test that cannot be "
                    "reduced is named on stderr, the others are still written, and the exit "
                    "status is then 2.")
    parser.add_argument("data", metavar="DATA", type=Path, help="folder of test directories")
    parser.add_argument("--out", type=Path, required=True, metavar="OUT",
                        help="output folder (created); never the raw-data folder itself")
    add_reduction_options(parser)
    parser.set_defaults(handler=run_reduce_batch)


def run_reduce_batch(args) -> int:
    from .reduce import reduce_batch

    options = reduction_options(args)
    if args.out.resolve() == args.data.resolve():
        raise PeriShpbError(f"--out {args.out} is the raw-data folder: give another folder")
    report = reduce_batch(args.data, args.out, options,
                          write=lambda reduction, where: _write_results(reduction, where,
                                                                        args.plot))
    for name, message in report.failures:
        print(f"{PROG}: error: {name}: {' '.join(message.splitlines())}", file=sys.stderr)
    print(f"reduced {len(report.rows)} of {len(report.rows) + len(report.failures)} tests "
          f"into {args.out}; {report.csv_path}")
    return EXIT_INPUT_ERROR if report.failures else 0


# --------------------------------------------------------------------------- synth


def _option_name(field_name: str) -> str:
    return "--" + field_name.replace("_", "-")


def add_synth_command(subparsers):
    from .synthetic import FIELD_HELP, SyntheticSpec

    parser = subparsers.add_parser(
        "synth", help="write an analytic synthetic test directory",
        description="Write DIR/gauges.csv, DIR/test.json and DIR/synthetic_truth.json for an "
                    "analytic SHPB test (half-sine incident pulse, chosen specimen response).")
    parser.add_argument("directory", metavar="DIR", type=Path, help="directory to write")
    parser.add_argument("--force", action="store_true", help="overwrite an existing test")
    # One option per SyntheticSpec field, so the CLI cannot fall behind the module.
    for spec_field in dataclasses.fields(SyntheticSpec):
        default = spec_field.default
        help_text = FIELD_HELP.get(spec_field.name, "")
        if isinstance(default, tuple):
            parser.add_argument(_option_name(spec_field.name), type=float, nargs=len(default),
                                default=default, metavar="V",
                                help=f"{help_text} (default {' '.join(f'{v:g}' for v in default)})")
        else:
            value_type = int if isinstance(default, int) and not isinstance(default, bool) \
                else float
            shown_default = "" if default is None else f" (default {default:g})"
            parser.add_argument(_option_name(spec_field.name), type=value_type, default=default,
                                metavar="V", help=help_text + shown_default)
    parser.set_defaults(handler=run_synth)


def run_synth(args) -> int:
    from .synthetic import SyntheticSpec, write_synthetic_test

    values = {f.name: getattr(args, f.name) for f in dataclasses.fields(SyntheticSpec)}
    values["gauge_offsets"] = tuple(values["gauge_offsets"])
    try:
        spec = SyntheticSpec(**values)
    except ValueError as err:
        raise PeriShpbError(f"invalid option: {err}") from None
    truth = write_synthetic_test(args.directory, spec, overwrite=args.force)
    expected = truth.to_json_dict()
    expected.pop("spec")
    print(jsonio.dumps(expected, indent=2))
    return 0


# --------------------------------------------------------------------------- simulate


def resolution_type(text: str) -> str:
    """argparse type of --resolution: a name or a spacing in m, refused with the reason."""
    from .simulate import spacing

    try:
        spacing(text)
    except PeriShpbError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return text


def add_resolution_option(parser, default: str):
    """--resolution, the same names and spacings for every command that runs LAMMPS."""
    from .simulate import RESOLUTIONS

    parser.add_argument("--resolution", type=resolution_type, default=default,
                        help="particle spacing: " + ", ".join(
                            f"{k} {v * 1e3:.4g} mm" for k, v in RESOLUTIONS.items())
                        + f", or a spacing in m (default: {default})")


def add_discretisation_options(parser):
    """--horizon and --contact: the rest of the discretisation besides the spacing."""
    from .simulate import (CONFIGURATIONS, CONTACTS, DEFAULT_CONTACT, DEFAULT_HORIZON_M,
                           RESOLUTION_HORIZON, parse_horizon)

    def horizon_type(text):
        try:
            return parse_horizon(text)
        except PeriShpbError as e:
            raise argparse.ArgumentTypeError(str(e)) from None

    own = ", ".join(f"{name} {c['horizon'] * 1e3:.3g} mm" for name, c in CONFIGURATIONS.items())
    parser.add_argument("--horizon", type=horizon_type, default=RESOLUTION_HORIZON, metavar="H",
                        help="peridynamic horizon in m, held fixed whatever the resolution, or "
                             "3dx for 3 particle spacings, the original model's horizon that "
                             f"moves with the grid (default: {DEFAULT_HORIZON_M:g}; the "
                             f"resolutions that are the paper's configuration have their own: "
                             f"{own})")
    parser.add_argument("--contact", choices=list(CONTACTS), default=DEFAULT_CONTACT,
                        help="bar-specimen contact: hertz (Hertz's line contact on the disc's "
                             "true surface; doc/fix_shpb_bar.rst) or penalty (on particle "
                             f"centres, the original) (default: {DEFAULT_CONTACT})")


def discretisation_arguments(args) -> dict:
    return dict(horizon=args.horizon, contact=args.contact)


def add_simulate_command(subparsers):
    parser = subparsers.add_parser(
        "simulate", help="simulate the dynamic Brazilian-disc test at a strain rate",
        description="Run examples/shpb/in.shpb, choosing the pulse amplitude so that the "
                    "specimen gauge sees the target strain rate within 2%%. DIR ends up in the "
                    "measured-data format plus summary.json, the deck, the log and damage dumps.")
    parser.add_argument("--rate", type=float,
                        help="target strain rate (1/s); with --incident, the rate the G_c law "
                             "is evaluated at (default: the test's)")
    parser.add_argument("--incident", type=Path, metavar="TESTDIR",
                        help="drive one run by the incident wave of this measured test "
                             "(gauges.csv + test.json) instead of tuning a half-sine; DIR gets "
                             "comparison.json (features and waveform residuals)")
    add_resolution_option(parser, "default")
    add_discretisation_options(parser)
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")
    parser.add_argument("--np", type=int, default=1, help="MPI ranks (default 1)")
    parser.add_argument("--amplitude", type=float, help="first pulse amplitude to try (Pa)")
    parser.add_argument("--duration", type=float, default=100e-6, help="pulse duration (s)")
    parser.add_argument("--material", help="name in ZrB2-SiC.peri (default ZrB2-SiC, the Eq 4.1 "
                                           "law; with --incident ZrB2-SiC-static, G_c 43.80)")
    from .simulate import EFFECTS
    parser.add_argument("--effect", action="append", default=[], metavar="NAME=VALUE",
                        help="plant a model extension (repeatable): " + "; ".join(
                            f"{e.name}=VALUE, {e.description} ({e.unit})"
                            for e in EFFECTS.values()))
    parser.set_defaults(handler=run_simulate)


def run_simulate(args) -> int:
    from .simulate import parse_effects, simulate

    effects = parse_effects(args.effect)
    if args.incident is not None:
        from .simulate import simulate_measured

        comparison = simulate_measured(args.incident, args.out, resolution=args.resolution,
                                       nranks=args.np, material=args.material or
                                       "ZrB2-SiC-static", rate=args.rate, effects=effects,
                                       **discretisation_arguments(args))
        print(jsonio.dumps({k: comparison[k] for k in ("measured", "simulated", "residuals")},
                         indent=2))
        return 0
    if args.rate is None:
        raise PeriShpbError("simulate needs --rate (or --incident TESTDIR)")

    print(f"simulate: {args.rate:g} 1/s at resolution {args.resolution}, {args.np} rank(s), "
          f"output in {args.out}", flush=True)
    result = simulate(args.rate, args.out, resolution=args.resolution, nranks=args.np,
                      amplitude=args.amplitude, duration=args.duration,
                      material=args.material or "ZrB2-SiC", effects=effects,
                      **discretisation_arguments(args))
    print(f"done: {result.particles} particles, {result.bonds} bonds; strain rate "
          f"{result.summary['strain_rate_per_s']:.3f} 1/s, peak splitting stress "
          f"{result.summary['peak_stress_MPa']:.1f} MPa")
    return 0


# --------------------------------------------------------------------------- study


def _rate_list(text: str) -> list:
    try:
        rates = [float(item) for item in text.replace(",", " ").split()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a list of strain rates "
                                         "(for example 13.48,24.47,53.61)") from None
    if not rates or any(r <= 0 for r in rates):
        raise argparse.ArgumentTypeError("strain rates must be positive numbers")
    return rates


def add_study_command(subparsers):
    from .selection import SUMMARY_NOISE

    parser = subparsers.add_parser(
        "study", help="the ZrB2-SiC study: baseline, G_c inversion, fit, figures, report",
        description="Run the paper's study on a tests.csv (strain rate, measured peak): the "
                    "baseline with G_c = 43.80 J/m^2, the per-test inversion of G_c, the fit "
                    "of G_dc = a rate + b, re-simulation and leave-one-out, figures, fracture "
                    "measures; writes DIR/report.md and DIR/study.json. An interrupted study "
                    "resumes: finished runs in DIR/runs are reused. See doc/study.rst.")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")
    add_resolution_option(parser, "default")
    add_discretisation_options(parser)
    parser.add_argument("--rates", type=_rate_list, metavar="LIST",
                        help="only the tests at these strain rates, e.g. 13.48,24.47,53.61")
    parser.add_argument("--data", type=Path, metavar="CSV",
                        help="tests.csv in the measured-data format (default: the paper's "
                             "Table 2, examples/brazil/data/tests.csv)")
    parser.add_argument("--np", type=int, default=1, help="MPI ranks per LAMMPS run (default 1)")
    parser.add_argument("--jobs", type=int,
                        help="LAMMPS runs at a time (default: cores / ranks)")
    parser.add_argument("--no-figures", action="store_true", help="skip the figures")
    parser.add_argument("--diagnose", type=resolution_type, metavar="RESOLUTION",
                        help="then diagnose the same tests at this resolution (bin/peri-shpb "
                             "diagnose, into DIR/diagnosis) and add its result to the report")
    parser.add_argument("--surrogate", action="store_true",
                        help="with --diagnose: the diagnosis reads the rows off a Gaussian-"
                             "process surrogate of the runs (diagnose --surrogate)")
    parser.add_argument("--max-causes", type=int, default=2, choices=(1, 2), metavar="N",
                        help="with --diagnose: 1 stops the diagnosis at the first cause "
                             "(diagnose --max-causes; default 2)")
    parser.add_argument("--summary-noise", choices=list(SUMMARY_NOISE), default="line",
                        help="with --diagnose: how the diagnosis estimates the noise of the "
                             "peaks (diagnose --summary-noise; default line)")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    parser.set_defaults(handler=run_study_command)


def run_study_command(args) -> int:
    from .study import StudyOptions, run_study

    if args.np < 1 or (args.jobs is not None and args.jobs < 1):
        raise PeriShpbError("--np and --jobs must be at least 1")
    if args.surrogate and not args.diagnose:
        raise PeriShpbError("--surrogate chooses how the diagnosis searches: give --diagnose "
                            "RESOLUTION too")
    study = run_study(StudyOptions(out=args.out, resolution=args.resolution, data=args.data,
                                   rates=args.rates, ranks=args.np, jobs=args.jobs,
                                   quiet=args.quiet, figures=not args.no_figures,
                                   diagnose=args.diagnose, surrogate=args.surrogate,
                                   max_causes=args.max_causes,
                                   summary_noise=args.summary_noise,
                                   **discretisation_arguments(args)))
    fit = study["fit"]
    print(f"G_dc = ({fit['a_J_m2_s']:.2f} +- {fit['sigma_a']:.2f}) rate + "
          f"({fit['b_J_m2']:.1f} +- {fit['sigma_b']:.1f}) J/m^2; fitted-law peak errors max "
          f"{study['errors']['fitted_law']['max_percent']:.2f}%, RMS "
          f"{study['errors']['fitted_law']['rms_percent']:.2f}%")
    return 0


# --------------------------------------------------------------------------- compare


def add_compare_command(subparsers):
    parser = subparsers.add_parser(
        "compare", help="measured data against the baseline model: features and waveforms",
        description="Simulate every test of DATA (test directories and/or tests.csv) with the "
                    "baseline model (G_c = 43.80 J/m^2, E = 500 GPa, Hertz contact, no bar "
                    "dispersion), driven by its measured incident wave where it has one; "
                    "writes DIR/compare.json, DIR/compare.md and DIR/figures/.")
    parser.add_argument("data", metavar="DATA", type=Path, help="test set directory")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")
    add_resolution_option(parser, "quick")
    parser.add_argument("--np", type=int, default=1, help="MPI ranks per run (default 1)")
    parser.add_argument("--jobs", type=int, help="runs at a time (default: cores / ranks)")
    parser.set_defaults(handler=run_compare)


def run_compare(args) -> int:
    from .compare import compare

    report = compare(args.data, args.out, resolution=args.resolution, nranks=args.np,
                     jobs=args.jobs)
    peak = report["summary"]["peak_stress_MPa"]
    if peak:
        print(f"peak stress: max {peak['max_percent']:.1f}%, RMS {peak['rms_percent']:.1f}% "
              f"over {peak['tests']} tests; {args.out / 'compare.md'}")
    return 0


# --------------------------------------------------------------------------- diagnose


def add_diagnose_command(subparsers):
    from .diagnose import CANDIDATES, DEFAULT_NOISE_BIAS, NOISE_BIAS
    from .selection import SUMMARY_NOISE
    from .simulate import EFFECTS

    library = "; ".join(f"{n} ({EFFECTS[n].unit}, searched in {c.bounds[0]:g}-{c.bounds[1]:g})"
                        for n, c in CANDIDATES.items())
    parser = subparsers.add_parser(
        "diagnose", help="name what the baseline model gets wrong against measured data",
        description="Simulate every test of DATA with the baseline model, fit each extension "
                    f"of the library ({library}) to the data, and name the cause: the "
                    "significant extension with the largest held-out gain, or 'none'. Writes "
                    "DIR/report.json, DIR/report.md, DIR/figures/; runs are kept in DIR/runs "
                    "and reused. See doc/peri_shpb_diagnose.rst.")
    parser.add_argument("data", metavar="DATA", type=Path, help="test set directory")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")
    add_resolution_option(parser, "quick")
    add_discretisation_options(parser)
    parser.add_argument("--effects", type=lambda s: [x.strip() for x in s.split(",") if x],
                        metavar="LIST", help="comma-separated extensions to try (default all)")
    parser.add_argument("--max-evaluations", type=int, default=5, metavar="N",
                        help="simulations of the test set per extension (default 5, >= 3)")
    parser.add_argument("--thorough", action="store_true",
                        help="the long search: every summary row's pulse tuned to its rate "
                             "within 3%% and its peak taken as it is, and no search stopped "
                             "for being out of reach of significance (about 2-3 times the "
                             "runs)")
    parser.add_argument("--surrogate", action="store_true",
                        help="summary rows read off a Gaussian process of the runs, one per "
                             "family of models, instead of a pulse tuned to each row for "
                             "every evaluation; runs are made only where its standard "
                             "deviation exceeds 2%% (doc/peri_shpb_diagnose.rst)")
    parser.add_argument("--baseline-effect", action="append", default=[],
                        metavar="NAME=VALUE",
                        help="an effect that is part of the baseline model, a known property "
                             "of the set-up (bar_dispersion=19 for 19 mm bars, say): in every "
                             "run and not a candidate; repeatable")
    parser.add_argument("--max-causes", type=int, default=2, choices=(1, 2), metavar="N",
                        help="2 (the default): after the first cause, every other extension "
                             "is searched beside it for a second significant one, and the "
                             "two are fitted jointly; 1: the first cause only")
    parser.add_argument("--summary-noise", choices=list(SUMMARY_NOISE), default="line",
                        help="a summary table's noise: the scatter of its peaks about a "
                             "straight line in the rate (line, the default), or about the "
                             "line through each peak's neighbours, which assumes no rate law "
                             "(local); the report gives both")
    parser.add_argument("--noise-bias", choices=list(NOISE_BIAS), default=DEFAULT_NOISE_BIAS,
                        help="the bias gauge noise gives a waveform test's features: given "
                             "to the simulated ones too, the test's noise added to every run "
                             "(simulated), or taken off the measured ones as the noisy "
                             f"copies' mean shift (bootstrap); default {DEFAULT_NOISE_BIAS}")
    parser.add_argument("--np", type=int, default=1, help="MPI ranks per run (default 1)")
    parser.add_argument("--jobs", type=int, help="runs at a time (default: cores / ranks)")
    parser.set_defaults(handler=run_diagnose)


def run_diagnose(args) -> int:
    from .diagnose import diagnose
    from .simulate import parse_effects

    report = diagnose(args.data, args.out, resolution=args.resolution, nranks=args.np,
                      jobs=args.jobs, effects=args.effects,
                      max_evaluations=args.max_evaluations, thorough=args.thorough,
                      surrogate=args.surrogate, max_causes=args.max_causes,
                      baseline_effects=parse_effects(args.baseline_effect),
                      summary_noise=args.summary_noise, noise_bias=args.noise_bias,
                      **discretisation_arguments(args))
    causes = " and ".join(report["causes"]) or "none"
    print(f"cause: {report['cause']} (causes: {causes}); {args.out / 'report.md'}")
    return 0


# --------------------------------------------------------------------------- plant


def add_plant_command(subparsers):
    from .simulate import EFFECTS

    parser = subparsers.add_parser(
        "plant", help="a synthetic lab test: simulated with effects planted, noisy, lab files only",
        description="Simulate the test at --rate (or with --amplitude as given) with the "
                    "--effect extensions planted, add white gauge noise (--noise times each "
                    "bar gauge's largest reading and the specimen gauge's reading at the peak "
                    "stress) and write only gauges.csv and test.json into DIR: data for "
                    "testing diagnose blind.")
    parser.add_argument("--rate", type=float, required=True, help="strain rate (1/s)")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")
    parser.add_argument("--effect", action="append", default=[], metavar="NAME=VALUE",
                        help="plant a model extension (repeatable): " + ", ".join(EFFECTS))
    parser.add_argument("--noise", type=float, default=0.01, metavar="F",
                        help="gauge noise as a fraction of each signal (default 0.01)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the noise (default 0)")
    parser.add_argument("--amplitude", type=float, help="pulse amplitude (Pa); default: tuned "
                                                        "to --rate")
    parser.add_argument("--duration", type=float, default=100e-6, help="pulse duration (s)")
    add_resolution_option(parser, "quick")
    parser.add_argument("--np", type=int, default=1, help="MPI ranks (default 1)")
    parser.set_defaults(handler=run_plant)


def run_plant(args) -> int:
    from .planting import plant
    from .simulate import parse_effects

    where = plant(args.out, args.rate, parse_effects(args.effect), noise=args.noise,
                  seed=args.seed, resolution=args.resolution, amplitude=args.amplitude,
                  duration=args.duration, nranks=args.np)
    print(f"wrote {where}")
    return 0


# --------------------------------------------------------------------------- entry point

SUBCOMMANDS = [add_reduce_command, add_reduce_batch_command, add_synth_command,
               add_simulate_command, add_study_command, add_compare_command,
               add_diagnose_command, add_plant_command]


class ArgumentParser(argparse.ArgumentParser):
    """argparse takes "-4e-5" for an option name (it only knows -4 and -0.5 as numbers);
    strains and times are written that way, so negative scientific numbers are values.
    Sub-command parsers inherit this class."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def build_parser() -> argparse.ArgumentParser:
    parser = ArgumentParser(
        prog=PROG, description="PERI-SHPB post-processing of split Hopkinson bar tests.")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for add_command in SUBCOMMANDS:
        add_command(subparsers)
    return parser


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    print(f"{PROG}: warning: {message}", file=sys.stderr)


EXIT_INTERRUPTED = 130          # 128 + SIGINT, as a shell reports Ctrl-C


def main(argv=None) -> int:
    from .lammps import (Interrupted, install_signal_handlers, restore_signal_handlers,
                         stop_all_runs)

    args = build_parser().parse_args(argv)
    previous = install_signal_handlers()
    with warnings.catch_warnings():  # restores showwarning for in-process callers
        warnings.showwarning = _one_line_warning
        try:
            return args.handler(args)
        except PeriShpbError as err:
            # One line, whatever the message: scripts grep stderr.
            print(f"{PROG}: error: {' '.join(str(err).splitlines())}", file=sys.stderr)
            return EXIT_INPUT_ERROR
        except KeyboardInterrupt as err:
            # Ctrl-C (or SIGTERM, SIGHUP): every LAMMPS run is ended, then one line
            stopped = getattr(err, "stopped", 0) + stop_all_runs()
            signum = err.signum if isinstance(err, Interrupted) else 2
            name = "interrupted" if signum == 2 else f"stopped by {err}"
            print(f"{PROG}: {name}" + (f"; ended {stopped} LAMMPS run(s)" if stopped else ""),
                  file=sys.stderr)
            return 128 + signum
        finally:
            restore_signal_handlers(previous)


if __name__ == "__main__":
    sys.exit(main())
