"""compute shpb/gauge, the virtual strain gauge of the specimen (He et al., section 2 and
Fig. 5): a prescribed homogeneous strain reads back to 1e-12; shear and strains along other
axes read 0; on a disc, face lo/hi select the layers next to that face and agree with an
independent evaluation from the dumped positions; malformed input stops with a clear error;
-np 2 gives what -np 1 gives."""

import re

import numpy as np
import pytest

from decks import RHO, YOUNGS, block
from lmprun import read_dump, run, run_ok

DX = 5e-4    # 3 mm gauge = 6 spacings
# a PD body that never breaks (huge G_c): the bond family is built from the undeformed
# positions by the first `run 0`; displace_atoms then imposes the displacement field
PAIR = f"""
pair_style      peri/pmb/rate rate constant 30.0
pair_coeff      * * youngs {YOUNGS} horizon ${{delta}} gc constant 1e12
fix             PD all peri/dg
"""

MEASURE = """
dump            ref all custom 1 ref.dump id x y z
dump_modify     ref format float %.17g
run             0
undump          ref
{displace}
thermo_style    custom step {columns}
thermo_modify   format float %.17g
dump            cur all custom 1 cur.dump id x y z
dump_modify     cur format float %.17g
run             0
"""


def displace(ux="0", uy="0", uz="0"):
    """displace_atoms by u(X): x, y, z in the expressions are the reference coordinates (kept
    by fix store/state, since displace_atoms moves x before it evaluates the y variable)."""
    ref = {a: f"f_ref[{k + 1}]" for k, a in enumerate("xyz")}
    ux, uy, uz = (re.sub(r"\b([xyz])\b", lambda m: ref[m.group(1)], e) for e in (ux, uy, uz))
    return f"""fix             ref all store/state 0 x y z
variable        ux atom {ux}
variable        uy atom {uy}
variable        uz atom {uz}
displace_atoms  all move v_ux v_uy v_uz units box"""


def gauge_deck(body, computes, field, extra=""):
    """body + PD pair style + `compute` lines, the field imposed after the first run 0; thermo
    reports c_ID[1..4] of every compute."""
    ids = [line.split()[1] for line in computes.strip().splitlines()]
    columns = " ".join(f"c_{i}[{k}]" for i in ids for k in range(1, 5))
    return body + PAIR + extra + computes + MEASURE.format(displace=field, columns=columns)


def readings(res, ids):
    t = res.thermo()
    return {i: np.array([t[f"c_{i}[{k}]"][-1] for k in range(1, 5)]) for i in ids}


def block_body(boundary="s s s"):
    # 21 x 11 x 5 planes (shrink-wrapped boundaries keep the upper planes), centroid
    # (10, 5, 2) spacings
    return block(20, 10, 4, dx=DX, boundary=boundary)


# (name, field, gauge keywords, expected strain)
HOMOGENEOUS = {
    "uniaxial x": (displace(ux="1e-3*x+2e-6"), "", 1e-3),
    "triaxial, gauge x": (displace(ux="1e-3*x", uy="-2.5e-4*y", uz="-2.5e-4*z"), "", 1e-3),
    "triaxial, gauge y": (displace(ux="1e-3*x", uy="-2.5e-4*y", uz="-2.5e-4*z"),
                          "direction y length 2e-3", -2.5e-4),
    "triaxial, gauge z": (displace(ux="1e-3*x", uy="-2.5e-4*y", uz="7e-4*z"),
                          "direction z face y none length 1e-3", 7e-4),
    "off-centre gauge": (displace(ux="1e-3*x"), "center 3.2e-3 2.1e-3 1e-3 length 2.5e-3", 1e-3),
    # ends between lattice planes: the slabs' centroids are 5 spacings apart, not 5.8
    "length off the lattice": (displace(ux="1e-3*x"), "length 2.9e-3", 1e-3),
    "strain with shear on top": (displace(ux="1e-3*x+3e-3*y+2e-3*z", uy="4e-3*x"), "", 1e-3),
    # strains along other axes and shears: the gauge along x reads nothing
    "strain along y": (displace(uy="1e-3*y"), "", 0.0),
    "strain along z": (displace(uz="1e-3*z"), "", 0.0),
    "shear xy": (displace(ux="2e-3*y"), "", 0.0),
    "shear yx": (displace(uy="2e-3*x"), "", 0.0),
    "shear xz": (displace(ux="2e-3*z", uz="2e-3*x"), "", 0.0),
    "rigid translation": (displace(ux="1e-5", uy="-3e-5", uz="2e-5"), "", 0.0),
}


