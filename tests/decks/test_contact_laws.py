"""fix shpb/bar contact laws on a Brazilian disc: Hertz's width on the true surface, the same
bar force on 1, 2 and 3 ranks, a restart that continues the contact, the legacy penalty
unchanged, and every malformed contact keyword refused with a clear error (issue 12)."""

import math
import shutil

import numpy as np
import pytest

from lmprun import run, run_ok
from test_shpb_bar import DX, SPECIMEN, read_gauges

SURFACE = "surface cylinder z 0 0 0.005 0 0.005 specimen 500e9 0.25"
HERTZ = f"contact hertz {SURFACE}"
E_STAR = 1.0 / ((1 - 0.3 ** 2) / 190e9 + (1 - 0.25 ** 2) / 500e9)


def disc_deck(contact=HERTZ, transmitted_contact=None, pulse="halfsine 300e6 40e-6",
              nsteps=2500, gc="constant 1e12", extra="", after=""):
    transmitted_contact = contact if transmitted_contact is None else transmitted_contact
    return SPECIMEN.format(gc=gc) + f"""
fix             inc all shpb/bar incident y pulse {pulse} {contact} output inc.csv
fix             tra all shpb/bar transmitted y {transmitted_contact} output tra.csv
{extra}
thermo_style    custom step time f_inc[2] f_tra[2] f_inc[8] f_inc[9] f_inc[10] f_inc
thermo_modify   format float %.15g
thermo          100
run             {nsteps}
{after}
"""


def read_contact(path):
    """Columns of a fix_modify write_contact file."""
    lines = [l for l in open(path).read().splitlines() if not l.startswith("#")]
    names = lines[0].split(",")
    data = np.array([[float(w) for w in l.split(",")] for l in lines[1:]])
    return {n: data[:, k] for k, n in enumerate(names)}


def test_hertz_width_and_pressure_follow_hertz(tmp_path):
    """Elastic disc pressed to 51 kN: the loaded half-width (second moment of the load,
    2 sqrt(<t^2>)) within 25% of Hertz's a = sqrt(4 P R / (pi B E*)), the points' tractions
    E* sqrt(g / 2R), the load they carry the bar force, and the width growing with the load
    as Hertz's does (a ~ sqrt(P), not fixed by the lattice)."""
    res = run_ok(disc_deck(after="fix_modify inc write_contact contact.csv"), tmp_path)
    th = res.thermo()
    force, width = th["f_inc[2]"], th["f_inc[9]"]
    hertz = np.sqrt(4 * force / 0.005 * 0.005 / (math.pi * E_STAR))
    loaded = force > 0.3 * force.max()
    ratio = width[loaded] / hertz[loaded]
    # measured 1.02-1.17 at this coarse grid (dx 0.5 mm: the Hertz half-width is 1.3 dx;
    # 1.04-1.27 with a kernel of 1.5 spacings); printed for the CI log
    print("width / Hertz:", np.round(ratio, 3))
    assert np.all(np.abs(ratio - 1) < 0.25), ratio
    # the width follows sqrt(P): over a 3x rise of the load it grows, as Hertz's does
    assert width[loaded][-1] > 1.4 * width[loaded][0]
    c = read_contact(tmp_path / "contact.csv")
    g = c["penetration_at_peak_m"]
    touching = g > 1e-6                                      # beyond the ramp (1e-3 spacings)
    assert touching.sum() > 20
    assert np.allclose(c["traction_at_peak"][touching],
                       E_STAR * np.sqrt(g[touching] / (2 * 0.005)), rtol=1e-9)
    load = np.sum(c["measure"] * c["traction_at_peak"])
    assert abs(load / force.max() - 1) < 1e-6


