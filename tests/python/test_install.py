"""The package installs with pip, offline, and works from outside the checkout: the
`peri-shpb` entry point, a reduce, the decks and potentials as package data, and clear
errors when LAMMPS or the decks cannot be found (issue 15)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    target = tmp_path_factory.mktemp("site")
    proc = subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation",
                           "--no-deps", "--no-cache-dir", "--no-index", "--quiet",
                           "--target", str(target), str(ROOT)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return target


def outside(installed, tmp_path, *args, **env_extra):
    """Run the installed peri-shpb in tmp_path, with nothing of the checkout on the path."""
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "PYTHONPATH": str(installed),
           **env_extra}
    return subprocess.run([str(installed / "bin" / "peri-shpb"), *args], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120)


def test_entry_point_help_and_a_reduce_outside_the_checkout(installed, tmp_path):
    helped = outside(installed, tmp_path, "--help")
    assert helped.returncode == 0, helped.stderr
    for command in ("reduce", "simulate", "study", "diagnose"):
        assert command in helped.stdout
    # the package imported is the installed copy, not the checkout's
    where = subprocess.run([sys.executable, "-c", "import peri_shpb; print(peri_shpb.__file__)"],
                           cwd=tmp_path, env={"PYTHONPATH": str(installed)},
                           capture_output=True, text=True)
    assert Path(where.stdout.strip()).parent == installed / "peri_shpb"
    assert outside(installed, tmp_path, "synth", "case").returncode == 0
    reduced = outside(installed, tmp_path, "reduce", "case")
    assert reduced.returncode == 0, reduced.stderr
    assert json.loads(reduced.stdout)["peak_stress_MPa"] == pytest.approx(400.0, rel=1e-3)


def test_decks_and_potentials_are_package_data(installed, tmp_path):
    share = installed / "peri_shpb" / "share"
    for name in ("examples/shpb/in.shpb", "examples/brazil/brazil.include",
                 "examples/brazil/in.brazil_53.61", "examples/brazil/data/tests.csv",
                 "potentials/ZrB2-SiC.peri", "potentials/SHPB-bars.txt"):
        assert (share / name).read_bytes() == (ROOT / name).read_bytes(), name
    # the study's default data is the packaged Table 2: a rate it lacks is named with its rates
    proc = outside(installed, tmp_path, "study", "--rates", "99", "--out", "s")
    assert proc.returncode == 2
    assert "no test at 99 1/s" in proc.stderr and "13.48" in proc.stderr
    assert str(share / "examples" / "brazil" / "data" / "tests.csv") in proc.stderr


def test_missing_lammps_and_bad_root_are_one_line_errors(installed, tmp_path):
    proc = outside(installed, tmp_path, "simulate", "--rate", "20", "--resolution", "quick",
                   "--out", "sim")
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "peri-shpb: error: cannot find LAMMPS: set PERI_SHPB_LMP to an lmp that loads the "
        "PERI-SHPB plugin (the checkout's bin/lmp does), or PERI_SHPB_ROOT to a built "
        "PERI-SHPB checkout"]
    proc = outside(installed, tmp_path, "simulate", "--rate", "20", "--out", "sim",
                   PERI_SHPB_LMP=str(tmp_path / "no-lmp"))
    assert proc.returncode == 2 and "PERI_SHPB_LMP=" in proc.stderr and "no such" in proc.stderr
    proc = outside(installed, tmp_path, "study", "--out", "s", PERI_SHPB_ROOT=str(tmp_path))
    assert proc.returncode == 2
    assert f"PERI_SHPB_ROOT={tmp_path} is not a PERI-SHPB tree" in proc.stderr
