"""Elastic Brazilian disc in 2d plane stress, relaxed by LAMMPS minimize (cg): the PD centre
tensile stress against the classical one. Shared by tests/decks/test_dg_convergence.py and
bench/bench_dg_convergence.py.

Geometry and load. A disc of nominal diameter D = 2R, sheet thickness H, on a square lattice of
spacing dx = D / N centred on a lattice point (every site with |x| <= R). The load is a pair of
opposed radial force densities on the outer layer (r > R - dx) within a half-angle ALPHA of the
vertical, each particle of the top (bottom) arc pushed towards the centre, scaled so that the
vertical resultant of each arc is P (force = force density * V). No bond breaks (G_c 1e12).

Centre stress. A cubic polynomial displacement field is fitted by least squares to the particles
within FIT_RADIUS * R of the centre; its gradient at the centre gives eps_xx, eps_yy and, with
the plane-stress law of bond-based PD (nu = 1/3), sigma_xx = 9 E / 8 (eps_xx + eps_yy / 3).

Classical reference. Two opposed radial point forces F at angle theta from the load axis give at
the centre sigma_xx = 2 F (1 - 4 sin^2 theta) / (pi D H) (Flamant disc solution, superposed): the
reference sums that over the particles of the arc, with the particles' own angles and forces,
and with D the area-equivalent diameter of the lattice disc, D_eff = 2 sqrt(n dx^2 / pi). It is
2 P / (pi D H) times (sin 2a - a) / sin a (about 0.988 at a = 0.1) for a continuous arc.
"""

import math
import re

import numpy as np

from lmprun import read_dump, run_ok

YOUNGS = 500e9
RHO = 4750.0
DIAMETER = 0.04
THICKNESS = 0.01
LOAD = 1e5          # N, vertical resultant of each arc
ALPHA = 0.1         # rad, half-angle of the loaded arcs
FIT_RADIUS = 0.2    # in units of R


def lattice_disc(n):
    """Integer sites (i, j) of the disc of diameter n spacings (as create_atoms makes them)."""
    half = n / 2
    k = int(math.floor(half))
    i, j = np.meshgrid(np.arange(-k, k + 1), np.arange(-k, k + 1), indexing="ij")
    inside = i * i + j * j <= half * half
    return i[inside], j[inside]


def arc_sites(n):
    """Sites of the top arc: outer layer, within ALPHA of the vertical (same test as the deck)."""
    i, j = lattice_disc(n)
    r = np.hypot(i, j)
    top = (r > n / 2 - 0.999) & (j > 0) & (np.abs(i) < r * math.sin(ALPHA))
    return i[top], j[top]


DECK = """
units           si
dimension       2
boundary        s s p
atom_style      peri
atom_modify     map array
lattice         sq {dx!r} origin 0 0 0
region          box block {lo} {hi} {lo} {hi} -0.5 0.5
create_box      1 box
region          disc cylinder z 0 0 {rregion!r} -1 1 units box
create_atoms    1 region disc
set             group all density {rho}
set             group all volume {vol!r}
pair_style      peri/pmb/rate thickness {h!r} contact 0
pair_coeff      * * youngs {E} horizon {delta!r} gc constant 1e12
neighbor        {skin!r} bin
neigh_modify    binsize {binsize!r}
fix             PD all peri/dg {fixargs}
variable        r atom sqrt(x*x+y*y)
variable        top atom "v_r > {rin!r} && y > 0 && abs(x) < v_r*{sina!r}"
variable        bot atom "v_r > {rin!r} && y < 0 && abs(x) < v_r*{sina!r}"
group           top variable top
group           bot variable bot
# radial force densities towards the centre, vertical resultant {P} N per arc
variable        fx atom -{fscale!r}*x/v_r
variable        fy atom -{fscale!r}*y/v_r
fix             x0 all store/state 0 x y
variable        e atom -(v_fx*(x-f_x0[1])+v_fy*(y-f_x0[2]))
fix             lt top addforce v_fx v_fy 0.0 energy v_e
fix             lb bot addforce v_fx v_fy 0.0 energy v_e
fix_modify      lt energy yes
fix_modify      lb energy yes
thermo_style    custom step pe fnorm
thermo          1000
# the family is built by the run's set-up (before the minimizer's first force evaluation)
run             0
min_style       cg
min_modify      dmax {dmax!r}
minimize        0 {ftol!r} 50000 100000
write_dump      all custom disc.dump id x y f_x0[1] f_x0[2] f_PD[5] modify format float %.17g
"""