@pytest.mark.parametrize("name", sorted(HOMOGENEOUS))
def test_block_homogeneous_strain(tmp_path, name):
    field, keywords, expected = HOMOGENEOUS[name]
    deck = gauge_deck(block_body(), f"compute g all shpb/gauge {keywords}\n", field)
    strain, count, du, span = readings(run_ok(deck, tmp_path), ["g"])["g"]
    print(f"{name}: strain {strain!r} (expected {expected}), {count:.0f} particles, "
          f"span {span!r}")
    # 1e-12 of the applied strains (1e-3): x - x0 keeps ~1e-13 of u at these coordinates
    assert abs(strain - expected) <= 1e-12 * 1e-3
    assert count > 0
    assert strain == pytest.approx(du / span, rel=1e-15, abs=1e-30)


def test_block_default_gauge_geometry(tmp_path):
    """Default gauge: along x, 3 mm, centred on the centroid, half-width one spacing: slabs of
    3 planes (x = 7, 13 spacings +- 1) times 3 rows (y = 5 +- 1) times 5 layers."""
    deck = gauge_deck(block_body(), "compute g all shpb/gauge\n", displace(ux="1e-3*x"))
    res = run_ok(deck, tmp_path)
    strain, count, du, span = readings(res, ["g"])["g"]
    assert count == 2 * 3 * 3 * 5
    assert span == pytest.approx(3e-3, rel=1e-14)
    assert du == pytest.approx(3e-6, rel=1e-12)
    assert "compute shpb/gauge g: along x at (0.005, 0.0025, 0.001), length 0.003" in res.log


def test_periodic_wrap_uses_minimum_image(tmp_path):
    """A block periodic in x (20 planes) translated by 0.45 box lengths: the particles of the
    gauge's +x end (planes 12, 13) wrap around, those of its -x end (6, 7) do not; x - x0 is
    taken as the minimum image, and the strain is still the applied one."""
    body = block(20, 10, 4, dx=DX, boundary="p s s")
    deck = gauge_deck(body, "compute g all shpb/gauge\n",
                      displace(ux=f"{0.45 * 20 * DX!r}+1e-3*x"))
    res = run_ok(deck, tmp_path)
    strain = readings(res, ["g"])["g"][0]
    ref, cur = read_dump(tmp_path / "ref.dump")[0][1], read_dump(tmp_path / "cur.dump")[-1][1]
    assert np.any(cur["x"] < ref["x"]), "no particle wrapped: the test would not cover it"
    assert abs(strain - 1e-3) <= 1e-15


# ------------------------------------------------------------------ the disc
R, NZ = 10, 5    # radius in spacings; 6 layers z = 0..5 spacings


def disc_body():
    return f"""
units           si
dimension       3
boundary        s s s
atom_style      peri
atom_modify     map array
lattice         sc {DX}
region          box block {-R - 1} {R + 1} {-R - 1} {R + 1} 0 {NZ}
create_box      2 box
region          disc cylinder z 0 0 {R} 0 {NZ}
create_atoms    1 region disc
set             group all density {RHO}
set             group all volume {DX**3!r}
variable        dx equal {DX!r}
variable        delta equal {3.0001 * DX!r}
"""


def reference_reading(ref, cur, direction="x", normal="z", face="none", length=3e-3,
                      width=DX, center=None):
    """The gauge evaluated from dumped reference and current positions, independently of the
    compute: mean u_d over each end slab and strip (and face layer), over the slabs' span."""
    axes = "xyz"
    d, n = direction, normal
    t = axes[3 - axes.index(d) - axes.index(n)]
    c = {a: np.mean(ref[a]) for a in axes} if center is None else dict(zip(axes, center))
    tol = width * (1 + 1e-9)
    sel = np.abs(ref[t] - c[t]) <= tol
    if face == "lo":
        sel &= ref[n] - ref[n].min() <= tol
    elif face == "hi":
        sel &= ref[n].max() - ref[n] <= tol
    u = cur[d] - ref[d]
    out = {}
    for sign in (-1, 1):
        s = sel & (np.abs(ref[d] - (c[d] + sign * length / 2)) <= tol)
        out[sign] = (u[s].mean(), (ref[d][s] - c[d]).mean(), s.sum())
    du, span = out[1][0] - out[-1][0], out[1][1] - out[-1][1]
    return np.array([du / span, out[1][2] + out[-1][2], du, span])


