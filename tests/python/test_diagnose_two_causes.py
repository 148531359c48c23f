"""diagnose's second cause and joint fit (diagnose.further_causes), end to end on a summary
table against a fake simulator: a closed-form peak with two effects planted at once, so that
the whole path (first stage, the second searched beside the first held, the joint fit by
turns, report.json's causes and joint_parameters) runs in seconds without LAMMPS."""

import json
import math
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "python"))
import peri_shpb.diagnose as diagnose_module  # noqa: E402
from peri_shpb.data import write_summary  # noqa: E402
from peri_shpb.diagnose import (JOINT_MIN_TURNS, JOINT_TURNS, diagnose,  # noqa: E402
                                 further_causes)
from peri_shpb.effects import BASELINE_GC, EFFECTS  # noqa: E402

RATES = np.array([13.48, 17.91, 24.47, 29.96, 30.45, 35.17, 45.17, 53.61])


def fake_peak(rate: float, effects: dict) -> float:
    """The peak grows linearly with G_c at the rate (so that a linear law of G_c gives a
    table on a straight line in the rate, and the noise diagnose estimates from the scatter
    about one is the planted noise); a softer specimen lowers every peak by the same stress
    (a signature apart from the law's), bar dispersion lowers it in proportion to the rate;
    contact compliance does nothing."""
    gc = BASELINE_GC
    for name, value in effects.items():
        law = EFFECTS[name].gc_at_rate
        if law is not None:
            gc = law(value, rate)
    peak = 100.0 + 0.4 * gc
    if "specimen_modulus" in effects:
        peak += 100.0 * math.log(effects["specimen_modulus"] / 500.0)
    if "bar_dispersion" in effects:
        peak *= 1.0 - 2e-5 * effects["bar_dispersion"] * rate
    return peak


class FakeSimulator:
    """What diagnose() asks of diagnose.Simulator, with fake_peak for the runs."""

    def __init__(self, *args, **kwargs):
        self.made = self.reused = self.lammps_runs = 0
        self.surfaces = None
        self.surrogate_std = []
        self.evaluated = []          # the effects of every evaluation, in order
        self.pool = type("Pool", (), {"shutdown": lambda self: None})()

    def evaluate(self, tests, effects):
        self.evaluated.append(dict(effects))
        self.made += len(tests)
        return np.array([np.array([fake_peak(t.rate, effects)]) for t in tests], dtype=object)

    read = evaluate


def table(tmp_path, effects, noise=0.005, seed=3):
    rng = np.random.default_rng(seed)
    peaks = [fake_peak(r, effects) * (1 + noise * rng.standard_normal()) for r in RATES]
    data = tmp_path / "table"
    data.mkdir()
    write_summary(data / "tests.csv", RATES, peaks)
    return data


@pytest.fixture
def fake(monkeypatch):
    made = []

    def build(*args, **kwargs):
        made.append(FakeSimulator())
        return made[-1]

    monkeypatch.setattr(diagnose_module, "Simulator", build)
    return made


def test_two_planted_effects_are_both_named_and_fitted_jointly(tmp_path, fake):
    truth = {"rate_gc_linear": 30.0, "specimen_modulus": 350.0}
    report = diagnose(table(tmp_path, truth), tmp_path / "out", quiet=True, max_evaluations=8)
    assert report["cause"] == "rate_gc_linear"
    assert report["causes"] == ["rate_gc_linear", "specimen_modulus"]
    second = report["second_cause"]
    assert second["cause"] == "specimen_modulus" and second["searched"]
    # the other law of G_c cannot act beside the first: it is not searched
    assert "rate_gc_power" not in second["extensions"]
    assert set(second["held"]) == {"rate_gc_linear"}
    joint = report["joint_parameters"]
    for name, value in truth.items():
        assert joint[name] == pytest.approx(value, rel=0.10), report["joint"]
    # the joint fit is at least as good as the first cause alone, and it is what lowers the
    # peak errors
    assert report["joint"]["misfit"] <= second["misfit_with_first_cause"]
    assert report["error_after"]["peak_stress_MPa"]["rms_percent"] <= \
        report["evidence"]["extensions"]["rate_gc_linear"]["error_after"][
            "peak_stress_MPa"]["rms_percent"]
    # each cause is searched at least once with the other held at its joint value
    turns = report["joint"]["turns"]
    assert JOINT_MIN_TURNS <= len(turns) <= JOINT_TURNS
    assert {t["effect"] for t in turns[:2]} == set(truth), turns
    # every evaluation of a later stage holds the first cause beside the searched effect
    evaluated = fake[0].evaluated
    later = [e for e in evaluated if len(e) == 2]
    assert later and all("rate_gc_linear" in e for e in later)
    saved = json.loads((tmp_path / "out" / "report.json").read_text())
    assert saved["causes"] == report["causes"]
    assert "Second cause" in (tmp_path / "out" / "report.md").read_text()


