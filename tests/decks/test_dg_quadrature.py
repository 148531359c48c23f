"""fix peri/dg partial-volume quadrature and surface correction in LAMMPS (issue 4, part):
strain energy density under a uniform deformation not used for the factors, and the
longitudinal wave speed, each with and without the correction.

Measured (12^3 block, m = 3, uniaxial strain along the body diagonal), max |W_PD/W - 1|:

    quadrature                      interior(depth>=5)  face      edge
    none (all-in/out)               16.4%               73%       85%
    gauss 3                          2.4%               72%       85%
    gauss 3 + correction energy      1.5%               38%       62%
    reference + correction energy    0.75%              38%       62%
    gauss 3 + correction isotropic   0.006%             0.20%     25.8% (corners 51%)
    (reference alone: 1.5% interior; at the block centre, reference + correction: 0.4%)

With correction energy neither of the issue's targets (0.5% interior, 2% surface) is met at
m = 3; correction isotropic meets the interior and face targets, not the edge one (which no fit
with positive bond moduli can: see test_energy_density_isotropic_correction). Inside, what
is left is the anisotropy of the lattice sum along the diagonal. At the surface, the
Madenci-Oterkus factors are fitted to uniaxial strains along the axes, and the ellipsoidal
combination (and the averaging of g over a bond's two ends, which also stiffens bonds of
points just inside) does not carry that to a diagonal strain. This test holds what is
achieved.
"""

import numpy as np
import pytest

from decks import RHO, YOUNGS, block
from lmprun import read_dump, run_ok

DX = 5e-4
N = 12
EPS = 1e-6

ENERGY = block(N, N, N, dx=DX, m=3.0) + """
pair_style      peri/pmb/rate
pair_coeff      * * youngs {E} horizon ${{delta}} gc constant 1e12
neighbor        {skin!r} bin
fix             PD all peri/dg {fixargs}
compute         pe all pe/atom
run             0
# uniform uniaxial strain along the body diagonal, about the block centre
variable        c equal {centre!r}
variable        s atom {eps!r}*((x-v_c)+(y-v_c)+(z-v_c))/3.0
displace_atoms  all move v_s v_s v_s units box
dump            d all custom 1 energy.dump id x y z c_pe f_PD[5] f_PD[6] f_PD[7] f_PD[8]
dump_modify     d format float %.15g
run             0
"""


def energy_errors(tmp_path, fixargs, nranks=1, classes=False):
    centre = (N - 1) / 2 * DX    # lattice points run from 0 to (N-1) dx... inclusive of edges
    res = run_ok(ENERGY.format(E=YOUNGS, skin=0.2 * DX, fixargs=fixargs, centre=centre,
                               eps=EPS), tmp_path, np=nranks)
    (_, d), = read_dump(tmp_path / "energy.dump")
    w_classical = 0.6 * YOUNGS * EPS**2
    err = d["c_pe"] / w_classical - 1
    pos = np.rint(np.stack([d["x"], d["y"], d["z"]]) / DX)    # lattice site of each point
    lo, hi = pos.min(axis=1, keepdims=True), pos.max(axis=1, keepdims=True)
    depth = np.min(np.concatenate([pos - lo, hi - pos]), axis=0)    # in spacings
    interior = depth >= 5.0    # beyond the horizon of every point whose factors differ from 1
    face = (depth == 0.0) & (np.sum((pos == lo) | (pos == hi), axis=0) == 1)
    edge = np.sum((pos == lo) | (pos == hi), axis=0) == 2
    assert interior.sum() >= 8 and face.sum() > 50 and edge.sum() > 10
    if classes:
        corner = np.sum((pos == lo) | (pos == hi), axis=0) == 3
        return {"interior": np.max(np.abs(err[interior])), "face": np.max(np.abs(err[face])),
                "edge": np.max(np.abs(err[edge])), "corner": np.max(np.abs(err[corner]))}, d, res
    return (np.max(np.abs(err[interior])), np.max(np.abs(err[face])), np.max(np.abs(err[edge])),
            d)


def test_energy_density_with_and_without_correction(tmp_path):
    rows = {}
    for name, args in {"all-in/out": "quadrature none",
                       "gauss 3": "quadrature gauss 3",
                       "gauss 3 + correction": "quadrature gauss 3 correction energy",
                       "reference + correction": "quadrature reference correction energy"}.items():
        rows[name] = energy_errors(tmp_path / name.replace(" ", "_").replace("/", ""), args)
    for name, (ei, ef, ee, _) in rows.items():
        print(f"{name:22s}: max |W_PD/W - 1| interior {ei:.3%}, face {ef:.3%}, edge {ee:.3%}")
    # what is achieved, not yet the 0.5% (interior) and 2% (surface): see above
    ei, ef, ee, d = rows["reference + correction"]
    assert ei <= 0.01
    assert rows["gauss 3 + correction"][0] <= 0.02
    # the correction at least halves the face error and cuts the edge error
    ei3, ef3, ee3, _ = rows["gauss 3"]
    assert rows["gauss 3 + correction"][1] < 0.6 * ef3
    assert rows["gauss 3 + correction"][2] < 0.8 * ee3
    # partial volumes alone remove most of the interior error of the all-in/out count
    assert rows["gauss 3"][0] < 0.2 * rows["all-in/out"][0]
    # factors are dumped per point: 1 inside (up to the quadrature), > 1 on faces
    assert np.all(d["f_PD[6]"] > 0.0)
    assert d["f_PD[6]"].max() > 1.3