def test_disc_homogeneous_strain(tmp_path):
    """The Brazilian disc (axis z) under a homogeneous field: the gauges along x (tension) and
    y (loading) read its normal strains; the face gauges read the same."""
    computes = """
compute gx all shpb/gauge
compute gy all shpb/gauge direction y
compute lo all shpb/gauge face z lo
compute hi all shpb/gauge face z hi
"""
    field = displace(ux="8e-4*x+1e-3*y", uy="-2e-3*y+5e-4*x", uz="3e-4*z+2e-4*x")
    res = run_ok(gauge_deck(disc_body(), computes, field), tmp_path)
    r = readings(res, ["gx", "gy", "lo", "hi"])
    print({k: v[0] for k, v in r.items()})
    for name, expected in (("gx", 8e-4), ("gy", -2e-3), ("lo", 8e-4), ("hi", 8e-4)):
        assert abs(r[name][0] - expected) <= 1e-12 * 1e-3, name
    # 3 planes x 3 rows per end; the face gauges take 2 of the 6 layers
    assert r["gx"][1] == 2 * 3 * 3 * (NZ + 1)
    assert r["lo"][1] == 2 * 3 * 3 * 2 and r["hi"][1] == 2 * 3 * 3 * 2


def test_disc_faces_follow_a_through_thickness_gradient(tmp_path):
    """u_x = eps (1 + k z) x: the strain along x grows with z; face lo reads the mean over the
    two bottom layers, face hi over the two top ones, face none over all six. The full vector
    matches an independent evaluation from the dumps."""
    eps, k = 1e-3, 200.0    # k z goes to 0.5 at the top layer
    computes = """
compute none all shpb/gauge face z none
compute lo all shpb/gauge face z lo
compute hi all shpb/gauge face z hi
compute wide all shpb/gauge face z hi width 1.2e-3 length 4e-3
"""
    field = displace(ux=f"{eps}*(1+{k}*z)*x+3e-4*y*y/{DX}", uy="1e-4*x*z/" + repr(DX))
    res = run_ok(gauge_deck(disc_body(), computes, field), tmp_path)
    r = readings(res, ["none", "lo", "hi", "wide"])
    ref, cur = read_dump(tmp_path / "ref.dump")[0][1], read_dump(tmp_path / "cur.dump")[-1][1]

    zmean = {"none": NZ / 2 * DX, "lo": 0.5 * DX, "hi": (NZ - 0.5) * DX}
    for face, z in zmean.items():
        expected = eps * (1 + k * z)
        print(f"face {face}: strain {r[face][0]!r}, expected {expected!r}")
        assert r[face][0] == pytest.approx(expected, rel=1e-12)
    assert r["lo"][0] < r["none"][0] < r["hi"][0]

    for name, kw in (("none", {}), ("lo", dict(face="lo")), ("hi", dict(face="hi")),
                     ("wide", dict(face="hi", width=1.2e-3, length=4e-3))):
        expected = reference_reading(ref, cur, **kw)
        np.testing.assert_allclose(r[name], expected, rtol=1e-12, atol=0, err_msg=name)


# ------------------------------------------------------------------ errors
ERROR_SETUP = """
units           {units}
boundary        s s s
atom_style      {atom_style}
atom_modify     map array
lattice         sc 5e-4
region          box block 0 10 0 6 0 4
create_box      2 box
create_atoms    1 box
{props}
{compute}
thermo_style    custom step c_g
run             0
"""
VOLUMES = "set group all density 4750\nset group all volume 1.25e-10"
PERI = VOLUMES + """
pair_style      peri/pmb/rate rate constant 30.0
pair_coeff      * * youngs 500e9 horizon 1.50005e-3 gc constant 1e12"""

