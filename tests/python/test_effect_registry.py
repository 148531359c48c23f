"""The effect library is one registry (python/peri_shpb/effects, issue 16): each effect one
file with one entry, checked when registered; simulate, diagnose, the blind tests and the
docs' tables all read it."""

import dataclasses
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from peri_shpb import diagnose, simulate
from peri_shpb.effects import EFFECTS, MODULES, Effect, Search, registry
from peri_shpb.errors import PeriShpbError

ROOT = Path(__file__).resolve().parents[2]


def module(effect, name="peri_shpb.effects.fake"):
    m = types.ModuleType(name)
    m.EFFECT = effect
    return m


def fake_effect(**changes):
    base = Effect(name="interface_friction", unit="-", description="friction", parameter="mu (-)",
                  symbol="mu", variable="mu", to_deck=lambda v, dx: v, lower=0.0,
                  search=Search("interface_friction", log=False, bounds=(0.01, 1.0), step=0.1,
                                baseline="mu = 0"),
                  start=lambda d: 0.2, signature="none yet", blind_ranges=((0.1, 0.3),),
                  blind_seed=99)
    return dataclasses.replace(base, **changes)


def test_every_command_reads_the_one_registry():
    assert simulate.EFFECTS is EFFECTS
    assert set(diagnose.CANDIDATES) == set(EFFECTS)
    assert all(diagnose.CANDIDATES[n] is e.search for n, e in EFFECTS.items())
    assert [m.EFFECT.name for m in MODULES] == list(EFFECTS)


def test_a_new_effect_is_one_module_and_one_line():
    effects = registry((*MODULES, module(fake_effect())))
    assert list(effects)[-1] == "interface_friction"
    assert effects["interface_friction"].blind_text() == "mu in 0.1-0.3"


@pytest.mark.parametrize("changes, message", [
    ({"start": None}, "no start rule"),
    ({"search": Search("other", False, (0.01, 1.0), 0.1, "")}, "bad search bounds"),
    ({"search": Search("interface_friction", False, (1.0, 0.5), 0.1, "")}, "bad search bounds"),
    ({"lower": 0.5}, "bad search bounds"),
    ({"blind_ranges": ((0.5, 2.0),)}, "blind ranges outside"),
    ({"blind_ranges": ()}, "blind ranges outside"),
])
def test_a_malformed_entry_is_refused_when_registered(changes, message):
    with pytest.raises((TypeError, ValueError), match=message):
        registry((module(fake_effect(**changes)),))


def test_a_module_without_an_entry_or_a_name_twice_is_refused():
    with pytest.raises(TypeError, match="defines no EFFECT"):
        registry((types.ModuleType("peri_shpb.effects.empty"),))
    with pytest.raises(ValueError, match="registered twice"):
        registry((module(fake_effect()), module(fake_effect(), "peri_shpb.effects.again")))


def test_diagnose_refuses_an_effect_the_registry_does_not_hold():
    tests = [diagnose.MeasuredTest("t", "summary", 30.0, np.array([300.0]), np.array([1.0]),
                                   np.array([1.0]))]
    with pytest.raises(PeriShpbError, match="no start rule for effect 'interface_friction'"):
        diagnose.start_value("interface_friction", tests, np.array([[50.0]]))


def test_the_docs_tables_are_those_of_the_registry():
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "effects_doc.py"), "--check"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    text = (ROOT / "doc" / "effects_library.inc").read_text()
    for e in EFFECTS.values():
        assert f"``{e.name}``" in text and e.range_text() in text
    doc = (ROOT / "doc" / "peri_shpb_diagnose.rst").read_text()
    assert ".. include:: effects_library.inc" in doc and ".. include:: effects_blind.inc" in doc


def test_the_blind_pairs_are_registered_effects_that_can_act_together():
    from peri_shpb.effects import BLIND_PAIRS, clash
    assert len(BLIND_PAIRS) >= 2
    assert len(set(BLIND_PAIRS.values())) == len(BLIND_PAIRS)        # a seed each
    for pair in BLIND_PAIRS:
        names = pair.split("+")
        assert len(names) == 2 and all(n in EFFECTS for n in names), pair
        assert clash(names) is None, pair
    # two laws of G_c cannot: each would set G_c
    assert "both set G_c" in clash(["rate_gc_linear", "rate_gc_power"])
    with pytest.raises(PeriShpbError, match="both set G_c"):
        simulate.parse_effects(["rate_gc_linear=30", "rate_gc_power=1"])
