"""simulate --effect: parsing, checks and the deck variables each effect sets."""

import pytest

from peri_shpb import cli
from peri_shpb.errors import PeriShpbError
from peri_shpb.simulate import EFFECTS, effect_variables, parse_effects


def test_every_effect_parses_and_maps_to_its_deck_variable():
    dx = 5e-4
    effects = parse_effects(["rate_gc_linear=27.13", "specimen_modulus=450",
                             "contact_compliance=10", "bar_dispersion=19"])
    assert effects == {"rate_gc_linear": 27.13, "specimen_modulus": 450.0,
                       "contact_compliance": 10.0, "bar_dispersion": 19.0}
    assert effect_variables(effects, dx) == pytest.approx(
        {"gc_a": 27.13, "youngs": 450e9, "interface_k": 10e12, "disp_d": 0.019})
    assert effect_variables(parse_effects(["rate_gc_power=0.8"]), dx) == {"gc_n": 0.8}
    assert parse_effects(["rate_gc_linear=0"]) == {"rate_gc_linear": 0.0}   # a = 0 is allowed
    assert set(EFFECTS) == {"rate_gc_linear", "rate_gc_power", "specimen_modulus",
                            "contact_compliance", "bar_dispersion"}


@pytest.mark.parametrize("items, message", [
    (["foo=1"], "NAME one of"),
    (["specimen_modulus"], "NAME one of"),
    (["specimen_modulus=abc"], "not a number"),
    (["specimen_modulus=0"], "must be > 0"),
    (["rate_gc_linear=-1"], "must be >= 0"),
    (["bar_dispersion=nan"], "must be > 0"),
    (["bar_dispersion=19", "bar_dispersion=20"], "given twice"),
    (["rate_gc_linear=1", "rate_gc_power=1"], "use one"),
])
def test_bad_effects_give_clear_errors(items, message):
    with pytest.raises(PeriShpbError, match=message):
        parse_effects(items)


def test_the_command_line_rejects_a_bad_effect_before_running(tmp_path, capsys):
    status = cli.main(["simulate", "--rate", "30", "--out", str(tmp_path / "x"),
                       "--effect", "stiffer=2"])
    assert status == 2
    assert "--effect 'stiffer=2'" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
