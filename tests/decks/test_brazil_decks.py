"""examples/brazil: every per-rate deck runs by itself with bin/lmp, and the 53.61 1/s deck
at its own settings (the default resolution, the study's pulse and G_c) gives the measured
peak of Table 2 within 1% and its strain rate within 3%, reduced as a lab test (issue 5);
the original model's lattice-offset sensitivity (issue 12)."""

import shutil
import subprocess
import sys

import pytest

from lmprun import ENV, LMP, ROOT

sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.data import load_test, write_test  # noqa: E402
from peri_shpb.reduce import reduce_test  # noqa: E402
from peri_shpb.simulate import assemble_test  # noqa: E402

DECKS = ROOT / "examples" / "brazil"
RATES = ["13.48", "17.91", "24.47", "29.96", "30.45", "35.17", "45.17", "53.61"]
TABLE_2 = dict(zip(RATES, [230.85, 281.81, 267.48, 357.65, 361.34, 382.16, 410.25, 498.14]))


def run_deck(rate, workdir, *variables, nranks=1):
    workdir.mkdir(parents=True, exist_ok=True)
    for name in (f"in.brazil_{rate}", "brazil.include"):
        shutil.copy(DECKS / name, workdir / name)
    cmd = [str(LMP), "-in", f"in.brazil_{rate}", "-log", "log.lammps", "-screen", "none"]
    if nranks > 1:
        cmd = ["mpirun", "-np", str(nranks), "--oversubscribe", *cmd]
    for key, value in variables:
        cmd += ["-var", key, str(value)]
    proc = subprocess.run(cmd, cwd=workdir, env=ENV, capture_output=True, text=True,
                          timeout=600)
    log = (workdir / "log.lammps").read_text(errors="replace")
    assert proc.returncode == 0, proc.stdout[-1500:] + log[-1500:]
    return log


@pytest.mark.parametrize("rate", RATES)
def test_each_deck_runs_by_itself(rate, tmp_path):
    # a coarse lattice with its own horizon of 3 spacings (the default 1.2 mm would be 1.2
    # spacings, below the bonds' stable time step at the deck's 0.5 dx/c0)
    log = run_deck(rate, tmp_path, ("dx", 1e-3), ("horizon", 0), ("tmax", 4e-6), ("tpost", 0))
    assert f"rate constant {rate}" in log
    for name in ("incident_bar.csv", "transmitted_bar.csv", "specimen_gauge.txt",
                 "damage.final.dump"):
        assert (tmp_path / name).exists(), name


def test_the_53_61_deck_reproduces_the_measured_peak(tmp_path):
    run_deck("53.61", tmp_path, ("tpost", 0))
    write_test(tmp_path, assemble_test(tmp_path, 53.61))
    reduction = reduce_test(load_test(tmp_path))
    assert reduction.peak_stress_MPa == pytest.approx(TABLE_2["53.61"], rel=0.01)
    assert reduction.strain_rate_per_s == pytest.approx(53.61, rel=0.03)


# the original model, before the objective specimen: penalty contact on particle centres,
# horizon 3 dx, its calibration of the 53.61 1/s test at 0.4 mm (doc/study.rst)
ORIGINAL_MODEL = (("contact_law", "penalty"), ("horizon", 0), ("dx", 4e-4),
                  ("gc", 2565.63), ("amp", 310.938e6))


def test_single_particle_poles_weaken_the_original_disc(tmp_path):
    """The cause of the grid dependence of the original model's calibrated G_c
    (doc/study.rst): at 0.4 mm the poles are flats of 7 particles a layer; shifted half a
    spacing along y, each pole is one particle, and the same G_c and pulse split the disc at
    about half the stress (the default model does not move: test_run_directory.py)."""
    peaks = {}
    for shift in (0, 0.5):
        workdir = tmp_path / f"shift{shift}"
        log = run_deck("53.61", workdir, ("tpost", 0), ("lattice_oy", shift), *ORIGINAL_MODEL)
        write_test(workdir, assemble_test(workdir, 53.61))
        peaks[shift] = reduce_test(load_test(workdir)).peak_stress_MPa
        assert ("6409 atoms" if shift else "6357 atoms") in log
    assert peaks[0.5] < 0.7 * peaks[0]
