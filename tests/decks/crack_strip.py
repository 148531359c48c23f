"""Mode-I crack in a pre-strained pure-shear strip (2d plane stress, fix peri/dg): the energy
dissipated per unit area of new crack against the G_c given. Shared by
tests/decks/test_dg_crack_energy.py; `python3 crack_strip.py [FIXARGS ...]` prints the numbers.

Set-up. A strip of L x (H + 1) rows, periodic in x (no free ends), square lattice of spacing DX,
sheet thickness B, m = 3. A slit of two deleted rows (20 and 21) runs over A0 columns in the
middle, so the mid-line between rows 20 and 21 is the plane of symmetry and the crack runs between
rows. The GRIP rows at the top and at the bottom are held still (velocity 0, force 0). At t = 0
the strip gets the uniform strain eps_yy = eps, eps_xx = 0, at rest, with
(9/16) E eps^2 (H - 2 (GRIP - 1)) DX = DRIVE G_c; two cracks run from the slit tips, without
damping, until they meet. The grips do no work.

Dissipated energy, two ways:
  bonds    the energy at the critical stretch of the bonds each particle lost,
           c s0^2 |xi| w V^2 / 2 per bond (the same with the surface correction, which keeps
           c_ij s0_ij^2 = c s0^2), from a probe: the reference lattice is expanded isotropically
           by PROBE (box too), so every bond has the stretch PROBE exactly, once before the run
           and once after; the loss of a particle's energy density, times V (s0/PROBE)^2, is
           its half of the energy of its broken bonds (divided by its correction factor g,
           g_x = g_y in the bulk). Summed per column of particles and divided by DX B: G of the
           column; the value is the mean over the cracked columns more than 3 horizons from the
           slit tips and from where the cracks meet;
  balance  U0 - U - K at the end (stored energy at t = 0 minus stored and kinetic energy), over
           the crack area (cracked columns outside the slit times DX B): includes the overshoot
           of bonds broken beyond s0 and what the waves still carry into bonds later broken.
PD-theory value: the energy of all bonds crossing a line between two rows of the bulk lattice,
per unit area (lattice_crack_energy_ratio), which is G_c only up to the quadrature error.
"""

import math

import numpy as np

from brazil_disc import lattice_weights
from lmprun import read_dump, run_ok

YOUNGS = 500e9
RHO = 4750.0
GC = 43.8
DX = 1e-4
B = 1e-4          # sheet thickness
L, H = 200, 41    # strip, in spacings: rows 0..H, the mid-line between rows 20 and 21
A0 = 40           # slit length
GRIP = 3          # rows held at top and bottom
DRIVE = 1.15      # sets eps: (9/16) E eps^2 (H - 2 (GRIP - 1)) dx = DRIVE G_c
PROBE = 1e-6      # isotropic stretch of the energy probe


