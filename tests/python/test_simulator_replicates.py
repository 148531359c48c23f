"""The replicate bench's arithmetic (bench/bench_simulator_replicates.py) on made-up
replicates whose scatter is known, its lattice origins, and simulate's lattice origin
check (the variables it hands the deck, and the refusals)."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from peri_shpb.errors import PeriShpbError
from peri_shpb.simulate import lattice_variables

PATH = Path(__file__).resolve().parents[2] / "bench" / "bench_simulator_replicates.py"
spec = importlib.util.spec_from_file_location("bench_simulator_replicates", PATH)
replicates = importlib.util.module_from_spec(spec)
spec.loader.exec_module(replicates)

FEATURES = 20
SIGMA = np.full(FEATURES, 2.0)
FLOOR = np.full(FEATURES, 1.0)


def test_independent_scatter_is_spread_over_every_direction():
    # sd 0.5 in every feature, independent: sd/floor 0.5, the misfit it adds
    # 20 * 0.25^2 = 1.25, and no direction holds much more than 1/20 of it
    rng = np.random.default_rng(1)
    x = 10.0 + rng.normal(0.0, 0.5, (4000, FEATURES))
    s = replicates.replicate_scatter(x, SIGMA, FLOOR)
    assert s["features"] == FEATURES
    assert np.allclose(s["sd_over_floor"], 0.5, rtol=0.05)
    assert s["misfit_added"] == pytest.approx(FEATURES * 0.25 ** 2, rel=0.05)
    assert s["first_direction_share"] < 2.0 / FEATURES
    assert s["directions"] > 0.9 * FEATURES


def test_scatter_shared_by_every_feature_is_one_direction():
    # one draw moves every feature of a run together (one failure, earlier or later)
    rng = np.random.default_rng(2)
    shared = rng.normal(0.0, 0.5, (200, 1))
    x = 10.0 + shared * np.ones(FEATURES) + rng.normal(0.0, 0.01, (200, FEATURES))
    s = replicates.replicate_scatter(x, SIGMA, FLOOR)
    assert s["first_direction_share"] > 0.99
    assert s["directions"] < 1.05
    assert s["misfit_added"] == pytest.approx(FEATURES * 0.25 ** 2, rel=0.2)


def test_a_feature_some_replicate_lacks_is_left_out():
    rng = np.random.default_rng(3)
    x = rng.normal(0.0, 1.0, (8, FEATURES))
    x[3, 5] = np.nan
    s = replicates.replicate_scatter(x, SIGMA, FLOOR)
    assert s["features"] == FEATURES - 1
    assert np.isnan(s["sd"][5]) and np.isfinite(s["sd"][4])


def test_too_few_replicates_or_mismatched_sigma_are_refused():
    with pytest.raises(ValueError, match="replicate >= 3"):
        replicates.replicate_scatter(np.zeros((2, FEATURES)), SIGMA, FLOOR)
    with pytest.raises(ValueError, match="one sigma"):
        replicates.replicate_scatter(np.zeros((5, FEATURES)), SIGMA[:-1], FLOOR)
    with pytest.raises(ValueError, match="at least 3"):
        replicates.lattice_origins(2, 0)


def test_origins_start_at_the_decks_own_and_fill_the_cell():
    origins = replicates.lattice_origins(12, 0)
    assert origins[0] == (0.0, 0.0)
    assert len(set(origins)) == 12
    xy = np.array(origins[1:])
    assert np.all((xy >= 0.0) & (xy < 1.0))
    # every quarter of the cell gets a point: spread, not clustered
    quarters = {(int(x >= 0.5), int(y >= 0.5)) for x, y in xy}
    assert len(quarters) == 4
    assert replicates.lattice_origins(12, 0) == origins     # from the seed


def test_lattice_variables_reach_the_deck_only_when_moved():
    assert lattice_variables((0.0, 0.0)) == {}
    assert lattice_variables((0.25, 0.0)) == {"lattice_ox": 0.25}
    assert lattice_variables((0.5, 0.75)) == {"lattice_ox": 0.5, "lattice_oy": 0.75}


@pytest.mark.parametrize("origin, message", [((1.0, 0.0), "0 <= o < 1"),
                                             ((0.0, -0.1), "y = -0.1"),
                                             ((float("nan"), 0.0), "in spacings"),
                                             ((0.5,), "two numbers"),
                                             (("a", 0.0), "two numbers")])
def test_a_bad_lattice_origin_is_refused(origin, message):
    with pytest.raises(PeriShpbError, match=message):
        lattice_variables(origin)


def test_simulate_measured_hands_the_origin_to_the_deck(make_test_dir, tmp_path, monkeypatch):
    from peri_shpb import simulate

    seen = {}

    class Stop(Exception):
        pass

    def run_deck(deck, workdir, variables, **kwargs):
        seen.update(variables)
        raise Stop

    monkeypatch.setattr(simulate, "run_deck", run_deck)
    directory, _ = make_test_dir()
    with pytest.raises(Stop):
        simulate.simulate_measured(directory, tmp_path / "sim", resolution="quick",
                                   lattice_origin=(0.125, 0.5))
    assert seen["lattice_ox"] == 0.125 and seen["lattice_oy"] == 0.5
    seen.clear()
    with pytest.raises(Stop):
        simulate.simulate_measured(directory, tmp_path / "sim0", resolution="quick")
    assert "dx" in seen and "lattice_ox" not in seen and "lattice_oy" not in seen


@pytest.mark.parametrize("args, message", [(["--effect", "stiffness=2"], "NAME one of"),
                                           (["--replicates", "2"], "at least 3")])
def test_the_bench_refuses_bad_options_before_any_run(tmp_path, args, message):
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, str(PATH), str(tmp_path / "no-test"), "--out",
                           str(tmp_path / "runs"), *args], capture_output=True, text=True)
    assert proc.returncode == 2 and message in proc.stderr, proc.stderr
    assert not (tmp_path / "runs").exists()
