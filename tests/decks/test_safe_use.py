"""No silent wrong answers from peri/pmb/rate (issue 17, items 2, 3 and 5): a rate variable
that turns NaN or infinite, a time step beyond the stability limit, a non-finite force, a
bond family deleted between runs and a new horizon after the first run are each refused or
warned about with a message that says what to do, on 1 and 2 ranks."""

import math
import re

import pytest

from lmprun import run, run_ok

DX = 1e-4
C0 = math.sqrt(500e9 / 4750.0)
# the stable time step of the bonds of a simple cubic lattice at m = 3 (Silling & Askari
# 2005): 0.8636 dx / c0 (tests/unit/test_peri_bond_table.cpp, StableTimeStep)
LIMIT = 0.8636 * DX / C0

BLOCK = """
units           si
boundary        s s s
atom_style      peri
atom_modify     map array
lattice         sc {dx}
region          box block 0 10 0 8 0 8
create_box      1 box
create_atoms    1 box
set             group all density 4750
set             group all volume {vol!r}
pair_style      peri/pmb/rate {rate}
pair_coeff      * * youngs 500e9 horizon {delta!r} gc linear 27.13 43.80
neighbor        3e-5 bin
fix             PD all peri/dg
fix             1 all nve
velocity        all set 0.0 0.0 0.0
variable        vx atom 2.0*(x-5*{dx})/(10*{dx})
velocity        all set v_vx NULL NULL units box
timestep        {dt!r}
thermo          10
"""


def block(rate="rate constant 10", dt=0.2 * DX / C0, delta=3.0001 * DX):
    return BLOCK.format(dx=DX, vol=DX**3, rate=rate, delta=delta, dt=dt)


def failure(deck, tmp_path, np=1):
    result = run(deck, tmp_path, np=np)
    assert result.returncode != 0 or result.error, "the run should have stopped"
    return result.error or result.stdout


@pytest.mark.parametrize("np", [1, 2])
def test_the_stable_time_step_is_logged_and_a_larger_one_warned_about(tmp_path, np):
    ok = run_ok(block() + "run 20\n", tmp_path / "ok", np=np)
    line = re.search(r"stable time step of the bonds (\S+) \(Silling-Askari\); timestep (\S+) "
                     r"is (\S+) of it", ok.log)
    assert line, "the set-up logs the stable time step"
    assert float(line.group(1)) == pytest.approx(LIMIT, rel=2e-3)
    assert float(line.group(3)) == pytest.approx(0.2 / 0.8636, rel=2e-3)
    assert "exceeds the stable time step" not in ok.log + ok.stdout
    # three times the limit: warned at set-up, before the first step
    big = run(block(dt=3 * LIMIT) + "run 5\n", tmp_path / "big", np=np)
    warning = [l for l in (big.log + big.stdout).splitlines() if "WARNING" in l]
    assert any("exceeds the stable time step of the bonds" in l and "(3 times)" in l
               for l in warning), warning


def test_a_non_finite_force_stops_the_run(tmp_path):
    # an atom thrown out at 1e300 m/s is 1e291 m away after one step: finite coordinates,
    # but r^2 overflows and its bonds' forces are infinite. (Neighbor lists are not rebuilt
    # at step 1 here, so that LAMMPS's own box checks do not stop the run first.)
    deck = block() + """
neigh_modify    every 100 delay 0 check no
group           one id 1
velocity        one set 1e300 0 0 units box
run             5
"""
    message = failure(deck, tmp_path)
    assert "the force on atom" in message and "is not finite at step 1" in message
    assert "check the timestep" in message


def test_a_micro_modulus_that_overflows_is_refused(tmp_path):
    deck = block().replace("youngs 500e9", "youngs 1e305") + "run 1\n"
    assert "the micro-modulus c = inf is not a finite number" in failure(deck, tmp_path)