def test_the_joint_fit_searches_each_cause_at_the_others_joint_value(tmp_path, fake,
                                                                    monkeypatch):
    """A first turn that hardly moves the first cause does not end the joint fit: the second
    was fitted beside the first's first-order re-fit only, so it gets its own turn at the
    first's joint value (with any tolerance, as here one no turn can miss)."""
    monkeypatch.setattr(diagnose_module, "JOINT_TOLERANCE", 1e9)
    truth = {"rate_gc_linear": 30.0, "specimen_modulus": 350.0}
    report = diagnose(table(tmp_path, truth), tmp_path / "out", quiet=True, max_evaluations=8)
    turns = report["joint"]["turns"]
    assert [t["effect"] for t in turns] == ["rate_gc_linear", "specimen_modulus"]
    # held at turn 1's best run, which the joint value is read beside
    assert turns[1]["held"] == {"rate_gc_linear": pytest.approx(
        report["joint_parameters"]["rate_gc_linear"], rel=0.05)}
    assert report["joint"]["stopped"].startswith("converged after 2 turns")


def test_the_joint_fit_quotes_the_correlation_of_its_two_causes(tmp_path, fake):
    """The correlation of the two coordinates is the Gauss-Newton one of the fake's own
    derivatives at the joint fit (a larger a and a stiffer disc both raise every peak: they
    anti-correlate), and each quoted uncertainty is its held one widened by
    1 / sqrt(1 - rho^2)."""
    truth = {"rate_gc_linear": 30.0, "specimen_modulus": 350.0}
    data = table(tmp_path, truth)
    report = diagnose(data, tmp_path / "out", quiet=True, max_evaluations=8)
    joint = report["joint"]
    rho = joint["correlation"]
    rows = np.loadtxt(data / "tests.csv", delimiter=",", skiprows=1)
    measured = rows[:, 1]
    noise = report["evidence"]["noise"]["summary"]["relative_noise_of_peaks"]
    weights = 1.0 / ((noise * measured) ** 2 + (0.01 * measured) ** 2)
    fitted = report["joint_parameters"]
    slopes = []
    for name in fitted:            # d peak / du by central differences of the fake
        search = diagnose_module.CANDIDATES[name]
        u = search.to_u(fitted[name])
        h = 1e-4
        up = {**fitted, name: search.to_value(u + h)}
        down = {**fitted, name: search.to_value(u - h)}
        slopes.append([(fake_peak(r, up) - fake_peak(r, down)) / (2 * h) for r in RATES])
    j = np.array(slopes)
    covariance = np.linalg.inv((j * weights) @ j.T)
    expected = covariance[0, 1] / math.sqrt(covariance[0, 0] * covariance[1, 1])
    assert expected < -0.3              # the two effects are far from independent here
    assert rho == pytest.approx(expected, abs=0.05), joint
    for entry in joint["parameters"].values():
        assert entry["uncertainty"] == pytest.approx(
            entry["uncertainty_held"] / math.sqrt(1 - rho ** 2))
    assert set(joint["uncertainty_gauss_newton"]) == set(fitted)
    assert f"correlation of the two {rho:+.2f}" in (tmp_path / "out" / "report.md").read_text()


def test_one_planted_effect_gives_one_cause(tmp_path, fake):
    report = diagnose(table(tmp_path, {"rate_gc_linear": 30.0}), tmp_path / "out", quiet=True,
                      max_evaluations=8)
    assert report["causes"] == ["rate_gc_linear"]
    assert report["second_cause"]["searched"] and report["second_cause"]["cause"] == "none"
    assert report["joint_parameters"] == {
        "rate_gc_linear": report["parameters"]["rate_gc_linear"]["value"]}
    assert "joint" not in report


def test_max_causes_1_searches_no_second_cause(tmp_path, fake):
    truth = {"rate_gc_linear": 30.0, "specimen_modulus": 350.0}
    report = diagnose(table(tmp_path, truth), tmp_path / "out", quiet=True, max_causes=1)
    assert report["causes"] == ["rate_gc_linear"]
    assert report["second_cause"] == {"searched": False, "reason": "--max-causes 1"}
    assert all(len(e) <= 1 for e in fake[0].evaluated)


def test_no_cause_no_second_search(tmp_path, fake):
    report = diagnose(table(tmp_path, {}), tmp_path / "out", quiet=True)
    assert report["cause"] == "none" and report["causes"] == []
    assert report["joint_parameters"] == {}
    assert not report["second_cause"]["searched"]


def test_a_cause_nothing_can_join_ends_the_search(tmp_path):
    class Only:
        fits = {}
    result = further_causes("rate_gc_linear", ["rate_gc_linear", "rate_gc_power"], Only,
                            None, print, None, None)
    assert result.causes == ["rate_gc_linear"] and result.second_stage is None
    assert "no other extension can act beside rate_gc_linear" in result.reason


def test_max_causes_must_be_1_or_2(tmp_path):
    with pytest.raises(Exception, match="--max-causes must be 1 or 2"):
        diagnose(tmp_path, tmp_path / "out", max_causes=3)


