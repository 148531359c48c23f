"""write_restart / read_restart continues identically: bond states, adaptive critical stretch
(compat), local rate history, pair settings and coefficients (issue 2)."""

import gzip
import shutil
from pathlib import Path

import numpy as np
import pytest

from decks import RHO, YOUNGS, block

from lmprun import ROOT, read_dump, run, run_ok

DX = 1e-4
DT = 0.2 * DX / (YOUNGS / RHO) ** 0.5

MODES = {
    "compat": ("peri/pmb/rate/compat", "* * 1.6863e22 ${delta} 0.0005 0.25"),
    "local": ("peri/pmb/rate rate local 2e-8",
              f"* * youngs {YOUNGS} horizon ${{delta}} gc power 43.80 1000.0 0.5"),
    "variable": ("peri/pmb/rate rate v_rate",
                 "* * material ${root}/potentials/ZrB2-SiC.peri ZrB2-SiC horizon ${delta}"),
    # partial-volume weights and surface-correction factors are restored, not rebuilt
    "local-gauss-corr": ("peri/pmb/rate rate local 2e-8",
                         f"* * youngs {YOUNGS} horizon ${{delta}} gc power 43.80 1000.0 0.5",
                         "quadrature gauss 2 correction energy"),
    # per-bond factors of the isotropic fit come back with the family (forces compare them)
    "local-gauss-iso": ("peri/pmb/rate rate local 2e-8",
                        f"* * youngs {YOUNGS} horizon ${{delta}} gc power 43.80 1000.0 0.5",
                        "quadrature gauss 2 correction isotropic"),
}

OUTPUT = """
thermo_style    custom step pe ke f_PD[1] f_PD[2]
thermo_modify   format float %.17g
thermo          {n}
"""

FIRST = block(16, 8, 8, dx=DX) + """
variable        root string {root}
variable        rate equal 20.0+step*0.1
pair_style      {pair}
pair_coeff      {coeff}
neighbor        {skin!r} bin
variable        xm equal 8*${{dx}}
variable        vx atom 60.0*(x>v_xm)-60.0*(x<v_xm)
variable        vy atom 20.0*sin(PI*x/(16*${{dx}}))
velocity        all set v_vx v_vy 0 units box
fix             1 all nve
fix             PD all peri/dg {fixargs}
timestep        {dt!r}
""" + OUTPUT + """
run             {n}
write_restart   state.restart
run             {n}
dump            d all custom 1 final.dump id x y z vx vy fx fy f_PD[1] f_PD[2] f_PD[3] &
                f_PD[5] f_PD[6] f_PD[7] f_PD[8]
dump_modify     d format float %.17g
run             0
"""

SECOND = """
variable        root string {root}
variable        rate equal 20.0+step*0.1
read_restart    state.restart
neighbor        {skin!r} bin
fix             1 all nve
fix             PD all peri/dg {fixargs}
""" + OUTPUT + """
run             {n}
dump            d all custom 1 final.dump id x y z vx vy fx fy f_PD[1] f_PD[2] f_PD[3] &
                f_PD[5] f_PD[6] f_PD[7] f_PD[8]
dump_modify     d format float %.17g
run             0
"""