@pytest.mark.parametrize("value", ["1e308*10", "1e308*10-1e308*10"])
def test_a_rate_variable_that_is_not_finite_stops_the_run(tmp_path, value):
    deck = block(rate="rate v_r") + f"""
variable        r equal "ternary(step>=3, {value}, 5)"
run             10
"""
    message = failure(deck, tmp_path)
    assert re.search(r"rate v_r is -?(inf|nan) at step 3; the rate must be a finite number",
                     message, re.I), message


def test_a_law_that_overflows_at_the_rate_stops_the_run(tmp_path):
    # the power law at 1e200 1/s: 500 (1 + (1e200)^2) overflows
    deck = block(rate="rate v_r").replace("gc linear 27.13 43.80", "gc power 500 1 2") + """
variable        r equal "ternary(step>=2, 1e200, 5)"
run             5
"""
    message = failure(deck, tmp_path)
    assert "G_c of types 1 1 is inf at the rate 1e+200" in message
    assert "the law must give a positive, finite G_c" in message


@pytest.mark.parametrize("np", [1, 2])
def test_unfix_of_the_family_between_runs_is_refused(tmp_path, np):
    deck = block() + "run 20\nunfix PD\nrun 20\n"
    message = failure(deck, tmp_path, np=np)
    assert "the bond family of the earlier runs is gone" in message
    assert "every broken bond healed" in message


def test_the_automatic_family_cannot_be_replaced_either(tmp_path):
    deck = block().replace("fix             PD all peri/dg\n", "") + (
        "run 10\nunfix PERI_DG\nrun 10\n")
    assert "the bond family of the earlier runs is gone" in failure(deck, tmp_path)


def test_a_new_horizon_after_the_first_run_is_refused(tmp_path):
    deck = block() + """
run             10
pair_coeff      * * youngs 500e9 horizon 4.0001e-4 gc linear 27.13 43.80
run             10
"""
    message = failure(deck, tmp_path)
    assert "the bond family was built with 0.00030001" in message
    assert "is now 0.00040001" in message


def test_new_coefficients_with_the_same_horizon_continue(tmp_path):
    # a new modulus or law at the same horizon is a legitimate change between runs
    deck = block() + """
run             10
pair_coeff      * * youngs 400e9 horizon 3.0001e-4 gc constant 500
run             10
"""
    result = run_ok(deck, tmp_path)
    assert result.thermo(1)["Step"][-1] == 20


def test_a_new_horizon_after_a_restart_is_refused(tmp_path):
    run_ok(block() + "run 10\nwrite_restart block.restart\n", tmp_path)
    again = """
read_restart    block.restart
pair_coeff      * * youngs 500e9 horizon 4.0001e-4 gc linear 27.13 43.80
neighbor        3e-5 bin
fix             PD all peri/dg
fix             1 all nve
run             10
"""
    result = run(again, tmp_path, name="in.again")
    assert "the bond family was built with 0.00030001" in (result.error or result.stdout)
    same = again.replace("4.0001e-4", "3.0001e-4")
    assert run_ok(same, tmp_path, name="in.same").thermo()["Step"][-1] == 20


def test_a_restart_without_the_family_fix_is_refused(tmp_path):
    run_ok(block() + "run 10\nwrite_restart block.restart\n", tmp_path)
    again = """
read_restart    block.restart
neighbor        3e-5 bin
fix             1 all nve
run             10
"""
    message = run(again, tmp_path, name="in.again").error
    assert "the restart file holds the bond family of fix PD" in message
    assert "Define 'fix PD all peri/dg ...'" in message


# --------------------------------------------------------------- runs split in two (item 6)

PULLED = BLOCK.replace("variable        vx atom 2.0*", "variable        vx atom 60.0*") + """
thermo_style    custom step pe ke f_PD[1]
thermo_modify   format float %.17g
thermo          50
"""