def disc_deck(n, m, fixargs):
    dx = DIAMETER / n
    delta = m * dx
    vol = dx * dx * THICKNESS
    ai, aj = arc_sites(n)
    cos_sum = float(np.sum(aj / np.hypot(ai, aj)))
    k = int(math.floor(n / 2)) + int(math.ceil(m)) + 2
    return DECK.format(
        dx=dx, lo=-k, hi=k, rregion=(n / 2 + 1e-6) * dx, rho=RHO, vol=vol, h=THICKNESS,
        E=YOUNGS, delta=delta, skin=0.2 * dx, binsize=delta, fixargs=fixargs, rin=(n / 2 - 0.999) * dx,
        sina=math.sin(ALPHA), P=LOAD, fscale=LOAD / (cos_sum * vol),
        dmax=1e-3 * dx, ftol=1e-7 * LOAD / vol)


def classical_centre_stress(n):
    """sigma_xx at the centre for the discrete radial arc loads (see the module docstring)."""
    i, j = lattice_disc(n)
    dx = DIAMETER / n
    d_eff = 2 * math.sqrt(len(i) * dx * dx / math.pi)
    ai, aj = arc_sites(n)
    cos_t = aj / np.hypot(ai, aj)
    force = LOAD / np.sum(cos_t)                   # per particle of the arc
    sin2 = 1 - cos_t ** 2
    return float(np.sum(2 * force * (1 - 4 * sin2) / (math.pi * d_eff * THICKNESS))), d_eff


def centre_stress(frame, fit_radius=FIT_RADIUS, order=3):
    """sigma_xx at the centre from a polynomial fit of the displacement near the centre."""
    x0, y0 = frame["f_x0[1]"], frame["f_x0[2]"]
    ux, uy = frame["x"] - x0, frame["y"] - y0
    radius = DIAMETER / 2
    near = np.hypot(x0, y0) <= fit_radius * radius
    X, Y = x0[near] / radius, y0[near] / radius
    powers = [(a, b) for a in range(order + 1) for b in range(order + 1 - a)]
    A = np.stack([X ** a * Y ** b for a, b in powers], axis=1)
    cx = np.linalg.lstsq(A, ux[near], rcond=None)[0]
    cy = np.linalg.lstsq(A, uy[near], rcond=None)[0]
    exx = cx[powers.index((1, 0))] / radius
    eyy = cy[powers.index((0, 1))] / radius
    return 9.0 * YOUNGS / 8.0 * (exx + eyy / 3.0)


def run_disc(workdir, n, m, fixargs):
    """Relax the disc; returns dict with the PD and classical centre stress and run facts."""
    res = run_ok(disc_deck(n, m, fixargs), workdir)
    ai, _ = arc_sites(n)
    counts = {g: int(c) for c, g in re.findall(r"^(\d+) atoms in group (top|bot)", res.log, re.M)}
    assert counts == {"top": len(ai), "bot": len(ai)}, (counts, len(ai))
    stop = re.search(r"Stopping criterion = (.*)", res.log).group(1)
    fnorm = re.search(r"Force two-norm initial, final = (\S+) (\S+)", res.log)
    (_, frame), = read_dump(workdir / "disc.dump")
    sigma = centre_stress(frame)
    sigma_ref, d_eff = classical_centre_stress(n)
    return {"n": n, "m": m, "fixargs": fixargs, "natoms": len(frame["x"]), "sigma": sigma,
            "sigma_ref": sigma_ref, "error": sigma / sigma_ref - 1,
            "nominal": 2 * LOAD / (math.pi * DIAMETER * THICKNESS), "d_eff": d_eff,
            "stop": stop, "fnorm_ratio": float(fnorm.group(2)) / float(fnorm.group(1)),
            "iterations": int(re.search(r"Iterations, force evaluations = (\d+)", res.log).group(1)),
            "loop_time": res.loop_time()}