@pytest.mark.parametrize("mode", sorted(MODES))
def test_restart_continues_identically(tmp_path, mode):
    pair, coeff, *fixargs = MODES[mode]
    args = dict(pair=pair, coeff=coeff, skin=0.3 * DX, dt=DT, n=40, root=ROOT,
                fixargs=" ".join(fixargs))
    straight = run_ok(FIRST.format(**args), tmp_path / "straight")
    (tmp_path / "resumed").mkdir()
    shutil.copy(tmp_path / "straight" / "state.restart", tmp_path / "resumed")
    resumed = run_ok(SECOND.format(**args), tmp_path / "resumed")

    t_straight, t_resumed = straight.thermo(-2), resumed.thermo(-2)
    assert t_straight["Step"][-1] == t_resumed["Step"][-1] == 80
    assert t_straight["f_PD[2]"][-1] > t_straight["f_PD[2]"][0] > 0, \
        "bonds must keep breaking across the restart for the test to cover bond states"
    assert t_resumed["f_PD[2]"][-1] == t_straight["f_PD[2]"][-1]
    for col in ("PotEng", "KinEng"):
        a, b = t_straight[col][-1], t_resumed[col][-1]
        assert abs(a - b) <= 1e-9 * abs(a), col

    (_, a), = read_dump(tmp_path / "straight" / "final.dump")
    (_, b), = read_dump(tmp_path / "resumed" / "final.dump")
    assert np.array_equal(a["id"], b["id"])
    if fixargs and "energy" in fixargs[0]:    # the factors are in play and come back as written
        assert a["f_PD[6]"].max() > 1.3
    for col in ("x", "vx", "fx", "fy", "f_PD[1]", "f_PD[2]", "f_PD[3]", "f_PD[5]", "f_PD[6]",
                "f_PD[7]", "f_PD[8]"):
        scale = max(np.max(np.abs(a[col])), 1e-300)
        assert np.max(np.abs(a[col] - b[col])) <= 1e-9 * scale, col


# Restart files of PERI-SHPB before named records (commit b672724, positional records),
# written by reference/old_restart.in: a torn 5x4x4 block in the local rate mode with a
# power G_c law, Gauss quadrature and the energy correction, after 30 steps (685 of 3201 bonds
# broken), and the same deck in the old compat mode; old_local.dump is the old build's state
# right after writing the file (a run 0).
REFERENCE = Path(__file__).parent / "reference"

RESUME_OLD = """
read_restart    old.restart
neighbor        3e-5 bin
fix             1 all nve
fix             PD all peri/dg quadrature gauss 2 correction energy
dump            d all custom 1 new.dump id x y z vx vy fx fy fz f_PD[1] f_PD[2] f_PD[3] f_PD[4] &
                f_PD[5] f_PD[6]
dump_modify     d format float %.17g
run             0
"""


def unpack(name, dest):
    with gzip.open(REFERENCE / f"{name}.gz", "rb") as src, open(dest, "wb") as out:
        shutil.copyfileobj(src, out)


def test_reads_old_positional_restart(tmp_path):
    unpack("old_local.restart", tmp_path / "old.restart")
    unpack("old_local.dump", tmp_path / "old.dump")
    res = run_ok(RESUME_OLD, tmp_path)
    assert "read the positional restart record of an older PERI-SHPB" in res.log
    # the settings and the law came back: the log quotes them
    assert "G_c = 43.8 * (1 + (rate/1000)^0.5)" in res.log
    (_, old), = read_dump(tmp_path / "old.dump")
    (_, new), = read_dump(tmp_path / "new.dump")
    assert np.array_equal(old["id"], new["id"])
    assert old["f_PD[1]"].max() > 0.1, "the stored state must hold broken bonds"
    for col in ("x", "y", "vx", "vy", "f_PD[3]", "f_PD[4]", "f_PD[5]", "f_PD[6]"):
        scale = max(np.max(np.abs(old[col])), 1e-300)
        assert np.max(np.abs(old[col] - new[col])) <= 1e-12 * scale, col
    # rates and forces are recomputed by this build: equal to round-off
    for col in ("f_PD[2]", "fx", "fy", "fz"):
        scale = max(np.max(np.abs(old[col])), 1e-300)
        assert np.max(np.abs(old[col] - new[col])) <= 1e-9 * scale, col
    # damage of the bonds broken at this step: the old build took a bond's weight back from
    # w G (1/sqrt G)^2 with 1/sqrt G in single precision (1e-7 relative); this one reads w
    scale = np.max(old["f_PD[1]"])
    assert np.max(np.abs(old["f_PD[1]"] - new["f_PD[1]"])) <= 1e-7 * scale


def test_refuses_old_compat_restart(tmp_path):
    unpack("old_compat.restart", tmp_path / "old.restart")
    res = run("read_restart old.restart\nrun 0\n", tmp_path)
    assert res.returncode != 0 and res.error is not None
    assert "pair_style peri/pmb/rate/compat" in res.error, res.error