def all_thermo(result):
    from lmprun import parse_thermo

    rows = {}
    for table in parse_thermo(result.log):
        for k, step in enumerate(table["Step"]):
            rows.setdefault(int(step), []).append(
                (table["PotEng"][k], table["KinEng"][k], table["f_PD[1]"][k]))
    return rows


@pytest.mark.parametrize("rate,np", [("rate constant 10", 1), ("rate constant 10", 2),
                                     ("rate local 2e-8", 1), ("rate local 2e-8", 2)])
def test_a_run_split_into_many_continues_as_one_run(tmp_path, rate, np):
    deck = PULLED.format(dx=DX, vol=DX**3, rate=rate, delta=3.0001 * DX, dt=2e-9)
    if "local" in rate:
        # the local stretch rates here are ~1e4 1/s: a law that still lets bonds break
        deck = deck.replace("gc linear 27.13 43.80", "gc linear 0.005 43.80")
    one = all_thermo(run_ok(deck + "run 300\n", tmp_path / "one", np=np))
    many = all_thermo(run_ok(deck + "run 10\n" * 30, tmp_path / "many", np=np))
    broken = one[0][0][2] - one[300][0][2]
    assert broken > 5000, "the block must fracture across the run boundaries"
    for step in range(0, 301, 50):
        pe, ke, intact = one[step][0]
        # every printing of the step (a boundary step is printed by both runs) agrees
        for pe2, ke2, intact2 in many[step]:
            assert intact2 == intact, step
            assert pe2 == pytest.approx(pe, rel=1e-9), step
            assert ke2 == pytest.approx(ke, rel=1e-9), step


def test_a_restart_in_the_middle_of_fracture_continues_as_one_run(tmp_path):
    deck = PULLED.format(dx=DX, vol=DX**3, rate="rate constant 10", delta=3.0001 * DX, dt=2e-9)
    one = all_thermo(run_ok(deck.replace("thermo          50", "thermo          1") +
                            "run 300\n", tmp_path / "one"))
    # restart at a step where bonds break: their forces belong to that step
    cut = next(k for k in range(120, 300) if one[k][0][2] < one[k - 1][0][2])
    run_ok(deck + f"run {cut}\nwrite_restart mid.restart\n", tmp_path / "split")
    again = f"""
read_restart    mid.restart
neighbor        3e-5 bin
fix             PD all peri/dg
fix             1 all nve
thermo_style    custom step pe ke f_PD[1]
thermo_modify   format float %.17g
thermo          1
run             {300 - cut}
"""
    second = all_thermo(run_ok(again, tmp_path / "split", name="in.again"))
    assert one[cut][0][2] > one[300][0][2] + 1000, "bonds break after the restart"
    for step in range(cut, 301, 10):
        pe, ke, intact = one[step][0]
        pe2, ke2, intact2 = second[step][0]
        assert intact2 == intact, step
        assert pe2 == pytest.approx(pe, rel=1e-9), step
        assert ke2 == pytest.approx(ke, rel=1e-9), step


# ------------------------------------------------------------ deleting atoms (item 1)

DELETED = """
units           si
boundary        s s s
atom_style      peri
atom_modify     map array
lattice         sc 1e-4
region          box block -2 22 -2 22 -2 12
create_box      1 box
region          body block 0 20 0 20 0 10
region          cut block INF INF 1.75e-3 INF INF INF units box
region          below block INF INF INF 1.75e-3 INF INF units box
region          kept intersect 2 body below
create_atoms    1 region {region}
set             group all density 4750
set             group all volume 1e-12
pair_style      peri/pmb/rate rate constant 10
pair_coeff      * * youngs 500e9 horizon 3.0001e-4 gc linear 27.13 43.80
neighbor        3e-5 bin
fix             PD all peri/dg
fix             1 all nve
timestep        2e-9
thermo_style    custom step pe ke f_PD[1] atoms
thermo_modify   format float %.17g
thermo          10
"""


