"""-np 1 and -np 2 (and 3, oversubscribed) agree: forces to 1e-10 relative and the same
broken-bond count, with atoms migrating between ranks and bonds across rank boundaries."""

import numpy as np
import pytest

from decks import RHO, YOUNGS, block
from lmprun import ROOT, read_dump, run_ok

DX = 1e-4
DT = 0.2 * DX / (YOUNGS / RHO) ** 0.5

# a block torn apart: its halves fly off at 60 m/s (bonds across the middle break within a
# few steps), fragments cross rank boundaries and the run reneighbours often
IMPACT = block(24, 12, 12, dx=DX) + """
pair_style      {pair}
pair_coeff      {coeff}
neighbor        {skin!r} bin
neigh_modify    every 1 delay 0 check yes
variable        xm equal 12*${{dx}}
variable        vx atom 60.0*(x>v_xm)-60.0*(x<v_xm)
variable        vy atom 20.0*sin(PI*x/(24*${{dx}}))
velocity        all set v_vx v_vy 0 units box
fix             1 all nve
fix             PD all peri/dg {fixargs}
timestep        {dt!r}
thermo_style    custom step pe f_PD[2]
thermo_modify   format float %.15g
thermo          {nsteps}
dump            d all custom {nsteps} f.dump id x y z fx fy fz
dump_modify     d format float %.17g
run             {nsteps}
"""

FIXARGS = {"dg": "quadrature gauss 2 correction energy"}

MODES = {
    # partial volumes and surface correction: the factors of ghost partners are communicated
    "dg": ("peri/pmb/rate rate constant 30",
           f"* * youngs {YOUNGS} horizon ${{delta}} gc linear 27.13 43.80"),
    "compat": ("peri/pmb/rate/compat", "* * 1.6863e22 ${delta} 0.0005 0.25"),
    # tearing drives stretch rates near 1e6 1/s: a weak power law lets bonds still break
    "local": ("peri/pmb/rate rate local 2e-8",
              f"* * youngs {YOUNGS} horizon ${{delta}} gc power 43.80 1000.0 0.5"),
    # the material file is read by rank 0 alone and broadcast
    "constant": ("peri/pmb/rate rate constant 30",
                 f"* * material {ROOT}/potentials/ZrB2-SiC.peri ZrB2-SiC horizon ${{delta}}"),
}


def impact_deck(mode, nsteps):
    pair, coeff = MODES[mode]
    return IMPACT.format(pair=pair, coeff=coeff, skin=0.3 * DX, dt=DT, nsteps=nsteps,
                         fixargs=FIXARGS.get(mode, ""))


def by_lattice_site(path):
    """Last frame of a dump, ordered by each particle's initial lattice site: atom IDs depend
    on how many ranks created the atoms, lattice sites do not."""
    frames = read_dump(path)
    (_, first), (_, last) = frames[0], frames[-1]
    site = np.rint(np.stack([first[c] for c in ("x", "y", "z")]) / DX).astype(np.int64)
    key = dict(zip(first["id"].astype(np.int64), map(tuple, site.T)))
    order = sorted(range(len(last["id"])), key=lambda k: key[int(last["id"][k])])
    return {c: v[order] for c, v in last.items()}


@pytest.mark.parametrize("mode", sorted(MODES))
def test_ranks_agree_on_forces_and_broken_bonds(tmp_path, mode):
    # 60 steps: the indenter is in and bonds break, while round-off of a different summation
    # order has not yet had time to grow past 1e-10
    results = {}
    for np_ in (1, 2, 3):
        res = run_ok(impact_deck(mode, 60), tmp_path / f"np{np_}", np=np_)
        results[np_] = (by_lattice_site(tmp_path / f"np{np_}" / "f.dump"),
                        res.thermo()["f_PD[2]"][-1])
    f1, broken1 = results[1]
    assert broken1 > 0, "nothing broke: the comparison would not cover breaking"
    scale = np.max(np.abs(np.stack([f1["fx"], f1["fy"], f1["fz"]])))
    for np_ in (2, 3):
        f, broken = results[np_]
        diff = max(np.max(np.abs(f[c] - f1[c])) for c in ("fx", "fy", "fz")) / scale
        print(f"{mode}: np{np_} vs np1 max force difference {diff:.2e}, broken {broken} vs {broken1}")
        assert diff < 1e-10
        assert broken == broken1
