"""A deck's output is a test directory (issue 15): the command sequence of doc/study.rst, a
run of examples/brazil/in.brazil_53.61 and then `bin/peri-shpb reduce .` in its directory,
works as written and gives the numbers the page states; the test read from the run's files
is the one the measured-data format would carry."""

import json
import re
import shutil
import subprocess
import sys

import pytest

from lmprun import ENV, ROOT

sys.path.insert(0, str(ROOT / "python"))


def doc_sequence():
    """The commands of doc/study.rst's lattice-offset experiment, as the page gives them."""
    text = (ROOT / "doc" / "study.rst").read_text()
    match = re.search(r"``(cd examples/brazil && \.\./\.\./bin/lmp -in in\.brazil_53\.61 .*?)``",
                      text, re.S)
    assert match, "doc/study.rst no longer gives the lattice-offset command sequence"
    return " ".join(match.group(1).split())


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    tree = tmp_path_factory.mktemp("tree")
    # the page's paths are relative to a checkout: bin/ as it is, a fresh examples/brazil
    (tree / "bin").symlink_to(ROOT / "bin")
    shutil.copytree(ROOT / "examples" / "brazil", tree / "examples" / "brazil",
                    ignore=shutil.ignore_patterns("*.dump", "*.csv", "log.*", "*.txt",
                                                  "summary.json"))
    shutil.copy(ROOT / "examples" / "brazil" / "data" / "tests.csv",
                tree / "examples" / "brazil" / "data" / "tests.csv")
    sequence = doc_sequence()
    assert sequence.endswith("&& ../../bin/peri-shpb reduce .")
    proc = subprocess.run(["bash", "-c", sequence], cwd=tree, env=ENV, capture_output=True,
                          text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    # LAMMPS's screen output, then what reduce prints: the summary, as JSON
    printed = json.loads(proc.stdout[proc.stdout.rindex("\n{\n") + 1:])
    return tree / "examples" / "brazil", printed


def test_the_pages_commands_give_its_numbers(run_dir):
    where, printed = run_dir
    # doc/study.rst: "the 53.61 1/s peak falls from 502.5 to 256.4 MPa and the strain rate
    # from 53.5 to 33.8 1/s"
    assert printed["peak_stress_MPa"] == pytest.approx(256.4, rel=0.005)
    assert printed["strain_rate_per_s"] == pytest.approx(33.8, rel=0.02)
    assert printed == json.loads((where / "summary.json").read_text())
    assert (where / "reduced.csv").is_file()
    assert not (where / "gauges.csv").exists()     # nothing was assembled on disk


def test_the_setup_comes_from_the_runs_own_files(run_dir):
    from peri_shpb.data import load_test

    where, printed = run_dir
    setup = load_test(where).setup
    # steel-19mm of potentials/SHPB-bars.txt, gauges 600 mm away, the 10 x 5 mm disc
    assert setup.bar_youngs_modulus_Pa == 190e9 and setup.bar_density_kg_m3 == 7850.0
    assert setup.bar_diameter_m == 0.019 and setup.bar_poisson_ratio == 0.3
    assert setup.incident_gauge_distance_m == setup.transmitted_gauge_distance_m == 0.6
    assert setup.specimen_diameter_m == pytest.approx(0.010, rel=1e-12)
    assert setup.specimen_thickness_m == pytest.approx(0.005, rel=1e-12)
    assert setup.strain_rate_per_s == 53.61 == printed["nominal_strain_rate_per_s"]


def test_the_measured_data_format_carries_the_same_test(run_dir, tmp_path):
    from peri_shpb.data import load_test, write_test
    from peri_shpb.reduce import reduce_test

    where, printed = run_dir
    write_test(tmp_path / "lab", load_test(where))
    again = reduce_test(load_test(tmp_path / "lab"))
    assert again.peak_stress_MPa == pytest.approx(printed["peak_stress_MPa"], rel=1e-9)
    assert again.strain_rate_per_s == pytest.approx(printed["strain_rate_per_s"], rel=1e-9)


def test_a_run_directory_missing_a_file_names_it(run_dir, tmp_path):
    where, _ = run_dir
    broken = tmp_path / "broken"
    shutil.copytree(where, broken, ignore=shutil.ignore_patterns("*.dump"))
    (broken / "log.lammps").unlink()
    proc = subprocess.run([str(ROOT / "bin" / "peri-shpb"), "reduce", str(broken)], env=ENV,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.strip() == (f"peri-shpb: error: {broken / 'log.lammps'}: missing file (a "
                                   "LAMMPS run directory needs incident_bar.csv, "
                                   "transmitted_bar.csv, specimen_gauge.txt, log.lammps)")


def test_the_default_model_does_not_move_with_the_lattice(tmp_path):
    """The page's second command: the same half-spacing shift on the default model (Hertz
    contact on the true surface, fixed horizon) gives the numbers the page states, within
    0.5% of the unshifted peak it quotes."""
    text = " ".join((ROOT / "doc" / "study.rst").read_text().split())
    match = re.search(r"``\.\./\.\./bin/lmp -in in\.brazil_53\.61 -var lattice_oy 0\.5 -var "
                      r"tpost 0`` gives \*\*([0-9.]+) MPa and ([0-9.]+) 1/s\*\* against "
                      r"([0-9.]+) MPa and ([0-9.]+) 1/s unshifted", text)
    assert match, "doc/study.rst no longer gives the default model's lattice-shift command"
    shifted, shifted_rate, unshifted, unshifted_rate = (float(v) for v in match.groups())
    work = tmp_path / "brazil"
    shutil.copytree(ROOT / "examples" / "brazil", work,
                    ignore=shutil.ignore_patterns("*.dump", "*.csv", "log.*", "*.txt", "data"))
    proc = subprocess.run(["bash", "-c", f"{ROOT}/bin/lmp -in in.brazil_53.61 -var lattice_oy "
                           f"0.5 -var tpost 0 -var ndump 1000000000 > /dev/null && "
                           f"{ROOT}/bin/peri-shpb reduce ."], cwd=work, env=ENV,
                          capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    printed = json.loads(proc.stdout[proc.stdout.index("{"):])
    assert printed["peak_stress_MPa"] == pytest.approx(shifted, rel=0.005)
    assert printed["strain_rate_per_s"] == pytest.approx(shifted_rate, rel=0.02)
    assert abs(printed["peak_stress_MPa"] / unshifted - 1) < 0.01
    assert abs(printed["strain_rate_per_s"] / unshifted_rate - 1) < 0.03