def test_hertz_contact_on_1_2_3_ranks_and_after_a_restart(tmp_path):
    """The contact points are one global list: the bar records of -np 1, 2 and 3 agree to
    round-off for an elastic disc; a restart half-way continues them; a restart with another
    contact law is refused."""
    deck = disc_deck(nsteps=1200)
    for n in (1, 2, 3):
        run_ok(deck, tmp_path / f"np{n}", np=n)
    for name in ("inc.csv", "tra.csv"):
        a = read_gauges(tmp_path / "np1" / name)
        scale = np.max(np.abs(a["gauge1_strain"]))
        assert scale > 0
        for n in (2, 3):
            b = read_gauges(tmp_path / f"np{n}" / name)
            assert np.max(np.abs(a["gauge1_strain"] - b["gauge1_strain"])) <= 1e-9 * scale

    half = deck.replace("run             1200", "run             600\nwrite_restart   half.restart")
    run_ok(half, tmp_path / "first")
    second = """
read_restart    half.restart
neighbor        {skin!r} bin
fix             nve all nve
fix             PD all peri/dg
fix             inc all shpb/bar incident y pulse halfsine 300e6 40e-6 {contact} output inc.csv
fix             tra all shpb/bar transmitted y {contact} output tra.csv
thermo_style    custom step time f_inc[2] f_tra[2]
thermo          50
run             600
"""
    for case, contact in (("same", HERTZ), ("other", "")):
        (tmp_path / case).mkdir()
        shutil.copy(tmp_path / "first" / "half.restart", tmp_path / case)
        text = second.format(skin=0.3 * DX, contact=contact)
        if case == "same":
            run_ok(text, tmp_path / case)
        else:
            res = run(text, tmp_path / case)
            assert res.returncode > 0 and res.error
            assert "restart file holds contact hertz" in res.error, res.error
    for name in ("inc.csv", "tra.csv"):
        a = read_gauges(tmp_path / "np1" / name)
        b = read_gauges(tmp_path / "same" / name)
        assert len(a["time_s"]) == len(b["time_s"])
        scale = np.max(np.abs(a["gauge1_strain"]))
        assert np.max(np.abs(a["gauge1_strain"] - b["gauge1_strain"])) <= 1e-9 * scale, name


def test_stiffness_keyword_is_contact_penalty(tmp_path):
    """The original keyword and the named law are one contact: identical records."""
    run_ok(disc_deck(contact="stiffness 1e18", nsteps=800), tmp_path / "old")
    run_ok(disc_deck(contact="contact penalty 1e18", nsteps=800), tmp_path / "new")
    for name in ("inc.csv", "tra.csv"):
        a = read_gauges(tmp_path / "old" / name)["gauge1_strain"]
        b = read_gauges(tmp_path / "new" / name)["gauge1_strain"]
        assert np.array_equal(a, b)