DECK = """
units           si
dimension       2
boundary        p s p
atom_style      peri
atom_modify     map array
lattice         sq {dx!r} origin 0 0 0
region          box block 0 {lx} -1 {ly} -0.5 0.5
create_box      1 box
region          strip block -0.01 {lxs} -0.01 {lys} -0.5 0.5
create_atoms    1 region strip
region          slit block {s0lo} {s0hi} {ymid_lo} {ymid_hi} -0.5 0.5
delete_atoms    region slit
set             group all density {rho}
set             group all volume {vol!r}
pair_style      peri/pmb/rate thickness {b!r}
pair_coeff      * * youngs {E} horizon {delta!r} gc constant {gc}
neighbor        {skin!r} bin
fix             PD all peri/dg {fixargs}
region          gtop block INF INF {gtop} INF INF INF units box
region          gbot block INF INF INF {gbot} INF INF units box
group           gtop region gtop
group           gbot region gbot
group           grips union gtop gbot
group           body subtract all grips
fix             x0 all store/state 0 x y
compute         ke all ke/atom
compute         kesum all reduce sum c_ke
thermo_style    custom step pe c_kesum f_PD[2]
thermo_modify   format float %.15g
thermo          {thermo}
timestep        {dt!r}
compute         pe all pe/atom
run             0
# probe: the reference lattice expanded isotropically by {probe} (box too, for the periodic
# image), so that every bond has the stretch {probe} exactly; its energy density is
# W_i = (1/4) c {probe}^2 sum_j c_ij/c |xi| w V_j over the intact bonds of i
variable        px atom f_x0[1]*(1+{probe})
variable        py atom f_x0[2]*(1+{probe})
variable        rx atom f_x0[1]
variable        ry atom f_x0[2]
set             group all x v_px y v_py
change_box      all x final 0 {lxp!r} units box
run             0
write_dump      all custom probe0.dump id f_x0[1] f_x0[2] c_pe f_PD[4] modify format float %.17g
set             group all x v_rx y v_ry
change_box      all x final 0 {lxb!r} units box
variable        uy atom {eps!r}*(y-{ymid!r})
displace_atoms  all move 0.0 v_uy 0.0 units box
fix             1 body nve
fix             hold grips setforce 0.0 0.0 0.0
{damping}write_dump      all custom crack.dump id x y f_x0[1] f_x0[2] f_PD[1] f_PD[4] modify format float %.17g
unfix           1
set             group all x v_px y v_py vx 0.0 vy 0.0
change_box      all x final 0 {lxp!r} units box
run             0
write_dump      all custom probe1.dump id f_x0[1] f_x0[2] c_pe f_PD[4] f_PD[6] f_PD[7] modify format float %.17g
"""


