"""The paper's configuration, quick form (issue 18): `--resolution paper` is the paper's
discretisation (120 000 elements over the disc, a horizon of 1.01 element diagonals, 1.75
spacings) with partial volumes and the isotropic correction. examples/brazil/in.brazil_53.61
runs in it as an elastic disc (G_c = 1e7 J/m^2, nothing breaks) for the first 30 us of the
loading: the set-up is the one documented (particles, family, time step), and the slope of
the splitting stress against the centre gauge strain is the closed form E / (1 + 3 nu) =
285.7 GPa (plane stress at the centre, nu = 1/4) within 3%, as bench/bench_elastic_disc.py
--resolution paper measures it (284.1, 291.9, 287.7 GPa; fix peri/dg's defaults give
224-229, partial volumes alone 344: why the configuration carries the correction)."""

import re
import shutil
import sys

import numpy as np
import pytest

from lmprun import ROOT, parse_thermo

sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.lammps import run_deck  # noqa: E402
from peri_shpb.simulate import (PAPER_HORIZON_M, RESOLUTIONS,  # noqa: E402
                                discretisation_variables, reduce_run)

THEORY_GPA = 500.0 / (1.0 + 3.0 * 0.25)


@pytest.fixture(scope="module")
def elastic_run(tmp_path_factory):
    work = tmp_path_factory.mktemp("paper") / "elastic"
    variables = dict(discretisation_variables(RESOLUTIONS["paper"], PAPER_HORIZON_M, "hertz",
                                              "paper"),
                     gc=1e7, amp=310.938e6, tmax=30e-6, tpost=0, ndump=10 ** 9,
                     gauge_reading="ends", include=ROOT / "examples/brazil/brazil.include")
    log, _ = run_deck(ROOT / "examples/brazil/in.brazil_53.61", work, variables, quiet=True)
    yield log, reduce_run(work, 53.61)
    shutil.rmtree(work, ignore_errors=True)


def test_the_set_up_is_the_papers(elastic_run):
    log, _ = elastic_run
    particles = int(re.search(r"Created (\d+) atoms", log).group(1))
    assert particles == pytest.approx(120000, rel=0.02)
    family = re.search(r"fix peri/dg: (\d+) bonds, ([0-9.]+) partners per particle, "
                       r"quadrature (\w+), surface correction (\w+)", log)
    assert family, "fix peri/dg's family line is missing"
    assert (family.group(3), family.group(4)) == ("gauss", "isotropic")
    # 26 partners at 1.75 spacings with all-in/all-out volumes; partial volumes add the cells
    # the horizon cuts (53.2 per particle measured)
    assert 40 < float(family.group(2)) < 70
    ratio = float(re.search(r"timestep \S+ is ([0-9.]+) of it", log).group(1))
    assert ratio < 1.0                # the deck's CFL step is within the bonds' stable step
    broken = [t["v_broken"][-1] for t in parse_thermo(log) if "v_broken" in t]
    assert broken and broken[-1] == 0          # an elastic disc: no bond broke


def test_the_elastic_disc_has_the_closed_form_slope(elastic_run):
    _, reduction = elastic_run
    stress, strain = reduction.stress_MPa, reduction.specimen_strain
    top = int(np.argmax(stress))
    assert top > 10, "the stress did not rise: the pulse never loaded the disc"
    for lo, hi in ((0.2, 0.5), (0.3, 0.7), (0.5, 0.9)):
        window = (stress > lo * stress[top]) & (stress < hi * stress[top]) & (
            np.arange(len(stress)) < top)
        slope_GPa = np.polyfit(strain[window], stress[window], 1)[0] / 1e3
        assert slope_GPa == pytest.approx(THEORY_GPA, rel=0.03), (lo, hi)
