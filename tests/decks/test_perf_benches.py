"""Quick forms of the speed benchmarks in bench/ (issue 13): each runs as doc/performance.rst
gives it, on a small case, and its printed figures are checked for what they must say
whatever the machine (agreement of the loops, counts, determinism); the timings themselves
are not tested."""

import json
import math
import os
import re
import subprocess
import sys

import pytest

from lmprun import ENV, ROOT

BUILD = os.environ.get("PERI_SHPB_BUILD", str(ROOT / "build"))


def bench(script, *args, timeout=900):
    proc = subprocess.run([sys.executable, str(ROOT / "bench" / script), *args], env=ENV,
                          capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return proc.stdout


def test_bond_kernel_agrees_with_the_plain_loop():
    exe = os.path.join(BUILD, "bench_bond_kernel")
    if not os.path.exists(exe):
        pytest.skip("bench_bond_kernel is not built")
    out = subprocess.run([exe, "16", "14", "12", "3"], capture_output=True, text=True,
                         timeout=300, check=True).stdout
    particles, bonds = map(int, re.search(r"(\d+) particles, (\d+) bonds", out).groups())
    # each bond once: a simple cubic family of delta = 3 dx has 122 partners, 61 bonds a particle
    assert particles == 16 * 14 * 12 and 20 * particles < bonds < 61 * particles
    assert float(re.search(r"([0-9.]+) bytes per bond", out).group(1)) <= 12.0
    assert float(re.search(r"max force difference / max force: (\S+)", out).group(1)) < 1e-10
    for label in ("plain scalar loop", "vectorised loop"):
        assert float(re.search(label + r":\s+([0-9.]+) ns", out).group(1)) > 0.0


def test_block_quick_form():
    out = bench("bench_block.py", "--n", "14", "12", "10", "--steps", "5", "--repeat", "1")
    assert re.search(r"(\d+) particles, (\d+) bonds, 5 steps", out)
    ns = [float(v) for v in re.findall(r"([0-9.]+) ns per bond per step", out)]
    assert len(ns) >= 2 and all(v > 0 for v in ns)
    assert "speed-up on 2 ranks" in out


def test_build_against_itself_is_identical():
    # the same build twice: every mode must agree to the last bit, and break the same bonds
    out = bench("compare_builds.py", "--baseline", BUILD)
    rows = [l for l in out.splitlines() if "broken" in l]
    assert len(rows) == 5
    for row in rows:
        diffs = [float(v) for v in re.findall(r" (\d\.\de[-+]\d+)", row)]
        assert len(diffs) == 9 and max(diffs) == 0.0, row
        a, b = re.search(r"broken (\d+) / (\d+)", row).groups()
        assert a == b and int(a) > 0, row


def test_resolution_quick_form():
    out = bench("bench_resolution.py", "--resolution", "quick", "--steps", "100",
                "--ranks", "1")
    row = re.search(r"quick \((\d+) particles, (\d+) bonds\)\s+this -np 1:\s+([0-9.]+) ms per "
                    r"step", out)
    # quick is dx = 0.4 mm; the benchmark's own model: horizon 3 dx (320 457 bonds)
    assert row and int(row.group(1)) == 6357 and int(row.group(2)) == 320457
    assert float(row.group(3)) > 0.0


def test_scatter_quick_form():
    out = bench("bench_scatter.py", "--resolution", "quick", "--ranks", "1", "2",
                "--gc-step", "0")
    peaks = [float(v) for v in re.findall(r"peak transmitted strain (\S+)", out)]
    assert len(peaks) == 2 and all(1e-5 < p < 1e-2 for p in peaks)
    # the transmitted peak does not depend on the rank count: identical to the 7 digits printed.
    # (It was 1.5e-4, later 1.8e-3, apart on 1 and 2 ranks with the Hertz contact: the surface
    # points came from a spacing whose last bits depend on the rank count, and a plain ceil
    # turned 50 rows of points into 51 on two ranks; DiscSurface now counts whole pieces.)
    assert peaks[1] == pytest.approx(peaks[0], rel=1e-6)


def test_fail_drop_quick_form(tmp_path):
    """bench_fail_drop.py on a one-evaluation diagnosis directory (a summary row's baseline at
    dx = 0.5 mm, as diagnose lays it out): the pair of runs, their differences and the wall
    times are printed; the 0.2 run repeats the stored one exactly (the runs are
    deterministic), so the comparison is of the stopping rule alone."""
    sys.path.insert(0, str(ROOT / "python"))
    from peri_shpb.errors import PeriShpbError
    from peri_shpb.simulate import simulate

    where = tmp_path / "diag" / "runs" / "5e-4" / "summary_1" / "baseline"
    try:
        simulate(30.0, where, resolution="5e-4", material="ZrB2-SiC-static", amplitude=300e6,
                 max_runs=1, quiet=True)
    except PeriShpbError:
        pass                       # not within the rate tolerance: the run stands all the same
    stored = json.loads((where / "summary.json").read_text())["peak_stress_MPa"]
    out = bench("bench_fail_drop.py", str(tmp_path / "diag"), "--most", "1", "--out",
                str(tmp_path / "runs"))
    row = re.search(r"summary_1/baseline\s+([0-9.]+)\s+([0-9.]+)\s+([-+0-9.]+)%", out)
    assert row, out
    assert float(row.group(1)) == pytest.approx(stored, abs=0.006)   # printed to 0.01 MPa
    assert "largest difference: peak" in out and "x faster" in out


def test_boundary_quick_form(tmp_path):
    """bench_boundary.py at dx = 1 mm (a horizon of 3 spacings), 40 us after failure: both
    boxes run, the fixed one loses particles and stays smaller, and the peak is the same to
    the printed digit (nothing is lost before failure). This case crashed in the bond table's
    builder before its fix (a read after free once particles had been lost)."""
    out = bench("bench_boundary.py", "--dx", "1e-3", "--var", "horizon", "0", "--tpost",
                "40e-6", "--out", str(tmp_path))
    rows = {m.group(1): (float(m.group(2)), int(m.group(3)))
            for m in re.finditer(r"^\s+(shrink-wrapped|fixed, padded) \S+ \S+ \S+\s+[0-9.]+\s+"
                                 r"([0-9.]+)\s+(\d+)", out, re.M)}
    assert set(rows) == {"shrink-wrapped", "fixed, padded"}, out
    assert rows["shrink-wrapped"][1] == 0 and rows["fixed, padded"][1] > 0
    assert rows["fixed, padded"][0] < rows["shrink-wrapped"][0]
    assert "peak difference +0.0000%" in out


# the cost bench's quick form runs on a 0.7 mm grid: 100 s against 690 s at the quick
# resolution. On 0.8 mm the surrogate's parameter is 28% off the thorough search's (too
# few particles across the disc for its Gaussian process), on 0.6 mm 9.6%, on 0.7 mm 0.6%
# (2026-12-24); the cost ratios are the benchmark's at the quick resolution
# (doc/performance.rst), not this form's
COST_QUICK_FORM_GRID = "0.7e-3"


def test_diagnose_cost_quick_form():
    """Two rows of Table 2, the linear rate law, three evaluations: the fast search and the
    surrogate each name the thorough search's cause with a parameter within two combined
    sigma of its, and every search accounts for its runs. Two rows fix a to about 8% (one
    sigma) here, and the surrogate's runs depend on the order its threads claim them: with
    the 200 us summary pulse two runs of this form gave it 54.23 and 63.33 against the
    thorough 55.12 (-1.6%, +14.9%; sigma 4.6). Issue 15's 10% is the benchmark's figure on
    the whole table at the quick resolution (doc/peri_shpb_diagnose.rst), not this form's."""
    out = bench("bench_diagnose_cost.py", "--rates", "13.48,53.61", "--effects",
                "rate_gc_linear", "--max-evaluations", "3", "--resolution",
                COST_QUICK_FORM_GRID, timeout=1500)
    runs = {m.group(1): (int(m.group(2)), int(m.group(3))) for m in re.finditer(
        r"^(fast|surrogate|thorough)\s*:.*?(\d+) row simulations, (\d+) LAMMPS runs", out,
        re.M)}
    assert set(runs) == {"fast", "surrogate", "thorough"}, out
    for mode in ("fast", "thorough"):
        rows, lammps = runs[mode]
        assert rows >= 2 * 3 and lammps >= rows, out     # the baseline and 2+ evaluations
    # the surrogate's row simulations are its LAMMPS runs (it tunes no pulse). That they are
    # fewer than the tuned searches' is the benchmark's figure at the quick resolution
    rows, lammps = runs["surrogate"]
    assert rows == lammps >= 2, out
    fitted = {m.group(1): (float(m.group(2)), float(m.group(3))) for m in re.finditer(
        r"^(fast|surrogate|thorough)\s*:.*\n\s+rate_gc_linear\s+([0-9.]+) J/m\^2 per 1/s"
        r"\s+\+- ([0-9.]+);", out, re.M)}
    assert set(fitted) == {"fast", "surrogate", "thorough"}, out
    reference, reference_sigma = fitted["thorough"]
    for mode in ("fast", "surrogate"):
        assert f"same cause, {mode}: yes" in out, out
        value, sigma = fitted[mode]
        assert abs(value - reference) <= 2 * math.hypot(sigma, reference_sigma), out


# the diagnosis benchmarks' quick forms run on a 0.8 mm grid (about a fifth of the quick
# resolution's cost per run): they check the path, not the numbers, which the benchmarks
# give at the quick resolution (doc/peri_shpb_diagnose.rst)
QUICK_FORM_GRID = "0.8e-3"


def test_diagnose_coverage_quick_form(tmp_path):
    # one planted case and one null set, one extension tried, 3 evaluations: the bench's
    # whole path (planting, diagnosis, pulls, the nulls' drops, coverage.json)
    out = bench("bench_diagnose_coverage.py", "--out", str(tmp_path), "--cases", "1",
                "--nulls", "1", "--effects", "specimen_modulus", "--candidates",
                "specimen_modulus", "--max-evaluations", "3", "--resolution",
                QUICK_FORM_GRID, timeout=1500)
    assert re.search(r"case-1: specimen_modulus planted [0-9.]+, fitted [0-9.]+", out), out
    assert re.search(r"null-1: cause \S+, largest scaled drop -?[0-9.]+", out), out
    assert "truths inside 1 sigma:" in out and "false positives at the threshold 10.83" in out
    report = json.loads((tmp_path / "coverage.json").read_text())
    assert report["summary"]["cases"] == 1 and report["summary"]["nulls"] == 1
    row, = report["cases"]
    planted, fitted = row["planted"], row["fitted"]
    assert 300.0 <= planted <= 850.0 and fitted > 0
    if row["pull"] is not None:      # the pull is the fit's distance in its own sigma
        sigma_u = row["uncertainty"] / fitted
        assert row["pull"] == pytest.approx((math.log(fitted) - math.log(planted)) / sigma_u)


def test_diagnose_power_quick_form(tmp_path):
    # one strength, two tests, one extension tried, 3 evaluations: planting, the blind
    # diagnosis, the row and power.json
    out = bench("bench_diagnose_power.py", "--out", str(tmp_path), "--effect",
                "specimen_modulus", "--strengths", "700", "--noise", "0.01", "--tests", "2",
                "--candidates", "specimen_modulus", "--max-evaluations", "3", "--resolution",
                QUICK_FORM_GRID, timeout=1500)
    assert re.search(r"specimen_modulus = 700 GPa, noise 1%: cause \S+, fitted [-0-9.+ e]+,"
                     r" scaled drop -?[0-9.]+ \(threshold 10.83\)", out), out
    report = json.loads((tmp_path / "power.json").read_text())
    row, = report["rows"]
    assert row["strength"] == 700.0 and row["noise"] == 0.01
    # the weakest found is this strength exactly when it was named
    assert report["weakest_found"]["0.01"] == (700.0 if row["named"] else None)
    runs = tmp_path / "specimen_modulus-700-noise0.01"
    assert sorted(p.name for p in (runs / "lab").iterdir()) == ["test1", "test2"]


def plant_on_the_quick_forms_grid(out, noise: str):
    """One simulated lab test at 30 1/s and 300 MPa, with `noise`, seed 4, in `out`."""
    proc = subprocess.run([str(ROOT / "bin" / "peri-shpb"), "plant", "--rate", "30",
                           "--amplitude", "300e6", "--noise", noise, "--seed", "4", "--out",
                           str(out), "--resolution", QUICK_FORM_GRID],
                          env=ENV, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]


def test_feature_covariance_quick_form(tmp_path):
    # one planted test on the quick forms' grid, 8 noisy copies: the noise's correlation and
    # the effective numbers of independent features, within their bounds
    plant_on_the_quick_forms_grid(tmp_path / "test1", "0.01")
    out = bench("bench_feature_covariance.py", str(tmp_path / "test1"), "--copies", "8",
                "--json", str(tmp_path / "c.json"))
    assert re.search(r"test1: \d+ features worth [0-9.]+ independent ones in the noise", out)
    c, = json.loads((tmp_path / "c.json").read_text()).values()
    for key in ("effective_noise_raw", "effective_noise_shrunk", "effective_sigma"):
        assert 1.0 <= c[key] <= c["features"] + 1e-9, c
    assert len(c["most_correlated"]) == 5


def test_noise_bias_quick_form(tmp_path):
    # a clean and a noisy test of one simulation on the quick forms' grid, 8 copies at two
    # multiples of the noise: the shifts, their errors and the bootstrap's estimate
    for name, noise in (("clean", "0"), ("noisy", "0.01")):
        plant_on_the_quick_forms_grid(tmp_path / name, noise)
    out = bench("bench_noise_bias.py", str(tmp_path / "clean"), str(tmp_path / "noisy"),
                "--copies", "8", "--multiples", "1,2", "--json", str(tmp_path / "b.json"))
    assert re.search(r"k = 1: peak_stress_MPa [-+][0-9.e+-]+ \+- [0-9.e+-]+ \[", out), out
    assert "diagnose's bootstrap estimate on the noisy record" in out
    result = json.loads((tmp_path / "b.json").read_text())
    assert set(result["shifts"]) == {"1", "2"} and len(result["bootstrap"]) == 5
    # the clean record's noise is the planted one: its copies' peak reads high, more so at
    # twice the noise (a noisy maximum)
    peak = [result["shifts"][k]["mean"][0] for k in ("1", "2")]
    assert 0 < peak[0] < peak[1], result


def test_simulator_replicates_quick_form(tmp_path):
    # one planted test on the quick forms' grid, simulated at 3 lattice origins: the origin
    # reaches the deck (the replicates differ), the figures are within their bounds, and a
    # second call reuses every run
    plant_on_the_quick_forms_grid(tmp_path / "test1", "0.01")
    args = (str(tmp_path / "test1"), "--out", str(tmp_path / "runs"), "--replicates", "3",
            "--resolution", QUICK_FORM_GRID, "--json", str(tmp_path / "r.json"))
    out = bench("bench_simulator_replicates.py", *args)
    assert re.search(r"misfit the scatter adds to a run: [0-9.]+ over \d+ features; first "
                     r"direction \d+% of it", out), out
    r, = json.loads((tmp_path / "r.json").read_text()).values()
    assert r["origins"][0] == [0.0, 0.0] and len(r["origins"]) == 3
    peaks = [row[0] for row in r["replicate_features"]]
    assert len(set(peaks)) > 1, peaks
    assert 0.0 < r["first_direction_share"] <= 1.0 + 1e-12
    assert 1.0 - 1e-9 <= r["directions"] <= 2.0 + 1e-9     # 3 replicates: 2 directions
    assert sorted(p.name for p in (tmp_path / "runs" / "test1").iterdir()) == sorted(
        f"origin-{x:.4f}-{y:.4f}" for x, y in r["origins"])
    again = bench("bench_simulator_replicates.py", *args)
    r2, = json.loads((tmp_path / "r.json").read_text()).values()
    assert again.count("replicate ") == 3 and r2["replicate_features"] == r["replicate_features"]