def crack_deck(m, fixargs, steps, drive=DRIVE, tau=None, free=0):
    delta = m * DX
    c = math.sqrt(9.0 / 8.0 * YOUNGS / RHO)
    strained = (H - 2 * (GRIP - 1)) * DX    # between the innermost grip rows
    eps = math.sqrt(drive * GC / (9.0 / 16.0 * YOUNGS * strained))
    return DECK.format(
        dx=DX, lx=L, ly=H + 1, lxs=L - 0.5, lys=H + 0.01, s0lo=(L - A0) / 2 - 0.01,
        s0hi=(L + A0) / 2 + 0.01,
        ymid_lo=H / 2 - 0.51, ymid_hi=H / 2 + 0.51, rho=RHO, vol=DX * DX * B, b=B, E=YOUNGS,
        delta=delta, gc=GC, skin=0.2 * DX, fixargs=fixargs, gtop=(H - GRIP + 0.5) * DX,
        gbot=(GRIP - 0.5) * DX, thermo=max(steps // 50, 1), dt=0.2 * DX / c, eps=eps,
        ymid=H / 2 * DX, steps=steps, probe=PROBE, lxp=L * DX * (1 + PROBE),
        lxb=L * DX, damping=(f"run             {free}\nfix             damp body viscous {RHO / tau!r}\n"
                 f"run             {steps - free}\n") if tau else f"run             {steps}\n"), eps


def rule_of(fixargs):
    words = fixargs.split()
    q = words[words.index("quadrature") + 1] if "quadrature" in words else "none"
    return int(words[words.index("gauss") + 1]) if q == "gauss" else q


def measure(workdir, m, fixargs, res, eps):
    """Dissipated energy per unit crack area, from the probes and from the energy balance."""
    (_, p0), = read_dump(workdir / "probe0.dump")
    (_, p1), = read_dump(workdir / "probe1.dump")
    (_, fc), = read_dump(workdir / "crack.dump")
    delta = m * DX
    vol = DX * DX * B
    # energy at s0 of the bonds a particle lost, half of each bond: the probe's loss of energy
    # density times V, scaled from the probe stretch to s0; with the surface correction the
    # probe sees c_ij = G c, the break energy does not (c_ij s0_ij^2 = c s0^2): divide by the
    # particle's factor (g_x = g_y = G away from the top and bottom faces, where the crack runs)
    s0_sq = 4 * GC * math.pi / (9 * YOUNGS * delta)      # 2d: s0^2 = 4 G_c / (c B delta^4)
    factor = 0.5 * (p1["f_PD[6]"] + p1["f_PD[7]"])
    lost = (p0["c_pe"] - p1["c_pe"]) * vol * s0_sq / PROBE ** 2 / factor
    x = np.mod(np.rint(p0["f_x0[1]"] / DX), L).astype(int)
    per_column = np.bincount(x, weights=lost, minlength=L) / (DX * B)    # G of each column
    # columns the crack has crossed: a damaged particle within a horizon of the mid-line
    near = np.abs(np.rint(fc["f_x0[2]"] / DX) - H / 2) <= m
    xc = np.mod(np.rint(fc["f_x0[1]"] / DX), L).astype(int)
    cracked = np.zeros(L, bool)
    cracked[np.unique(xc[near & (fc["f_PD[1]"] > 0)])] = True
    slit_lo, slit_hi = (L - A0) // 2, (L + A0) // 2
    # each crack: the run of cracked columns from a slit tip outwards, without 3 horizons at
    # either end (the slit tip, and the crack tip or the point where the two cracks met)
    margin = int(math.ceil(3 * m))
    window = []
    for step, start in ((1, slit_hi + 1), (-1, slit_lo - 1)):
        run = []
        c = start
        while cracked[c % L] and len(run) < (L - A0) // 2:
            run.append(c % L)
            c += step
        window += run[margin:len(run) - margin]
    window = np.array(window, int)
    g_bonds = per_column[window].mean() if window.size else 0.0
    extent = cracked.sum() - cracked[slit_lo:slit_hi + 1].sum()
    extent *= DX
    # the probe reads what it should: at a bulk particle far from every face and the slit, the
    # intact-family probe energy is (1/4) c PROBE^2 V G sum_j |xi| w (lattice sum, here)
    i, j, w = lattice_weights(m, rule_of(fixargs))
    c = 9 * YOUNGS / (math.pi * B * delta ** 3)
    expect = 0.25 * c * PROBE ** 2 * vol * DX * np.sum(np.hypot(i, j) * w)
    row = np.rint(p0["f_x0[2]"] / DX)
    bulk = (row == 10) & (x == 10)
    probe_check = float(p0["c_pe"][bulk][0] / factor[bulk][0] / expect - 1)
    t = res.thermo(-2)    # the crack run (the last run is the probe)
    u = t["PotEng"] * vol
    k = t["c_kesum"] * vol
    dissipated = u[0] - u[-1] - k[-1]
    far = np.abs(np.rint(fc["f_x0[2]"] / DX) - H / 2) > m + 1
    return {"fixargs": fixargs, "m": m, "eps": eps,
            "broken": int(t["f_PD[2]"][-1]), "damaged_off_path": int(np.sum(far & (fc["f_PD[1]"] > 0))),
            "g_bonds_ratio": g_bonds / GC, "crack_length": extent / DX,
            "g_balance_ratio": dissipated / (extent * B) / GC if extent > 0 else float("nan"),
            "g_applied_ratio": u[0] / (L * DX * B) / GC,
            "window_columns": int(window.size), "probe_check": probe_check,
            "g_column_spread": float(per_column[window].std() / GC) if window.size else 0.0}


def run_crack(workdir, m, fixargs, steps=8000, drive=DRIVE, tau=None, free=0):
    deck, eps = crack_deck(m, fixargs, steps, drive, tau, free)
    res = run_ok(deck, workdir)
    return measure(workdir, m, fixargs, res, eps)


def lattice_crack_energy_ratio(m, rule):
    """PD-theory value on the lattice: energy of all bonds crossing a line between two rows,
    per unit area, over G_c (bulk, no surface): 2 sum_{q > 0} q |xi| w / m^4 (2d)."""
    i, j, w = lattice_weights(m, rule)
    up = j > 0
    return float(2 * np.sum(j[up] * np.hypot(i[up], j[up]) * w[up]) / m ** 4)


if __name__ == "__main__":
    import sys
    import tempfile
    from pathlib import Path
    args = sys.argv[1:] or ["quadrature none"]
    with tempfile.TemporaryDirectory() as tmp:
        for k, fixargs in enumerate(args):
            r = run_crack(Path(tmp) / str(k), 3.0001, fixargs)
            print(r, "lattice", lattice_crack_energy_ratio(3.0001, rule_of(fixargs)))
