"""compute peri/fragments: fragment IDs, counts and mass shares of thin discs that are intact,
cut in two, torn in two by velocity, or joined by loose particles, checked against the
connected sets of the horizon graph computed here; the same results with 1, 2 and 3 ranks
(and 4 on a 2 x 2 grid), including a fragment that crosses rank boundaries more than once;
periodic images; a subgroup; clear errors for bad input."""

import numpy as np
import pytest

from lmprun import read_dump, run, run_ok

DX = 1e-4
DELTA = 3.0001 * DX
RHO = 4750.0
VOLUME = DX**3

# a disc of radius 12 spacings and 3 layers (about 1300 particles) in a shrink-wrapped box;
# {shape} carves it, {extra} adds loose particles, a processor grid or velocities
DECK = """
units           si
dimension       3
boundary        {boundary}
atom_style      peri
atom_modify     map array
{processors}
lattice         sc {dx!r}
region          box block -16 16 -16 16 0 2
create_box      1 box
region          disc {body} units lattice
create_atoms    1 region disc
{shape}
{extra}
set             group all density {rho!r}
set             group all volume {volume!r}
pair_style      peri/pmb/rate rate constant 10
pair_coeff      * * youngs 500e9 horizon {delta!r} gc linear 27.13 43.80
neighbor        {skin!r} bin
neigh_modify    every 1 delay 0 check yes
fix             1 all nve
fix             PD all peri/dg
compute         F {group} peri/fragments {args}
compute         H all peri/fragments fix PD large 0.6
thermo_style    custom step c_F[*] c_H[2] c_H[5] f_PD[2]
thermo_modify   format float %.15g
thermo          {every}
dump            d all custom {every} f.dump id x y z c_F f_PD[4]
dump_modify     d format float %.17g
dump            L all local {every} f.local c_F[1] c_F[2] c_F[3] c_F[4]
dump_modify     L format float %.17g
timestep        1.9e-9
run             {nsteps}
"""

# the lattice planes |x| <= 2 removed: the halves are 6 spacings apart, twice the horizon
CUT = "region gap block -2.5 2.5 INF INF INF INF units lattice\ndelete_atoms region gap"
# a C: the annulus 7..12 spacings without its x > 2, |y| < 3 part
C_SHAPE = ("region hole cylinder z 0 0 6.5 INF INF units lattice\ndelete_atoms region hole\n"
           "region mouth block 2.5 INF -3.5 3.5 INF INF units lattice\n"
           "delete_atoms region mouth")
# four particles farther than the horizon from the disc and from each other
LOOSE = [(15, 15, 1), (-15, 15, 1), (15, -15, 1), (-15, -15, 0)]
LOOSE_DECK = "\n".join(f"create_atoms    1 single {x} {y} {z} units lattice" for x, y, z in LOOSE)
# the halves x > 0.5 and x < 0.5 spacings fly apart at 120 m/s: the bonds across break
TEAR = ("variable vx atom 60.0*(x>0.5*{dx})-60.0*(x<0.5*{dx})\n"
        "velocity all set v_vx 0 0 units box").format(dx=DX)


DISC = "cylinder z 0 0 12 0 2"
# a bar along x through the box, which may be periodic in x (32 spacings)
BAR = "block -16 16 -4 4 0 2"
BAR_LENGTH = 32 * DX


def deck(shape="", extra="", args="", nsteps=0, processors="", body=DISC, boundary="s s s",
         group="all"):
    return DECK.format(shape=shape, extra=extra, args=args, nsteps=nsteps, every=max(nsteps, 1),
                       body=body, boundary=boundary, group=group, processors=processors, dx=DX,
                       rho=RHO, volume=VOLUME, delta=DELTA, skin=0.3 * DX)


def fragment_run(workdir, np_=1, **kw):
    """Run a deck; return its last thermo row, last dump frame and local rows."""
    res = run_ok(deck(**kw), workdir, np=np_)
    thermo = {k: v[-1] for k, v in res.thermo().items()}
    _, atoms = read_dump(workdir / "f.dump")[-1]
    return thermo, atoms, read_local(workdir / "f.local")


