"""--horizon and --contact: the discretisation besides the spacing, checked before any run,
and the run directories that keep discretisations apart (issue 12)."""

import re

import pytest

from peri_shpb import cli
from peri_shpb.errors import PeriShpbError
from peri_shpb.simulate import discretisation_tag, discretisation_variables


def test_variables_of_a_discretisation():
    assert discretisation_variables(4e-4, None, "penalty") == dict(
        dx=4e-4, horizon=0, contact_law="penalty")
    assert discretisation_variables(3e-4, 1.2e-3, "hertz") == dict(
        dx=3e-4, horizon=1.2e-3, contact_law="hertz")


@pytest.mark.parametrize("horizon, contact, message", [
    (1.2e-3, "glue", "unknown contact 'glue': use hertz, penalty"),
    (1.2, "hertz", "give the horizon in m"),             # mm given for m
    (float("nan"), "hertz", "give the horizon in m"),
    (-1e-3, "penalty", "give the horizon in m"),
    (2e-4, "hertz", "below the spacing"),
])
def test_bad_discretisation_is_refused(horizon, contact, message):
    with pytest.raises(PeriShpbError, match=message):
        discretisation_variables(4e-4, horizon, contact)


def test_run_directories_keep_discretisations_apart():
    tags = {discretisation_tag("default", h, c)
            for h in (None, 1.2e-3, 0.6e-3) for c in ("penalty", "hertz")}
    assert len(tags) == 6
    # the name says what differs from the default discretisation (1.2 mm, hertz)
    assert discretisation_tag("default", 1.2e-3, "hertz") == "default"
    assert discretisation_tag("quick", None, "penalty") == "quick-h3dx-penalty"
    assert discretisation_tag("quick", 0.6e-3, "hertz") == "quick-h0.6mm"


def test_the_default_discretisation_is_the_objective_one():
    """A fixed horizon of 1.2 mm and the Hertz contact, unless the user asks for the original
    model (--horizon 3dx --contact penalty)."""
    from peri_shpb.simulate import (DEFAULT_CONTACT, DEFAULT_HORIZON_M, RESOLUTIONS,
                                    resolve_horizon)

    parser = cli.build_parser()
    args = parser.parse_args(["simulate", "--rate", "13.48", "--out", "x"])
    assert (resolve_horizon(args.resolution, args.horizon), args.contact) \
        == (DEFAULT_HORIZON_M, DEFAULT_CONTACT) == (1.2e-3, "hertz")
    # the named resolutions are whole numbers of spacings to the default horizon
    assert [round(DEFAULT_HORIZON_M / RESOLUTIONS[n], 9) for n in ("quick", "default", "fine")] \
        == [3, 4, 5]
    args = parser.parse_args(["study", "--out", "x", "--horizon", "3dx", "--contact", "penalty"])
    assert (args.horizon, args.contact) == (None, "penalty")
    assert discretisation_variables(4e-4, args.horizon, args.contact)["horizon"] == 0


@pytest.mark.parametrize("argv, message", [
    (["simulate", "--rate", "13.48", "--out", "x", "--horizon", "3"], "give the horizon in m"),
    (["study", "--out", "x", "--horizon", "1e-5", "--rates", "13.48,53.61"],
     "below the spacing"),
    (["diagnose", "x", "--out", "y", "--horizon", "9"], "give the horizon in m"),
])
def test_cli_refuses_a_bad_horizon_before_running(tmp_path, capsys, argv, message):
    argv = [a if a not in ("x", "y") else str(tmp_path / a) for a in argv]
    assert cli.main(argv) == 2
    assert message in capsys.readouterr().err


def test_cli_refuses_a_horizon_that_is_neither_a_length_nor_3dx(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["simulate", "--rate", "13.48", "--out", "x", "--horizon", "3 dx"])
    assert stop.value.code == 2
    assert "give the horizon in m (e.g. 1.2e-3), 3dx" in capsys.readouterr().err


def test_cli_refuses_an_unknown_contact(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["simulate", "--rate", "13.48", "--out", "x", "--contact", "glue"])
    assert stop.value.code == 2
    assert "invalid choice: 'glue'" in capsys.readouterr().err


def test_a_resolution_is_a_name_or_a_spacing_in_metres():
    from peri_shpb.errors import PeriShpbError
    from peri_shpb.simulate import RESOLUTIONS, spacing

    assert spacing("fine") == RESOLUTIONS["fine"]
    # a convergence study at a fixed horizon needs spacings between the names (m = 5 at 1.2 mm)
    assert spacing("2.4e-4") == 2.4e-4
    for bad, message in (("0.24", "a spacing in mm given for m?"), ("1e-6", "between"),
                         ("nan", "between"), ("fine-ish", "unknown resolution 'fine-ish'")):
        with pytest.raises(PeriShpbError, match=re.escape(message)):
            spacing(bad)


def test_cli_takes_a_spacing_as_resolution_and_refuses_a_bad_one(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["simulate", "--rate", "13.48", "--out", "x", "--resolution", "0.24"])
    assert stop.value.code == 2
    assert "a spacing in mm given for m?" in capsys.readouterr().err


def test_the_paper_resolutions_are_the_papers_configuration():
    """--resolution paper: 120 000 particles' worth of spacing over the disc and a horizon of
    1.01 cell diagonals (about 0.26 mm, 1.75 spacings) with partial volumes and the isotropic
    correction; paper-fine: the same horizon at 2.5 spacings. An explicit --horizon still wins."""
    import math

    from peri_shpb.simulate import (PAPER_DG, PAPER_HORIZON_M, RESOLUTIONS, configuration_dg,
                                    resolve_horizon)

    dx = RESOLUTIONS["paper"]
    assert math.pi * 0.005 ** 2 * 0.005 / dx ** 3 == pytest.approx(120000, rel=1e-12)
    assert PAPER_HORIZON_M == pytest.approx(1.01 * math.sqrt(3) * dx, rel=1e-12)
    assert PAPER_HORIZON_M == pytest.approx(0.2597e-3, rel=1e-3)
    assert PAPER_HORIZON_M / RESOLUTIONS["paper-fine"] == pytest.approx(2.5, rel=1e-12)
    parser = cli.build_parser()
    args = parser.parse_args(["study", "--out", "x", "--resolution", "paper"])
    assert resolve_horizon(args.resolution, args.horizon) == PAPER_HORIZON_M
    variables = discretisation_variables(dx, PAPER_HORIZON_M, "hertz", "paper")
    assert variables["dg"] == PAPER_DG == configuration_dg("paper-fine")
    assert "dg" not in discretisation_variables(3e-4, 1.2e-3, "hertz", "default")
    args = parser.parse_args(["study", "--out", "x", "--resolution", "paper", "--horizon",
                              "1.2e-3"])
    assert resolve_horizon(args.resolution, args.horizon) == 1.2e-3
    args = parser.parse_args(["study", "--out", "x", "--horizon", "resolution"])
    assert resolve_horizon(args.resolution, args.horizon) == 1.2e-3
    # the run directories of a configuration at its own horizon carry no horizon suffix
    assert discretisation_tag("paper", PAPER_HORIZON_M, "hertz") == "paper"
    assert discretisation_tag("paper", 1.2e-3, "hertz") == "paper-h1.2mm"
