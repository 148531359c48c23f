"""The flattened-disc option of examples/brazil/brazil.include (issue 12): `-var flat` cuts two
flats of loading angle 2 alpha across the loading axis, the bars load them through fix
shpb/bar's *flat* surface, and the run directory reduces with the flattened disc's factor."""

import math
import sys

import numpy as np
import pytest

from lmprun import ROOT, run_ok

sys.path.insert(0, str(ROOT / "python"))

DX = 5e-4


def run_disc(workdir, flat):
    deck = (ROOT / "examples" / "brazil" / "in.brazil_53.61").read_text()
    variables = {"include": ROOT / "examples" / "brazil" / "brazil.include", "dx": DX,
                 "flat": flat, "tmax": 4e-6, "tpost": 0, "chunk": 100, "ndump": 10 ** 9}
    args = []
    for k, v in variables.items():
        args += ["-var", k, str(v)]
    return run_ok(deck, workdir, name="in.brazil_53.61", extra_args=args)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    return {flat: run_disc(tmp_path_factory.mktemp(f"flat{flat}"), flat) for flat in (0, 40)}


def created(run):
    return int(next(line.split()[1] for line in run.log.splitlines()
                    if line.startswith("Created") and line.endswith("atoms")))


def lattice_disc(flat):
    """The particles of the cut disc, counted on the same lattice as create_atoms fills it."""
    radius, thickness = 0.005, 0.005
    k = np.arange(-12, 13)
    x, y, z = np.meshgrid(k * DX, k * DX, np.arange(0, 11) * DX, indexing="ij")
    inside = (x ** 2 + y ** 2 <= radius ** 2 * (1 + 1e-12)) & (z <= thickness * (1 + 1e-12))
    if flat:
        inside &= np.abs(y) <= radius * math.cos(math.radians(flat / 2)) * (1 + 1e-12)
    return int(inside.sum())


def test_the_flats_remove_the_rows_beyond_them(runs):
    plain, flat = created(runs[0]), created(runs[40])
    # R cos 20 degrees = 4.70 mm: the rows at |y| = 5.0 mm (one particle a layer at 0.5 mm)
    # go, the rows at 4.5 mm stay
    assert plain == lattice_disc(0)
    assert flat == lattice_disc(40) < plain


def test_the_bars_load_the_flats_and_the_reduction_knows_the_angle(runs):
    from peri_shpb.reduce import flattened_disc_factor
    from peri_shpb.rundir import load_run

    # the command as LAMMPS ran it, variables substituted: the last echo of the line
    command = [line for line in runs[40].log.splitlines()
               if line.startswith("fix") and "shpb/bar incident" in line][-1]
    assert " flat 40 " in command + " "
    assert load_run(runs[40].workdir, 53.61).setup.specimen_flat_angle_deg == 40.0
    assert load_run(runs[0].workdir, 53.61).setup.specimen_flat_angle_deg is None
    assert flattened_disc_factor(40.0) == pytest.approx(0.8415, abs=1e-4)


def test_a_flat_with_the_penalty_contact_is_refused(tmp_path):
    """The flats are known to the bars through the true surface: the penalty contact (on
    particle centres) would load them without the reduction knowing the angle."""
    from lmprun import run

    deck = (ROOT / "examples" / "brazil" / "in.brazil_53.61").read_text()
    args = ["-var", "include", str(ROOT / "examples" / "brazil" / "brazil.include"),
            "-var", "dx", str(DX), "-var", "flat", "30", "-var", "contact_law", "penalty",
            "-var", "tmax", "1e-6"]
    result = run(deck, tmp_path, name="in.brazil_53.61", extra_args=args)
    assert result.returncode != 0
    assert "flat needs a contact on the true surface" in result.log
    assert not (tmp_path / "incident_bar.csv").exists()