@pytest.mark.parametrize("fixargs,tol", [("quadrature gauss 3 correction energy", 0.01),
                                         ("quadrature gauss 3 correction isotropic", 0.01)])
def test_wave_speed_with_quadrature(tmp_path, fixargs, tol):
    """The standing wave of test_wave_speed, now with partial volumes and the correction:
    within 1% of the classical longitudinal speed at m = 3 (2.7% off without them)."""
    from test_wave_speed import measured_phase_speed, standing_wave

    m, nx, ny = 3.0, 120, 8
    length = nx * DX
    k = 2 * np.pi / length
    c_classical = np.sqrt(1.2 * YOUNGS / RHO)
    dt = 0.1 * DX / c_classical
    nsteps = int(1.25 * length / c_classical / dt)
    deck = standing_wave(block(nx, ny, ny, dx=DX, boundary="p p p", m=m) + f"""
pair_style      peri/pmb/rate
pair_coeff      * * youngs {YOUNGS} horizon ${{delta}} gc constant 1e12
neighbor        {0.2 * DX} bin
fix             1 all nve
fix             PD all peri/dg {fixargs}
""", length, dt, nsteps)
    t = run_ok(deck, tmp_path).thermo()
    c_meas = measured_phase_speed(t, k)
    print(f"{fixargs}: {c_meas:.1f} m/s vs classical {c_classical:.1f} "
          f"({c_meas / c_classical - 1:+.3%})")
    assert abs(c_meas / c_classical - 1) < tol


def test_bar_modulus_from_a_uniaxial_stress_field(tmp_path):
    """Young's modulus of a 30 x 6 x 6 bar (m = 3) from its energy under the homogeneous
    uniaxial-stress field (eps, -eps/4, -eps/4): E_eff = 2 W / eps^2. Measured: all-in/out
    0.715 E, gauss 3 0.765 E, gauss 3 + correction 1.058 E. The issue's 2% is not reached;
    the correction takes the bar from 24-29% soft to 6% stiff."""
    import re

    eps = 1e-6
    results = {}
    for args in ("quadrature gauss 3", "quadrature gauss 3 correction energy"):
        deck = block(30, 6, 6, dx=DX, m=3.0) + f"""
pair_style      peri/pmb/rate
pair_coeff      * * youngs {YOUNGS} horizon ${{delta}} gc constant 1e12
neighbor        {0.2 * DX} bin
fix             PD all peri/dg {args}
compute         pe all pe/atom
compute         pesum all reduce sum c_pe
run             0
variable        ux atom {eps}*x
variable        uy atom {-0.25 * eps}*y
variable        uz atom {-0.25 * eps}*z
displace_atoms  all move v_ux v_uy v_uz units box
thermo_style    custom step c_pesum
thermo_modify   format float %.15g
run             0
"""
        res = run_ok(deck, tmp_path / args.replace(" ", "_"))
        natoms = int(re.search(r"Created (\d+) atoms", res.log).group(1))
        # energy densities summed over equal-volume particles: their mean is the bar's W
        results[args] = 2 * res.thermo()["c_pesum"][-1] / natoms / eps**2 / YOUNGS
        print(f"{args}: E_eff/E = {results[args]:.4f}")
    plain, corrected = results.values()
    assert plain < 0.8
    assert abs(corrected - 1) < 0.10 and abs(corrected - 1) < 0.3 * abs(plain - 1)


ISO = "quadrature gauss 3 correction isotropic"


def iso_factor_range(log):
    import re

    lo, hi = re.search(r"isotropic correction, \d+ sweeps, bond factors (\S+) to (\S+)",
                       log).groups()
    return float(lo), float(hi)


def test_energy_density_isotropic_correction(tmp_path):
    """correction isotropic (sign-constrained fit of per-bond factors to the isotropic stiffness
    tensor) under the body-diagonal strain. Measured: interior 0.006%, face 0.20%, edge 25.8%,
    corner 51.0%; factors 0.05 to 22.2. The face and interior targets (2%, 0.5%) are met; edges
    and corners are not, and cannot be by any fit with positive moduli: a point's family in a
    quarter (eighth) space cannot form the isotropic tensor (per-point NNLS bound, all bonds
    free: 27.6% (47.8%) of |C| in the Frobenius norm; bench/proto_iso_bound.py)."""
    err, d, res = energy_errors(tmp_path, ISO, classes=True)
    print({k: f"{v:.3%}" for k, v in err.items()})
    assert err["interior"] < 0.001
    assert err["face"] < 0.005
    assert err["edge"] < 0.30 and err["corner"] < 0.55    # what is achieved: see above
    lo, hi = iso_factor_range(res.log)
    assert lo >= 0.05 - 1e-12 and hi < 30.0