BAD = {
    "unknown law": ("contact glue", "unknown contact law 'glue' (known: penalty, foundation, "
                                    "hertz, hertz/interface)"),
    "interface K zero": (f"contact hertz/interface 0 {SURFACE}",
                         "the interface stiffness K must be a finite number > 0"),
    "interface without specimen": ("contact hertz/interface 1e14 surface cylinder z 0 0 0.005 0 0.005",
                                   "contact hertz/interface needs the specimen's elastic"),
    "law missing argument": ("contact foundation", "contact foundation: 'output' is not a number; "
                                                   "usage: foundation K"),
    "law argument at the end": ("contact foundation", "contact foundation: missing argument"),
    "foundation K zero": (f"contact foundation 0 {SURFACE}", "K must be > 0"),
    "hertz without surface": ("contact hertz specimen 500e9 0.25",
                              "acts on the specimen's true surface: give 'surface cylinder"),
    "hertz without specimen": ("contact hertz surface cylinder z 0 0 0.005 0 0.005",
                               "needs the specimen's elastic constants"),
    "surface not a cylinder": ("contact hertz surface sphere z 0 0 0.005 0 0.005 specimen "
                               "500e9 0.25", "only 'cylinder DIM C1 C2 RADIUS LO HI'"),
    "surface axis": ("contact hertz surface cylinder q 0 0 0.005 0 0.005",
                     "the axis must be x, y or z, not 'q'"),
    "surface along the bar": ("contact hertz surface cylinder y 0 0 0.005 0 0.005 specimen "
                              "500e9 0.25", "its axis must be across the bar axis y"),
    "surface radius": ("contact hertz surface cylinder z 0 0 -1 0 0.005 specimen 500e9 0.25",
                       "radius must be > 0"),
    "surface extent": ("contact hertz surface cylinder z 0 0 0.005 0.005 0 specimen 500e9 0.25",
                       "hi > lo"),
    "surface missing numbers": ("contact hertz surface cylinder z 0 0",
                                "surface cylinder DIM C1 C2 RADIUS LO HI"),
    "specimen modulus": (f"contact hertz {SURFACE.replace('500e9 0.25', '-5 0.25')}",
                         "Young's modulus must be > 0 (Pa)"),
    "specimen poisson": (f"contact hertz {SURFACE.replace('500e9 0.25', '500e9 0.5')}",
                         "Poisson's ratio in (-1, 0.5)"),
    "ramp": (f"{HERTZ} ramp 0", "ramp must be > 0 (m), got 0"),
    "points": (f"{HERTZ} points 0.5", "points (surface points per particle spacing) must be "
                                      "in [1, 64]"),
    "spread": (f"{HERTZ} spread 0.1", "spread (kernel radius in particle spacings) must be"),
    "spread_length": (f"{HERTZ} spread_length -1", "spread_length must be > 0"),
    "sector": (f"{HERTZ} sector 0", "sector must be in (0, 90] degrees"),
    "flat without surface": ("flat 20", "the flats cut the surface"),
    "flat angle": (f"{HERTZ} flat 95", "the loading angle 2 alpha must be in [0, 90)"),
    "sector inside the flat": (f"{HERTZ} flat 40 sector 15",
                               "must reach beyond the flat's half angle"),
    "stiffness and contact": ("stiffness 1e18 contact penalty 1e18",
                              "give either 'stiffness K' or 'contact ...'"),
    "contact twice": ("contact penalty 0 contact penalty 0", "give either 'stiffness K' or "
                                                              "'contact ...', once"),
    "negative penalty": ("contact penalty -1", "K must be >= 0"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_contact_input_gives_clear_error(tmp_path, name):
    contact, expected = BAD[name]
    deck = disc_deck(contact=contact, transmitted_contact="", nsteps=5)
    if name == "law argument at the end":            # nothing follows the law's name
        deck = deck.replace(f"{contact} output inc.csv", contact)
    res = run(deck, tmp_path)
    assert res.returncode > 0 and res.error, res.stdout[-400:]
    assert expected in res.error, res.error


def test_write_contact_errors(tmp_path):
    res = run(SPECIMEN.format(gc="constant 1e12") + """
fix             inc all shpb/bar incident y pulse halfsine 1e8 1e-5
fix_modify      inc write_contact c.csv
""", tmp_path)
    assert res.returncode > 0 and "no run yet, no contact points" in res.error, res.error


LAYOUTS = {
    # issue 17 item 4: layouts that make no physical sense are refused
    "both bars on one side": (dict(transmitted_contact="side lo"),
                              "are both on the lo side of the specimen"),
    "face inside the specimen": (dict(contact="face -0.0045"),
                                 "lies inside the specimen (its contact points reach"),
    "face inside the surface": (dict(contact=f"{HERTZ} face -0.0045"),
                                "put the face at or beyond the pole of the surface"),
    "respa": (dict(extra="run_style respa 2 2"), "does not work with run_style respa"),
}


@pytest.mark.parametrize("name", sorted(LAYOUTS))
def test_bad_layout_gives_clear_error(tmp_path, name):
    kwargs, expected = LAYOUTS[name]
    kwargs.setdefault("transmitted_contact", "")
    res = run(disc_deck(nsteps=5, **kwargs), tmp_path)
    assert res.returncode > 0 and res.error, res.stdout[-400:]
    assert expected in res.error, res.error


def test_bars_on_two_axes_are_refused(tmp_path):
    deck = disc_deck(nsteps=5, contact="", transmitted_contact="").replace(
        "shpb/bar transmitted y", "shpb/bar transmitted x")
    res = run(deck, tmp_path)
    assert res.returncode > 0 and res.error
    assert "both bars of a test lie along one axis" in res.error, res.error