def observed_order(hs, errors):
    """Log-log slope of |error| against h (least squares over all points)."""
    return float(np.polyfit(np.log(hs), np.log(np.abs(errors)), 1)[0])


# ---------------------------------------------------------------------------------------------
# The same error predicted from the bulk lattice alone (no surface, no nonlocal gradient): an
# infinite square lattice with the quadrature's partner weights has the cubic stiffness
# C11 ~ sum w n_x^4 |xi|, C12 ~ sum w n_x^2 n_y^2 |xi|; under the centre stress state
# (sigma_xx, sigma_yy) = (1, -3) sigma its strain, read with the isotropic law as above, gives
# sigma (1 + predicted error). Weights are computed here independently of the C++ code.

def lattice_weights(m, rule):
    """Partner offsets (i, j) (spacing 1) and weights for horizon m: rule 'none', an int N
    (N x N Gauss-Legendre over the cell) or 'reference' (exact cell fraction, numerically)."""
    k = int(math.ceil(m)) + 2
    i, j = np.meshgrid(np.arange(-k, k + 1), np.arange(-k, k + 1), indexing="ij")
    i, j = i.ravel(), j.ravel()
    keep = (i != 0) | (j != 0)
    i, j = i[keep], j[keep]
    r = np.hypot(i, j)
    if rule == "none":
        w = (r <= m).astype(float)
    elif rule == "reference":
        # area of the disc inside the cell: integral over x of the clipped chord, by a
        # 400-point Gauss rule on each cell (the integrand is continuous: error ~1e-7)
        x, g = np.polynomial.legendre.leggauss(400)
        X = i[:, None] + 0.5 * x[None, :]
        half = np.sqrt(np.clip(m * m - X * X, 0.0, None))
        lo, hi = j[:, None] - 0.5, j[:, None] + 0.5
        chord = np.clip(np.minimum(hi, half) - np.maximum(lo, -half), 0.0, None)
        w = 0.5 * np.sum(g[None, :] * chord, axis=1)
    else:
        x, g = np.polynomial.legendre.leggauss(int(rule))
        X = i[:, None, None] + 0.5 * x[None, :, None]
        Y = j[:, None, None] + 0.5 * x[None, None, :]
        w = np.sum(0.25 * g[None, :, None] * g[None, None, :] * (X * X + Y * Y <= m * m),
                   axis=(1, 2))
    return i, j, w


def bulk_lattice_centre_error(m, rule, corrected=False):
    """Predicted sigma_PD / sigma - 1 at the disc centre from the bulk lattice stiffness; with
    the energy correction the bulk is rescaled so that C11 is exact (g = W_cl / W_PD)."""
    i, j, w = lattice_weights(m, rule)
    r = np.hypot(i, j)
    c0 = math.pi * m ** 3 / 4    # continuum value of sum n_x^4 |xi| (unit cells)
    c11 = np.sum(w * (i / r) ** 4 * r) / c0
    c12 = 3 * np.sum(w * (i / r) ** 2 * (j / r) ** 2 * r) / c0
    if corrected:
        c11, c12 = 1.0, c12 / c11
    # isotropic plane stress, nu = 1/3, in units of E/(1-nu^2): C11 = 1, C12 = 1/3
    eps = np.linalg.solve([[c11, c12 / 3], [c12 / 3, c11]], [1.0, -3.0])
    return float(eps[0] + eps[1] / 3 - 1)