def test_isotropic_correction_rank_independent(tmp_path):
    """The fit is a sequence of Jacobi sweeps with the residuals of ghost partners forwarded
    before each: per-site energies agree on 1, 2 and 3 ranks (to summation-order rounding)."""
    def by_site(d):
        site = np.rint(np.stack([d["x"], d["y"], d["z"]]) / DX).astype(np.int64)
        order = np.lexsort(site)
        return d["c_pe"][order]

    ref = None
    for np_ in (1, 2, 3):
        _, d, res = energy_errors(tmp_path / f"np{np_}", ISO, nranks=np_, classes=True)
        pe = by_site(d)
        if ref is None:
            ref = pe
        else:
            assert np.max(np.abs(pe / ref - 1)) < 1e-10, np_


def test_bar_modulus_isotropic_correction(tmp_path):
    """The bar of test_bar_modulus_from_a_uniaxial_stress_field with correction isotropic.
    Measured: 1.0019 E (gauss 3 + energy: 1.058 E); the 2% target is met."""
    import re

    eps = 1e-6
    deck = block(30, 6, 6, dx=DX, m=3.0) + f"""
pair_style      peri/pmb/rate
pair_coeff      * * youngs {YOUNGS} horizon ${{delta}} gc constant 1e12
neighbor        {0.2 * DX} bin
fix             PD all peri/dg {ISO}
compute         pe all pe/atom
compute         pesum all reduce sum c_pe
run             0
variable        ux atom {eps}*x
variable        uy atom {-0.25 * eps}*y
variable        uz atom {-0.25 * eps}*z
displace_atoms  all move v_ux v_uy v_uz units box
thermo_style    custom step c_pesum
thermo_modify   format float %.15g
run             0
"""
    res = run_ok(deck, tmp_path)
    natoms = int(re.search(r"Created (\d+) atoms", res.log).group(1))
    e_eff = 2 * res.thermo()["c_pesum"][-1] / natoms / eps**2 / YOUNGS
    print(f"isotropic: E_eff/E = {e_eff:.4f}")
    assert abs(e_eff - 1) < 0.02


ENERGY_2D = """
units           si
dimension       2
boundary        s s p
atom_style      peri
atom_modify     map array
lattice         sq {dx!r}
region          box block 0 {n} 0 {n} -0.5 0.5
create_box      1 box
create_atoms    1 box
set             group all density {rho}
set             group all volume {vol!r}
pair_style      peri/pmb/rate thickness {b!r}
pair_coeff      * * youngs {E} horizon {delta!r} gc constant 1e12
neighbor        {skin!r} bin
fix             PD all peri/dg {fixargs}
compute         pe all pe/atom
run             0
variable        c equal {centre!r}
variable        s atom {eps!r}*((x-v_c)+(y-v_c))/2.0
displace_atoms  all move v_s v_s 0 units box
dump            d all custom 1 energy.dump id x y z c_pe f_PD[6]
dump_modify     d format float %.15g
run             0
"""


@pytest.mark.parametrize("fixargs,bounds", [
    # measured: interior 1.51%, sides 40.7%, corners 75.0%
    ("quadrature gauss 3 correction energy", (0.02, 0.45, 0.80)),
    # measured: interior 0.001%, sides 0.025%, corners 57.3% (a quarter plane: out of reach)
    ("quadrature gauss 3 correction isotropic", (0.001, 0.005, 0.60)),
])
def test_energy_density_2d_diagonal_strain(tmp_path, fixargs, bounds):
    """2d plane stress (16 x 16 block, m = 3, sheet 1e-4): in-plane uniaxial strain along the
    diagonal, W_cl = (9/16) E eps^2; max |W_PD/W_cl - 1| at interior points (5 or more spacings
    deep), side points and corners."""
    n, b = 16, 1e-4
    deck = ENERGY_2D.format(dx=DX, n=n, rho=RHO, vol=DX * DX * b, b=b, E=YOUNGS, delta=3.0 * DX,
                            skin=0.2 * DX, fixargs=fixargs, centre=n / 2 * DX, eps=EPS)
    run_ok(deck, tmp_path)
    (_, d), = read_dump(tmp_path / "energy.dump")
    err = d["c_pe"] / (9 / 16 * YOUNGS * EPS**2) - 1
    pos = np.rint(np.stack([d["x"], d["y"]]) / DX)
    lo, hi = pos.min(axis=1, keepdims=True), pos.max(axis=1, keepdims=True)
    depth = np.min(np.concatenate([pos - lo, hi - pos]), axis=0)
    nsides = np.sum((pos == lo) | (pos == hi), axis=0)
    got = [np.max(np.abs(err[m])) for m in (depth >= 5, (depth == 0) & (nsides == 1),
                                            nsides == 2)]
    print(f"{fixargs}: interior {got[0]:.3%}, sides {got[1]:.3%}, corners {got[2]:.3%}")
    for value, bound in zip(got, bounds):
        assert value < bound