ERRORS = {
    "gauge outside the specimen": ("compute g all shpb/gauge center 0.02 0.001 0.001", {},
                                   "the gauge lies outside the specimen"),
    "strip outside the specimen": ("compute g all shpb/gauge center 0.0025 0.01 0.001", {},
                                   "the gauge lies outside the specimen"),
    "one end outside": ("compute g all shpb/gauge center 0.004 0.001 0.001 length 6e-3", {},
                        "no particle of group all at the gauge end (x = 0.007 +- 0.0005"),
    "negative length": ("compute g all shpb/gauge length -3e-3", {}, "length must be > 0"),
    "zero length": ("compute g all shpb/gauge length 0", {}, "length must be > 0"),
    "zero width": ("compute g all shpb/gauge width 0", {}, "width must be > 0"),
    "unknown keyword": ("compute g all shpb/gauge colour red", {},
                        "Unknown compute shpb/gauge keyword 'colour'"),
    "unknown reading": ("compute g all shpb/gauge reading middle", {},
                        "Unknown compute shpb/gauge reading 'middle': use centroids or ends"),
    "reading without value": ("compute g all shpb/gauge reading", {}, "missing argument"),
    "unknown direction": ("compute g all shpb/gauge direction r", {},
                          "Unknown compute shpb/gauge direction 'r'"),
    "unknown face axis": ("compute g all shpb/gauge face w lo", {},
                          "Unknown compute shpb/gauge face axis 'w'"),
    "unknown face side": ("compute g all shpb/gauge face z top", {},
                          "Unknown compute shpb/gauge face side 'top'"),
    "face without side": ("compute g all shpb/gauge face z", {}, "missing argument"),
    "center with two numbers": ("compute g all shpb/gauge center 1 2", {}, "missing argument"),
    "non-numeric length": ("compute g all shpb/gauge length long", {}, "Expected floating point"),
    "gauge along the face normal": ("compute g all shpb/gauge direction y face y lo", {},
                                    "lies along the face normal"),
    "direction z without face": ("compute g all shpb/gauge direction z", {},
                                 "direction z needs 'face x|y lo|hi|none'"),
    "no default length outside si": ("compute g all shpb/gauge", dict(units="metal"),
                                     "needs 'length L' with units metal"),
    "wrong atom style": ("compute g all shpb/gauge", dict(atom_style="atomic", props="mass * 1"),
                         "requires atom_style peri"),
    "empty group": ("group nobody type 2\ncompute g nobody shpb/gauge", {},
                    "group nobody has no particles"),
    # atom_style peri's default volume is 1: a default width of 1 m takes in everything (the
    # pair style would stop first, so there is none)
    "volumes not set": ("compute g all shpb/gauge", dict(props="set group all density 4750"),
                        "are the particle volumes set?"),
    "both ends on the same particles": ("compute g all shpb/gauge center 0.00225 0.0015 0.001 "
                                        "length 1e-5", {}, "both gauge ends average the same"),
}


@pytest.mark.parametrize("name", sorted(ERRORS))
def test_malformed_input_gives_clear_error(tmp_path, name):
    compute, overrides, expected = ERRORS[name]
    fields = dict(units="si", atom_style="peri", props=PERI, compute=compute)
    fields.update(overrides)
    res = run(ERROR_SETUP.format(**fields), tmp_path)
    assert res.returncode > 0, f"expected a LAMMPS error, got return code {res.returncode}"
    assert res.error is not None, "no ERROR line: " + res.stdout[-500:]
    assert expected in res.error, res.error


def test_error_baseline_runs(tmp_path):
    fields = dict(units="si", atom_style="peri", props=PERI, compute="compute g all shpb/gauge")
    res = run(ERROR_SETUP.format(**fields), tmp_path)
    assert res.returncode == 0 and res.error is None, res.error
    assert res.thermo()["c_g"][-1] == 0.0


# ------------------------------------------------------------------ MPI
def test_two_ranks_agree_with_one(tmp_path):
    """The gauge ends sit on different ranks under -np 2 (the disc is split along x): the same
    readings as -np 1 for a static field, and along a short elastic run."""
    computes = """
compute g all shpb/gauge
compute lo all shpb/gauge face z lo
"""
    field = displace(ux="1e-3*(1+200*z)*x+1e-4*y", uy="-3e-4*y")
    dt = 0.1 * DX / (YOUNGS / RHO) ** 0.5
    dynamic = f"""
velocity        all set 0 0 0
fix             1 all nve
timestep        {dt!r}
thermo          10
run             60
"""
    deck = gauge_deck(disc_body(), computes, field) + dynamic
    results = {}
    for np_ in (1, 2):
        res = run_ok(deck, tmp_path / f"np{np_}", np=np_)
        static = readings_run(res, ["g", "lo"], -2)
        moving = res.thermo(-1)
        results[np_] = (static, moving)
    (s1, m1), (s2, m2) = results[1], results[2]
    for name in ("g", "lo"):
        print(f"{name}: np1 {s1[name].tolist()}, np2 {s2[name].tolist()}")
        assert s1[name][1] == s2[name][1]
        np.testing.assert_allclose(s2[name], s1[name], rtol=1e-14, atol=0)
    assert len(m1["Step"]) == 7
    for col in ("c_g[1]", "c_lo[1]", "c_g[3]"):
        print(f"{col}: np1 {m1[col][-1]!r}, np2 {m2[col][-1]!r}")
        assert np.ptp(m1[col]) > 0, "the run did not change the reading"
        np.testing.assert_allclose(m2[col], m1[col], rtol=1e-10, atol=1e-12 * abs(m1[col]).max())


def readings_run(res, ids, run_index):
    t = res.thermo(run_index)
    return {i: np.array([t[f"c_{i}[{k}]"][-1] for k in range(1, 5)]) for i in ids}