def read_local(path):
    """Rows of the last frame of a 'dump local' file."""
    lines = path.read_text().splitlines()
    start = max(k for k, l in enumerate(lines) if l.startswith("ITEM: NUMBER OF ENTRIES"))
    n = int(lines[start + 1])
    return np.array([[float(w) for w in l.split()] for l in lines[start + 7:start + 7 + n]])


def components(x, cutoff, period_x=None):
    """Connected sets of the graph joining particles closer than cutoff (by minimum image
    along x if period_x is given): one label per particle (the index of the set's first
    particle)."""
    n = len(x)
    d = x[:, None, :] - x[None, :, :]
    if period_x:
        d[..., 0] -= period_x * np.rint(d[..., 0] / period_x)
    d2 = (d**2).sum(axis=-1)
    adj = d2 <= cutoff**2
    label = -np.ones(n, dtype=int)
    for s in range(n):
        if label[s] >= 0:
            continue
        label[s] = s
        stack = [s]
        while stack:
            i = stack.pop()
            for j in np.nonzero(adj[i] & (label < 0))[0]:
                label[j] = s
                stack.append(j)
    return label


def expected(atoms, sets, large=0.05):
    """Per-atom fragment IDs (smallest atom ID of each set) and the compute's vector for the
    given partition (particles of equal mass)."""
    ids = atoms["id"].astype(np.int64)
    frag_id = np.empty_like(ids)
    sizes = []
    for s in np.unique(sets):
        members = sets == s
        frag_id[members] = ids[members].min()
        sizes.append(members.sum())
    shares = np.sort(np.array(sizes, dtype=float) / len(ids))[::-1]
    vec = [len(sizes), (shares > large).sum(), shares[0], shares[1] if len(shares) > 1 else 0.0,
           shares[shares > large].sum(), sum(1 for n in sizes if n == 1)]
    return frag_id, np.array(vec, dtype=float)


def vector(thermo):
    return np.array([thermo[f"c_F[{k}]"] for k in range(1, 7)])


def check_against_graph(thermo, atoms, local, sets):
    frag_id, vec = expected(atoms, sets)
    assert np.array_equal(atoms["c_F"].astype(np.int64), frag_id), "per-atom fragment IDs"
    np.testing.assert_allclose(vector(thermo), vec, rtol=1e-12, atol=1e-15)
    # local rows: ID, particles, mass, share per fragment, largest first
    assert local.shape == (vec[0], 4)
    assert np.all(np.diff(local[:, 2]) <= 0), "rows not ordered by mass"
    assert sorted(local[:, 0].astype(np.int64)) == sorted(set(frag_id))
    np.testing.assert_allclose(local[:, 2], local[:, 1] * RHO * VOLUME, rtol=1e-12)
    np.testing.assert_allclose(local[:, 3].sum(), 1.0, rtol=1e-12)
    np.testing.assert_allclose(local[0, 3], vec[2], rtol=1e-12)
    return vec


def positions(atoms):
    return np.stack([atoms[c] for c in ("x", "y", "z")], axis=1)


def test_intact_disc_is_one_large_fragment(tmp_path):
    thermo, atoms, local = fragment_run(tmp_path)
    vec = check_against_graph(thermo, atoms, local, components(positions(atoms), DELTA))
    assert list(vec) == [1, 1, 1.0, 0.0, 1.0, 0]
    assert atoms["c_F"].min() == 1 == atoms["id"].min()
    assert thermo["c_H[2]"] == 1    # all the mass is more than 60%


def test_cut_disc_is_two_large_halves(tmp_path):
    thermo, atoms, local = fragment_run(tmp_path, shape=CUT)
    vec = check_against_graph(thermo, atoms, local, components(positions(atoms), DELTA))
    assert vec[0] == 2 and vec[1] == 2 and vec[5] == 0
    assert vec[2] == vec[3] == 0.5    # symmetric halves
    # with large 0.6 neither half counts as large
    assert thermo["c_H[2]"] == 0 and thermo["c_H[5]"] == 0


