"""The surrogate of the simulator for summary rows (surrogate.py, diagnose --surrogate):
its Gaussian process, where it asks for runs, its pulse law, and the families it keys on."""

import math

import numpy as np
import pytest

pytest.importorskip("sklearn")

from peri_shpb import diagnose as D                      # noqa: E402
from peri_shpb.diagnose import (GC_FAMILY, MeasuredTest, Simulator,  # noqa: E402
                                surrogate_coordinate, surrogate_deck_effects)
from peri_shpb.effects import BASELINE_GC, EFFECTS       # noqa: E402
from peri_shpb.surrogate import (STD_TARGET, FamilySurfaces, Point, Surface,  # noqa: E402
                                 choose_runs)


def fake_peak(rate, gc):
    """A smooth stand-in of the simulator: a PMB disc's peak ~ G_c^0.39, weakly rate-hardened."""
    return 12.0 * gc ** 0.39 * (rate / 30.0) ** 0.1


def test_the_surface_interpolates_a_smooth_function_within_its_scatter():
    rng = np.random.default_rng(3)
    surface = Surface()
    for _ in range(30):
        rate, gc = math.exp(rng.uniform(2.5, 4.0)), math.exp(rng.uniform(4.0, 9.0))
        noisy = math.log(fake_peak(rate, gc)) + rng.normal(0.0, 0.0144)
        surface.add(Point(math.log(rate), math.log(gc), noisy))
    rates, gcs = np.exp(rng.uniform(2.6, 3.9, 50)), np.exp(rng.uniform(4.2, 8.8, 50))
    mean, std = surface.predict(np.log(rates), np.log(gcs))
    error = mean - np.log(fake_peak(rates, gcs))
    # 30 points with 1.44% scatter: the surface itself is known to well under that scatter
    assert np.sqrt(np.mean(error ** 2)) < 0.01
    assert np.all(std < STD_TARGET)
    # and it says where it does not know: far outside the points
    _, far = surface.predict([math.log(500.0)], [math.log(1e6)])
    assert far[0] > 2 * STD_TARGET


def test_points_at_one_z_do_not_claim_to_know_the_slope_along_z():
    """Runs of one effect value at many rates say nothing of how the peak moves with the
    value: a read at a value 10% away must stay uncertain (and so get its runs)."""
    surface = Surface()
    for rate in (13.48, 17.91, 24.47, 29.96, 35.17, 45.17, 53.61):
        surface.add(Point(math.log(rate), math.log(1810.0),
                          math.log(fake_peak(rate, 43.8) * 1.8)))
    _, here = surface.predict([math.log(30.0)], [math.log(1810.0)])
    _, away = surface.predict([math.log(30.0)], [math.log(1637.0)])
    assert here[0] < STD_TARGET < away[0]


def test_points_that_are_not_finite_are_not_points():
    surface = Surface()
    surface.add(Point(math.nan, 1.0, 1.0))
    surface.add(Point(1.0, 1.0, math.inf))
    assert len(surface) == 0
    mean, std = surface.predict([1.0], [1.0])
    assert math.isnan(mean[0]) and math.isinf(std[0])


def test_runs_go_where_the_surface_is_uncertain_and_side_by_side_to_different_rows():
    surface = Surface()
    for lr in (2.6, 2.7):
        surface.add(Point(lr, 5.0, math.log(fake_peak(math.exp(lr), math.exp(5.0)))))
    queries = [(2.65, 5.0), (3.9, 5.0), (3.95, 5.0), (2.6, 9.0)]
    chosen = choose_runs(surface, queries, batch=2)
    # the known corner is not run; two uncertain queries are, not the same one twice
    assert 0 not in chosen and len(chosen) == 2 and len(set(chosen)) == 2
    # the two far-apart unknowns (high rate; high G_c) before the high rate's twin
    assert set(chosen) == {1, 3} or set(chosen) == {2, 3}
    # a query already under way counts as done
    assert 3 not in choose_runs(surface, queries, batch=1, pending=[queries[3]])
    # nothing uncertain: nothing to run
    assert choose_runs(surface, [queries[0]], batch=2) == []