def test_the_studys_report_names_both_causes(tmp_path, fake):
    from peri_shpb.study import diagnose_data
    from peri_shpb.study_report import diagnosis_section
    truth = {"rate_gc_linear": 30.0, "specimen_modulus": 350.0}
    tests = [SimpleNamespace(rate=r, peak_MPa=fake_peak(r, truth)) for r in RATES]
    options = SimpleNamespace(diagnose="quick", ranks=1, quiet=True, horizon=None,
                              contact="hertz", surrogate=False, max_causes=2,
                              summary_noise="line")
    digest = diagnose_data(tmp_path, tests, options, jobs=1)
    assert digest["causes"] == ["rate_gc_linear", "specimen_modulus"]
    text = diagnosis_section(digest)
    assert "A second cause" in text and "**specimen_modulus**" in text
    assert "Joint fit: rate_gc_linear = " in text


def test_a_known_property_of_the_set_up_is_part_of_the_baseline(tmp_path, fake):
    # the bars disperse (19 mm) and the lab knows it: in every run, and not a candidate
    truth = {"bar_dispersion": 19.0, "rate_gc_linear": 30.0}
    report = diagnose(table(tmp_path, truth), tmp_path / "out", quiet=True, max_evaluations=8,
                      baseline_effects={"bar_dispersion": 19.0})
    assert all(e.get("bar_dispersion") == 19.0 for e in fake[0].evaluated)
    assert "bar_dispersion" not in report["parameters"]
    assert report["baseline_model"]["effects"] == {"bar_dispersion": 19.0}
    assert report["baseline_model"]["bar_dispersion"] == "19 mm"
    assert report["cause"] == "rate_gc_linear"
    assert report["parameters"]["rate_gc_linear"]["value"] == pytest.approx(30.0, rel=0.05)
    assert report["causes"] == ["rate_gc_linear"]


@pytest.mark.parametrize("kwargs, message", [
    ({"baseline_effects": {"rate_gc_linear": 30.0}, "effects": ["rate_gc_linear"]},
     "part of the baseline"),
    ({"baseline_effects": {"rate_gc_linear": 30.0, "rate_gc_power": 1.0}}, "both set G_c"),
    ({"baseline_effects": {"nonsense": 1.0}}, "unknown effect"),
])
def test_baseline_effects_are_checked(tmp_path, kwargs, message):
    with pytest.raises(Exception, match=message):
        diagnose(tmp_path, tmp_path / "out", **kwargs)


def test_a_joint_fit_that_stops_at_its_first_turn_keeps_the_second_cause_of_the_second_stage():
    # the first turn did not move the first cause: the second stays where the second stage
    # fitted it, and the report must say so (a CI pair once failed here)
    from peri_shpb.diagnose import FurtherCauses, Stage, causes_entries
    from peri_shpb.selection import fit_extension

    def stage(label, name, centre, held):
        measured, sigma = np.array([[100.0], [200.0]]), np.array([[1.0], [2.0]])
        us = [centre - 0.1, centre, centre + 0.1]
        feats = [measured * (1 + 0.5 * (u - centre) ** 2) for u in us]
        fit = fit_extension(name, us, feats, measured, sigma, np.array([50.0, 50.0]), dof=1)
        return Stage(label, {name: held}, {**held, name: 1.0}, {name: fit},
                     {name: dict(zip(us, feats))}, measured, np.array([50.0, 50.0]))

    second = stage("second cause", "specimen_modulus", math.log(350.0),
                   {"rate_gc_linear": 30.0})
    turn = stage("joint fit, turn 1", "rate_gc_linear", math.log(30.0),
                 {"specimen_modulus": 350.0})
    further = FurtherCauses("rate_gc_linear", second, "specimen_modulus", "significant",
                            turns=[turn], stopped="converged after 1 turn(s)")
    tests = [SimpleNamespace(kind="summary", values=np.array([100.0]), sigma=np.array([1.0])),
             SimpleNamespace(kind="summary", values=np.array([200.0]), sigma=np.array([2.0]))]
    entries = causes_entries(tests, "rate_gc_linear",
                             {"rate_gc_linear": {"value": 29.0}}, further, 2)
    assert entries["causes"] == ["rate_gc_linear", "specimen_modulus"]
    joint = entries["joint"]["parameters"]
    assert joint["specimen_modulus"]["fitted_in"] == "second cause"
    assert joint["rate_gc_linear"]["fitted_in"] == "joint fit, turn 1"
    assert entries["joint_parameters"]["specimen_modulus"] == pytest.approx(350.0, rel=1e-6)
    assert entries["joint_parameters"]["rate_gc_linear"] == pytest.approx(30.0, rel=1e-6)
    # the features are flat in both coordinates at the fits: no correlation can be had, the
    # report says so and quotes the turns' own uncertainties
    assert entries["joint"]["correlation"] is None
    assert "could not be estimated" in entries["joint"]["uncertainty_note"]
    for entry in joint.values():
        assert entry["uncertainty"] == entry["uncertainty_held"]