def test_loose_particles_are_isolated_fragments(tmp_path):
    thermo, atoms, local = fragment_run(tmp_path, extra=LOOSE_DECK)
    vec = check_against_graph(thermo, atoms, local, components(positions(atoms), DELTA))
    n = len(atoms["id"])
    assert vec[0] == 1 + len(LOOSE) and vec[1] == 1 and vec[5] == len(LOOSE)
    np.testing.assert_allclose(vec[2], (n - len(LOOSE)) / n, rtol=1e-12)
    np.testing.assert_allclose(vec[3], 1.0 / n, rtol=1e-12)
    # a loose particle has no bond at all: fix peri/dg agrees
    assert np.sum(atoms["f_PD[4]"] == 0) == len(LOOSE)


def test_uses_the_fix_the_pair_style_creates(tmp_path):
    # no fix peri/dg in the input: pair_style peri/pmb/rate makes PERI_DG, the compute finds it
    text = deck(shape=CUT).replace("fix             PD all peri/dg\n", "")
    text = text.replace("fix PD large 0.6", "fix PERI_DG large 0.6")
    text = text.replace(" f_PD[2]", "").replace(" f_PD[4]", "")
    assert "peri/dg" not in text
    res = run_ok(text, tmp_path)
    thermo = {k: v[-1] for k, v in res.thermo().items()}
    assert list(vector(thermo)) == [2, 2, 0.5, 0.5, 1.0, 0]
    assert thermo["c_H[2]"] == 0


def test_large_keyword_changes_only_the_large_counts(tmp_path):
    # 4 loose particles of 1/1305 each: with large 0 they count as large too
    thermo, atoms, _ = fragment_run(tmp_path, extra=LOOSE_DECK, args="large 0")
    vec = vector(thermo)
    assert vec[0] == 5 and vec[1] == 5 and vec[4] == 1.0 and vec[5] == 4


def test_periodic_bar_cut_once_stays_one_fragment(tmp_path):
    # cut across the middle, the bar is still joined through the periodic boundary in x
    for np_ in (1, 3):
        thermo, atoms, local = fragment_run(tmp_path / f"np{np_}", np_, body=BAR,
                                            boundary="p s s", shape=CUT)
        sets = components(positions(atoms), DELTA, period_x=BAR_LENGTH)
        vec = check_against_graph(thermo, atoms, local, sets)
        assert vec[0] == 1 and vec[1] == 1
        # without the periodic image the graph would have two parts
        assert len(set(components(positions(atoms), DELTA))) == 2


def test_periodic_bar_cut_twice_is_two_fragments(tmp_path):
    # the lattice planes x >= 13 removed too: 4 spacings from x = 12 to the image of x = -16
    shape = (CUT + "\nregion ends block 12.5 INF INF INF INF INF units lattice\n"
             "delete_atoms region ends")
    for np_ in (1, 3):
        thermo, atoms, local = fragment_run(tmp_path / f"np{np_}", np_, body=BAR,
                                            boundary="p s s", shape=shape)
        sets = components(positions(atoms), DELTA, period_x=BAR_LENGTH)
        vec = check_against_graph(thermo, atoms, local, sets)
        assert vec[0] == 2 and vec[1] == 2


def test_group_limits_the_fragments(tmp_path):
    # the left part of an intact disc: bonds to particles outside the group do not count,
    # and those particles get fragment ID 0 and no share of the mass
    extra = ("region left block INF -0.5 INF INF INF INF units lattice\n"
             "group left region left")
    for np_ in (1, 2):
        thermo, atoms, _ = fragment_run(tmp_path / f"np{np_}", np_, extra=extra, group="left")
        inside = atoms["x"] < -0.5 * DX
        assert 0 < inside.sum() < len(inside)
        assert np.all(atoms["c_F"][~inside] == 0)
        assert np.all(atoms["c_F"][inside] == atoms["id"][inside].min())
        assert list(vector(thermo)) == [1, 1, 1.0, 0.0, 1.0, 0]


def tear(workdir, np_, processors=""):
    thermo, atoms, local = fragment_run(workdir, np_, extra=TEAR, nsteps=40,
                                        processors=processors)
    # the two halves by initial lattice site (the particles moved 4.6 um in 40 steps)
    frames = read_dump(workdir / "f.dump")
    x0 = frames[0][1]["x"]
    assert np.array_equal(frames[0][1]["id"], atoms["id"])
    sets = (x0 > 0.5 * DX).astype(int)
    return thermo, atoms, local, sets