def test_the_pulse_law_starts_in_proportion_to_the_rate_and_learns_the_family():
    surfaces = FamilySurfaces(lambda rate: 5e6 * rate)
    assert surfaces.pulse("gc", 30.0, 4.0) == pytest.approx(150e6)   # the first guess
    surfaces.add("gc", 4.0, 200e6, 25.0, 60.0)
    # one run: its pulse per unit rate, for any rate, in its family and (pooled) any other
    assert surfaces.pulse("gc", 50.0, 4.0) == pytest.approx(400e6, rel=1e-3)
    assert surfaces.pulse("specimen_modulus", 50.0, 6.0) == pytest.approx(400e6, rel=1e-3)
    # a stiffer family needs more pulse per unit rate: its own runs say so
    for rate in (20.0, 30.0, 40.0):
        surfaces.add("specimen_modulus", 7.0, 3 * 8e6 * rate, rate, 90.0)
    assert surfaces.pulse("specimen_modulus", 35.0, 7.0) == pytest.approx(3 * 8e6 * 35.0,
                                                                         rel=0.02)


def test_the_first_run_of_a_family_is_the_middle_row_alone():
    surfaces = FamilySurfaces(lambda rate: 5e6 * rate)
    queries = [(math.log(r), 4.0) for r in (13.48, 53.61, 30.45)]
    assert surfaces.claim("gc", queries, 2) == [2]
    assert surfaces.claim("gc", queries, 2) == []        # the others wait for it
    surfaces.release("gc", queries[2])
    surfaces.add("gc", 4.0, 150e6, 30.45, 50.0)
    assert sorted(surfaces.claim("gc", queries, 2)) == [0, 1]


def test_the_gc_laws_and_the_baseline_are_one_family_at_their_gc():
    assert surrogate_coordinate({}, 30.0) == (GC_FAMILY, pytest.approx(math.log(BASELINE_GC)))
    family, z = surrogate_coordinate({"rate_gc_linear": 50.0}, 30.0)
    assert family == GC_FAMILY and math.exp(z) == pytest.approx(50.0 * 30.0 + BASELINE_GC)
    family, z = surrogate_coordinate({"rate_gc_power": 2.0}, 20.0)
    assert family == GC_FAMILY and math.exp(z) == pytest.approx(BASELINE_GC * 5.0)
    family, z = surrogate_coordinate({"specimen_modulus": 400.0}, 30.0)
    assert family == "specimen_modulus" and z == pytest.approx(math.log(400.0))
    with pytest.raises(Exception, match="both set G_c"):
        surrogate_coordinate({"rate_gc_linear": 50.0, "rate_gc_power": 2.0}, 30.0)


def test_held_effects_make_families_of_their_own_and_the_last_effect_is_the_coordinate():
    # a second cause searched beside the first: the first is held at one value
    family, z = surrogate_coordinate({"specimen_modulus": 400.0, "bar_dispersion": 19.0}, 30.0)
    assert family == "bar_dispersion@specimen_modulus=400" and z == pytest.approx(math.log(19.0))
    other, _ = surrogate_coordinate({"specimen_modulus": 420.0, "bar_dispersion": 19.0}, 30.0)
    assert other != family
    family, z = surrogate_coordinate({"bar_dispersion": 19.0, "rate_gc_linear": 50.0}, 30.0)
    assert family == f"{GC_FAMILY}@bar_dispersion=19"
    assert math.exp(z) == pytest.approx(50.0 * 30.0 + BASELINE_GC)
    # its runs plant the held effect beside the G_c the coordinate stands for
    planted = surrogate_deck_effects(family, z, 30.0, {"bar_dispersion": 19.0,
                                                       "rate_gc_linear": 50.0})
    assert planted == {"bar_dispersion": 19.0, "rate_gc_linear": pytest.approx(50.0)}
    family, _ = surrogate_coordinate({"rate_gc_linear": 50.0, "bar_dispersion": 19.0}, 30.0)
    assert family == "bar_dispersion@rate_gc_linear=50"
    assert surrogate_deck_effects(family, math.log(19.0), 30.0, {
        "rate_gc_linear": 50.0, "bar_dispersion": 19.0}) == {"rate_gc_linear": 50.0,
                                                               "bar_dispersion": 19.0}