@pytest.mark.parametrize("np", [1, 2])
def test_deleting_atoms_after_the_first_run_leaves_the_rest_of_the_body_intact(tmp_path, np):
    deck = DELETED.format(region="body") + "run 10\ndelete_atoms region cut compress no\nrun 100\n"
    after = run_ok(deck, tmp_path / "cut", np=np).thermo(1)
    # the body that was never cut: the same atoms, created as they are
    fresh = run_ok(DELETED.format(region="kept") + "run 0\n", tmp_path / "fresh").thermo()
    assert after["Atoms"][0] == fresh["Atoms"][0] < 4851
    # every bond between the remaining atoms is intact, at rest: no force, no energy
    assert all(after["f_PD[1]"] == fresh["f_PD[1]"][0])
    assert max(abs(after["PotEng"])) < 1e-12 and max(abs(after["KinEng"])) < 1e-12


@pytest.mark.parametrize("np", [1, 2])
def test_renumbered_atom_ids_are_refused(tmp_path, np):
    deck = DELETED.format(region="body") + "run 10\ndelete_atoms region cut compress yes\nrun 10\n"
    result = run(deck, tmp_path, np=np)
    assert result.returncode != 0
    assert "atom IDs changed after the bond family was built" in (
        (result.error or "") + result.stdout + result.log)


@pytest.mark.parametrize("np", [1, 2])
def test_atoms_lost_through_a_fixed_boundary_break_their_bonds(tmp_path, np):
    # the slab beyond the cut leaves the fixed box within one step (20 spacings per step) and
    # is lost; the bonds to it break, the rest of the block stays at rest
    deck = DELETED.format(region="body").replace("boundary        s s s", "boundary        f f f") \
        + """thermo_modify   lost ignore
run             10
group           slab region cut
velocity        slab set 0 1e6 0 units box
run             20
"""
    after = run_ok(deck, tmp_path / "lost", np=np).thermo(1)
    fresh = run_ok(DELETED.format(region="kept").replace(
        "boundary        s s s", "boundary        f f f") + "run 0\n", tmp_path / "fresh").thermo()
    assert after["Atoms"][-1] == fresh["Atoms"][0] < after["Atoms"][0]
    assert after["f_PD[1]"][-1] == fresh["f_PD[1]"][0]
    assert abs(after["PotEng"][-1]) < 1e-12 and abs(after["KinEng"][-1]) < 1e-12


def test_atoms_moved_between_runs_get_their_forces_evaluated_anew(tmp_path):
    # displace_atoms between two runs at the same step: the set-up must not repeat the last
    # step (its positions are gone); forces and breaks as if the atoms had started there
    dump = ("dump d all custom 1 f.dump id fx fy fz\ndump_modify d format float %.17g sort id\n")
    head = block().replace("fix             1 all nve\n", "fix             1 all nve\n") + \
        "thermo_style    custom step pe f_PD[1]\nthermo_modify   format float %.17g\n"
    displace = "displace_atoms all random 3e-7 3e-7 3e-7 4871 units box\n"
    moved = head + "run 0\n" + displace + dump + "run 0\n"
    # the reference: the same, the second run at another step number (it cannot repeat)
    fresh = head + "run 0\n" + displace + "reset_timestep 5\n" + dump + "run 0\n"
    a = run_ok(moved, tmp_path / "moved")
    b = run_ok(fresh, tmp_path / "fresh")
    from lmprun import read_dump

    (_, fa), = read_dump(tmp_path / "moved" / "f.dump")
    (_, fb), = read_dump(tmp_path / "fresh" / "f.dump")
    scale = max(abs(fb["fx"]).max(), abs(fb["fy"]).max())
    assert scale > 0
    for c in ("fx", "fy", "fz"):
        assert abs(fa[c] - fb[c]).max() <= 1e-9 * scale
    intact_moved, intact_fresh = a.thermo(1)["f_PD[1]"][-1], b.thermo(1)["f_PD[1]"][-1]
    assert intact_moved == intact_fresh < a.thermo(0)["f_PD[1]"][0]