def test_disc_torn_by_velocity_breaks_into_its_halves(tmp_path):
    thermo, atoms, local, sets = tear(tmp_path, 1)
    assert thermo["f_PD[2]"] > 0, "no bond broke"
    vec = check_against_graph(thermo, atoms, local, sets)
    assert vec[0] == 2 and vec[1] == 2 and vec[5] == 0


def site_partition(atoms):
    """A rank-count-independent view of the fragments: the set of lattice sites of each."""
    site = np.rint(positions(atoms) / DX).astype(np.int64)
    groups = {}
    for s, f in zip(map(tuple, site), atoms["c_F"].astype(np.int64)):
        groups.setdefault(f, set()).add(s)
    return sorted(sorted(g) for g in groups.values())


CASES = {
    "intact": dict(),
    "cut": dict(shape=CUT),
    "loose": dict(extra=LOOSE_DECK),
    # slabs along x: the two arms of the C meet only through the other ranks, so the label
    # of the smallest ID has to travel around the C through all of them
    "C across x slabs": dict(shape=C_SHAPE, processors="processors * 1 1"),
    # slabs along y: the middle rank holds the back of the C and two stubs of its arms
    "C across y slabs": dict(shape=C_SHAPE, processors="processors 1 * 1"),
    # 2 x 2 ranks with 4 (oversubscribed)
    "C on a 2d grid": dict(shape=C_SHAPE, processors="processors * * 1", ranks=(1, 4)),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_ranks_agree(tmp_path, case):
    kw = dict(CASES[case])
    ranks = kw.pop("ranks", (1, 2, 3))
    results = {}
    for np_ in ranks:
        thermo, atoms, local = fragment_run(tmp_path / f"np{np_}", np_, **kw)
        vec = check_against_graph(thermo, atoms, local, components(positions(atoms), DELTA))
        results[np_] = (vec, site_partition(atoms))
    if case.startswith("C"):
        assert results[1][0][0] == 1, "the C must be one fragment"
    for np_ in ranks[1:]:
        assert np.array_equal(results[np_][0], results[1][0]), f"np {np_} vector"
        assert results[np_][1] == results[1][1], f"np {np_} partition"


def test_ranks_agree_on_torn_disc(tmp_path):
    results = {}
    for np_ in (1, 2, 3):
        thermo, atoms, local, sets = tear(tmp_path / f"np{np_}", np_)
        results[np_] = (check_against_graph(thermo, atoms, local, sets), thermo["f_PD[2]"])
    for np_ in (2, 3):
        assert np.array_equal(results[np_][0], results[1][0])
        assert results[np_][1] == results[1][1]


ERRORS = {
    "unknown fix ID": ("fix nope", "fix ID 'nope' does not exist"),
    "fix of another style": ("fix 1", "is a fix nve, not a fix peri/dg"),
    "large above 1": ("large 1.5", "large must be a share of the group's mass in [0, 1)"),
    "large of 1": ("large 1", "large must be a share of the group's mass in [0, 1)"),
    "negative large": ("large -0.1", "large must be a share of the group's mass in [0, 1)"),
    "large without value": ("large", "missing argument"),
    "non-numeric large": ("large big", "Expected floating point"),
    "unknown keyword": ("size 3", "Unknown compute peri/fragments keyword 'size'"),
}


@pytest.mark.parametrize("name", sorted(ERRORS))
def test_bad_input_gives_clear_error(tmp_path, name):
    args, message = ERRORS[name]
    res = run(deck(args=args), tmp_path)
    assert res.returncode > 0, f"expected a LAMMPS error, got return code {res.returncode}"
    assert res.error is not None, "no ERROR line: " + res.stdout[-500:]
    assert message in res.error, res.error


def test_needs_atom_style_peri(tmp_path):
    res = run("""
atom_style atomic
region box block 0 1 0 1 0 1
create_box 1 box
compute F all peri/fragments
""", tmp_path)
    assert res.error is not None and "requires atom_style peri" in res.error, res.error
