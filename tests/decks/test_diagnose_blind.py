"""diagnose, blind: each case plants one effect, of a strength drawn from the case's seed
within the documented range (doc/peri_shpb_diagnose.rst), in two simulated lab tests with 1%
gauge noise, writes only the lab's files, runs `bin/peri-shpb diagnose` on them and requires
the planted effect named with its parameter within 15%, and no second cause; data from the
baseline model itself must give 'none'. Two cases plant two effects at once
(PAIRS) and require both named, one of them as the cause, with both parameters of the joint
fit within 15%. Quick resolution. Each case is its own ctest entry
(deck.test_diagnose_blind.<case>)."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lmprun import ENV, ROOT

sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.effects import BLIND_PAIRS, EFFECTS, GC_LAWS, blind_strength  # noqa: E402

PEAK_AMPLITUDES = (250e6, 400e6)      # two strikes: two strain rates
NOISE = 0.01
TOLERANCE = 0.15

# name: (seed, ranges the strength is drawn from, log-uniform over their union); the
# effects' from their entries in the registry (python/peri_shpb/effects), so that a new
# effect gets its blind case with its file
CASES = {"null": (11, None)} | {name: (e.blind_seed, list(e.blind_ranges))
                                for name, e in EFFECTS.items()}
# two effects planted together (the registry's BLIND_PAIRS: first+second -> seed)
PAIRS = BLIND_PAIRS
# the single-effect cases that also search for a second cause (and must find none); the
# others stop at the first (--max-causes 1): the second stage costs about half as much again
# as the first, and CI's time is kept for the pairs. The null case has no first cause, so
# no second stage either way.
SECOND_STAGE = {"null", "specimen_modulus"}


def run(*args):
    proc = subprocess.run([str(ROOT / "bin" / "peri-shpb"), *map(str, args)], env=ENV,
                          capture_output=True, text=True, timeout=2700)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc.stdout


# Known defects, tracked in the diagnosis issue, as strict xfails: the day the search finds
# the planted value within the tolerance, the test fails and the mark must go. None at
# present. (bar_dispersion had one on the Hertz model with fixed contact weights: it stopped
# next to its 19 mm start, 18.84 against 22.85 planted; with the contact points' carried
# shares it fits 23.12, +1.2%, CI of 2026-12-18. Its start bias is still the issue's.)
KNOWN_BIAS = {}


def cases():
    return [pytest.param(c, marks=pytest.mark.xfail(strict=True, reason=KNOWN_BIAS[c]))
            if c in KNOWN_BIAS else c for c in [*CASES, *PAIRS]]


def plant_and_diagnose(tmp_path, rng, planted: dict, max_causes: int = 2
                       ) -> tuple[dict, Path]:
    data = tmp_path / "lab"
    for k, amplitude in enumerate(PEAK_AMPLITUDES):
        effect = [a for n, v in planted.items() for a in ("--effect", f"{n}={v:.6g}")]
        run("plant", "--rate", 30, "--amplitude", amplitude, "--noise", NOISE,
            "--seed", int(rng.integers(1 << 30)), "--out", data / f"test{k + 1}", *effect)
    # only what a lab records: nothing in the data names the effect
    for test in data.iterdir():
        assert sorted(p.name for p in test.iterdir()) == ["gauges.csv", "test.json"]
        assert "effect" not in (test / "test.json").read_text()
    out = tmp_path / "diagnosis"
    run("diagnose", data, "--out", out, "--max-causes", max_causes)
    report = json.loads((out / "report.json").read_text())
    for key in ("cause", "causes", "joint_parameters", "parameters", "error_before",
                "error_after", "gain", "evidence"):
        assert key in report
    found = report["parameters"]
    summary = {n: round(p["value"], 3) for n, p in found.items()}
    print(f"planted {planted}, causes {report['causes']}, joint {report['joint_parameters']}, "
          f"first-stage fits {summary}")
    for name, p in found.items():       # shown when the case fails (pytest keeps it otherwise)
        print(f"  {name}: {p['value']:.4g} +- {p['uncertainty']} (curvature "
              f"{p['uncertainty_curvature']}, jackknife {p['uncertainty_jackknife']}) {p['unit']}")
    print(f"  second cause: {report['second_cause']}")
    joint = report.get("joint") or {}
    for name, p in joint.get("parameters", {}).items():
        print(f"  joint {name}: {p['value']:.4g} +- {p['uncertainty']} (held "
              f"{p['uncertainty_held']}) {p['unit']}")
    if joint:
        print(f"  joint correlation {joint['correlation']}, misfit {joint['misfit']}, "
              f"{joint['stopped']}")
    return report, out


@pytest.mark.parametrize("case", cases())
def test_diagnose_names_the_planted_effect(case, tmp_path):
    if case in PAIRS:
        rng = np.random.default_rng(PAIRS[case])
        planted = {n: blind_strength(rng, n) for n in case.split("+")}
        report, out = plant_and_diagnose(tmp_path, rng, planted)
        # both named, in either order: which of the two lowers the misfit more depends on
        # the strengths drawn
        assert report["cause"] in planted, report["evidence"]["reason"]
        assert sorted(report["causes"]) == sorted(planted), report["second_cause"]
        for name, value in planted.items():
            assert report["joint_parameters"][name] == pytest.approx(value, rel=TOLERANCE), \
                report.get("joint")
        return
    seed, ranges = CASES[case]
    rng = np.random.default_rng(seed)
    planted = None if ranges is None else blind_strength(rng, case)
    report, out = plant_and_diagnose(tmp_path, rng, {} if planted is None else {case: planted},
                                     max_causes=2 if case in SECOND_STAGE else 1)
    found = report["parameters"]
    if planted is None:
        assert report["cause"] == "none", report["evidence"]["reason"]
        assert report["causes"] == []
        return
    allowed = GC_LAWS if case in GC_LAWS else {case}
    assert report["cause"] in allowed, report["evidence"]["reason"]
    assert found[case]["value"] == pytest.approx(planted, rel=TOLERANCE), found
    # one effect planted: no second cause (searched only in the SECOND_STAGE cases)
    assert report["causes"] == [report["cause"]], report["second_cause"]
    assert report["second_cause"]["searched"] == (case in SECOND_STAGE)
    # the cause's fit is what lowers the errors: the peak is no worse than before
    gain = report["gain"]["peak_stress_MPa"]
    assert gain["rms"] >= -1.0
    assert (out / "report.md").read_text().startswith("# Diagnosis: ")
    assert (out / "figures" / "misfit_profiles.png").stat().st_size > 10000