def test_a_gc_family_run_plants_the_linear_law_through_its_gc_at_the_row_rate():
    # what the deck evaluates: gc_a * rate + 43.80 = exp(z)
    for effects, rate in (({"rate_gc_power": 1.3}, 45.17), ({"rate_gc_linear": 80.0}, 13.48)):
        family, z = surrogate_coordinate(effects, rate)
        planted = surrogate_deck_effects(family, z, rate, effects)
        assert set(planted) == {"rate_gc_linear"}
        assert EFFECTS["rate_gc_linear"].gc_at_rate(planted["rate_gc_linear"], rate) == \
            pytest.approx(math.exp(z))
    assert surrogate_deck_effects(GC_FAMILY, math.log(BASELINE_GC), 30.0, {}) == {}
    assert surrogate_deck_effects("bar_dispersion", math.log(19.0), 30.0,
                                  {"bar_dispersion": 19.0}) == {"bar_dispersion": 19.0}


def row(rate):
    one = np.array([300.0])
    return MeasuredTest(f"row_{rate:g}", "summary", rate, one, one * 0.05, one * 0.05)


class FakeRuns:
    """surrogate_run without LAMMPS: a run reaches the rate its pulse gives (0.2 MPa of pulse
    per 1/s, 30% more than the first guess thinks) and the fake peak at its G_c."""

    def __init__(self, sim):
        self.sim, self.count = sim, 0

    def __call__(self, test, effects, family, z):
        amplitude = self.sim.surfaces.pulse(family, test.rate, z)
        rate = amplitude / 6.5e6
        gc = math.exp(z) if family == GC_FAMILY else BASELINE_GC
        self.sim.surfaces.add(family, z, amplitude, rate, fake_peak(rate, gc))
        self.count += 1
        return True


def test_an_evaluation_reads_every_row_off_the_surface_with_few_runs(tmp_path):
    sim = Simulator(tmp_path, "quick", 1, 2, True, surrogate=True)
    fake = FakeRuns(sim)
    sim.surrogate_run = fake
    rows = [row(r) for r in (13.48, 17.91, 24.47, 29.96, 30.45, 35.17, 45.17, 53.61)]
    try:
        for a in (60.0, 90.0, 75.0, 70.0):
            got = sim.evaluate(rows, {"rate_gc_linear": a})
            expected = [fake_peak(t.rate, a * t.rate + BASELINE_GC) for t in rows]
            assert np.array([g[0] for g in got]) == pytest.approx(expected, rel=0.03)
        runs_for_linear = fake.count
        # fewer runs than the rows of the four evaluations, and the power law's first
        # evaluation inside the same G_c range costs little more
        assert runs_for_linear < 4 * len(rows)
        sim.evaluate(rows, {"rate_gc_power": 3.0})
        assert fake.count - runs_for_linear <= len(rows)
        assert max(sim.surrogate_std) <= STD_TARGET
    finally:
        sim.pool.shutdown()


def test_thorough_and_surrogate_exclude_each_other(tmp_path):
    with pytest.raises(D.PeriShpbError, match="exclude each other"):
        Simulator(tmp_path, "quick", 1, 1, True, thorough=True, surrogate=True)


def test_a_row_whose_run_adds_nothing_is_read_as_it_is_not_run_again(tmp_path):
    """A cracked gauge reads an absurd rate: that run is no point, and the same run again
    would give the same; the row is read off the surface as it stands."""
    sim = Simulator(tmp_path, "quick", 1, 2, True, surrogate=True)
    fake = FakeRuns(sim)
    tried = []

    def run(test, effects, family, z):
        tried.append(test.rate)
        if test.rate > 50.0:
            fake.count += 1
            return False
        return fake(test, effects, family, z)

    sim.surrogate_run = run
    rows = [row(r) for r in (13.48, 24.47, 35.17, 53.61)]
    try:
        got = sim.evaluate(rows, {})
        assert tried.count(53.61) == 1
        assert all(math.isfinite(g[0]) for g in got)
        # the three rows it could run are read within the target
        _, std = sim.surfaces.predict(GC_FAMILY, [(math.log(t.rate), math.log(BASELINE_GC))
                                                  for t in rows[:3]])
        assert np.all(std <= STD_TARGET)
    finally:
        sim.pool.shutdown()


def test_surrogate_without_scikit_learn_says_how_to_install_it(tmp_path, monkeypatch):
    import importlib.util

    from peri_shpb.errors import PeriShpbError
    find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "sklearn" else find_spec(name, *a))
    with pytest.raises(PeriShpbError, match="--surrogate needs scikit-learn: apt-get install "
                                            "python3-sklearn"):
        Simulator(tmp_path, "quick", 1, 1, True, surrogate=True)
