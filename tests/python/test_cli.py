"""The peri-shpb command line, in-process and through bin/peri-shpb."""

import json
import os
import struct
import subprocess
from pathlib import Path

import pytest

from peri_shpb import cli

LAUNCHER = Path(__file__).resolve().parents[2] / "bin" / "peri-shpb"


def _png_size(path):
    header = Path(path).read_bytes()[:24]
    assert header[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", header[16:24])


def test_synth_then_reduce_with_plot(tmp_path, capsys):
    directory = tmp_path / "t1"
    assert cli.main(["synth", str(directory), "--peak-stress-MPa", "350",
                     "--strain-rate-per-s", "30", "--noise-std", "1e-7",
                     "--gauge-offsets", "-4e-5", "1E-5", "-.2e-4"]) == 0
    synthesised = json.loads(capsys.readouterr().out)
    assert synthesised["peak_stress_MPa"] == pytest.approx(350.0)
    offsets = json.loads((directory / "synthetic_truth.json").read_text())["spec"]["gauge_offsets"]
    assert offsets == [-4e-5, 1e-5, -2e-5]
    assert cli.main(["reduce", str(directory), "--plot"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == json.loads((directory / "summary.json").read_text())
    assert printed["peak_stress_MPa"] == pytest.approx(350.0, rel=2e-3)
    assert printed["strain_rate_per_s"] == pytest.approx(30.0, rel=5e-3)
    assert (directory / "reduced.csv").is_file()
    # 7.5 x 7 inch figure at 150 dpi.
    assert _png_size(directory / "reduced.png") == (1125, 1050)


def test_reduce_window_options_reach_the_fit(make_test_dir, capsys):
    directory, truth = make_test_dir(post_peak_strain_rate_factor=2.0)
    arrival = truth.spec.face_arrival_s
    assert cli.main(["reduce", str(directory), "--window-time", str(arrival + 60e-6),
                     str(arrival + 90e-6)]) == 0
    assert json.loads(capsys.readouterr().out)["strain_rate_per_s"] == pytest.approx(100.0)
    assert cli.main(["reduce", str(directory), "--window-lo", "0.2", "--window-hi", "0.5",
                     "--window-basis", "strain"]) == 0
    window = json.loads(capsys.readouterr().out)["strain_rate_window_s"]
    assert window[0] == pytest.approx(arrival + 0.2 * truth.spec.time_to_peak_s, abs=0.2e-6)


def _check_one_line_error(returncode, stderr, *fragments):
    assert returncode == 2
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith("peri-shpb: error: ")
    assert "Traceback" not in stderr
    for fragment in fragments:
        assert fragment in lines[0]


@pytest.mark.parametrize("damage, fragment", [
    (lambda d: (d / "test.json").unlink(), "test.json: missing file"),
    (lambda d: (d / "gauges.csv").write_text("a,b\n1,2\n"), "header must be exactly"),
    (lambda d: (d / "test.json").write_text("{\n\n"), "invalid JSON"),
])
def test_data_errors_are_one_line_and_exit_2(make_test_dir, capsys, damage, fragment):
    directory, _ = make_test_dir()
    damage(directory)
    code = cli.main(["reduce", str(directory)])
    _check_one_line_error(code, capsys.readouterr().err, fragment)


def test_reduction_and_option_errors_are_one_line_and_exit_2(make_test_dir, tmp_path, capsys):
    directory, _ = make_test_dir(incident_gauge_distance_m=0.3)  # waves overlap
    _check_one_line_error(cli.main(["reduce", str(directory)]), capsys.readouterr().err, "overlap")
    _check_one_line_error(cli.main(["reduce", str(directory), "--window-lo", "0.9",
                                    "--window-hi", "0.1"]), capsys.readouterr().err,
                          "invalid option")
    _check_one_line_error(cli.main(["synth", str(directory)]), capsys.readouterr().err,
                          "already exists")
    _check_one_line_error(cli.main(["synth", str(tmp_path / "new"), "--pulse-duration-s", "-1"]),
                          capsys.readouterr().err, "pulse_duration_s must be positive")


def test_parser_is_extensible(monkeypatch):
    def add_hello(subparsers):
        subparsers.add_parser("hello").set_defaults(handler=lambda args: 7)
    monkeypatch.setattr(cli, "SUBCOMMANDS", cli.SUBCOMMANDS + [add_hello])
    assert cli.main(["hello"]) == 7


def test_launcher_through_a_symlink(tmp_path):
    """bin/peri-shpb must find the package from anywhere and through a symlink, with
    whatever python3 is first on PATH (it always runs /usr/bin/python3)."""
    link = tmp_path / "bin" / "peri-shpb"
    link.parent.mkdir()
    link.symlink_to(LAUNCHER)
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    run = lambda *args: subprocess.run([str(link), *args], cwd=tmp_path, env=env,  # noqa: E731
                                       capture_output=True, text=True, timeout=60)
    synth = run("synth", "case")
    assert synth.returncode == 0, synth.stderr
    reduced = run("reduce", "case")
    assert reduced.returncode == 0, reduced.stderr
    assert json.loads(reduced.stdout)["peak_stress_MPa"] == pytest.approx(400.0, rel=1e-3)

    os.remove(tmp_path / "case" / "gauges.csv")
    broken = run("reduce", "case")
    _check_one_line_error(broken.returncode, broken.stderr, "gauges.csv: missing file")



def test_compare_and_study_reject_bad_input_before_running(tmp_path, capsys):
    assert cli.main(["compare", str(tmp_path / "missing"), "--out", str(tmp_path / "o")]) == 2
    assert "missing" in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert cli.main(["compare", str(empty), "--out", str(tmp_path / "o")]) == 2
    assert "no test directories and no tests.csv" in capsys.readouterr().err
    assert cli.main(["study", "--rates", "13.48", "--out", str(tmp_path / "s")]) == 2
    assert "at least two tests" in capsys.readouterr().err
    assert not (tmp_path / "s").exists()


def test_diagnose_and_plant_reject_bad_input_before_running(tmp_path, capsys):
    from peri_shpb.data import write_summary

    data = tmp_path / "data"
    data.mkdir()
    write_summary(data / "tests.csv", [20.0, 40.0], [300.0, 400.0])
    out = tmp_path / "o"
    assert cli.main(["diagnose", str(data), "--out", str(out), "--effects",
                     "rate_gc_linear,gravity"]) == 2
    assert "unknown effect(s) gravity" in capsys.readouterr().err
    assert cli.main(["diagnose", str(data), "--out", str(out), "--max-evaluations", "2"]) == 2
    assert "at least 3" in capsys.readouterr().err
    assert cli.main(["diagnose", str(tmp_path / "missing"), "--out", str(out)]) == 2
    assert "missing" in capsys.readouterr().err
    assert cli.main(["diagnose", str(data), "--out", str(out), "--thorough",
                     "--surrogate"]) == 2
    assert "exclude each other" in capsys.readouterr().err
    assert cli.main(["diagnose", str(data), "--out", str(out), "--baseline-effect",
                     "bar_dispersion"]) == 2
    assert "expected NAME=VALUE" in capsys.readouterr().err
    assert cli.main(["diagnose", str(data), "--out", str(out), "--baseline-effect",
                     "bar_dispersion=19", "--effects", "bar_dispersion"]) == 2
    assert "part of the baseline" in capsys.readouterr().err
    assert not out.exists()
    assert cli.main(["study", "--surrogate", "--out", str(tmp_path / "s")]) == 2
    assert "give --diagnose" in capsys.readouterr().err
    assert not (tmp_path / "s").exists()
    assert cli.main(["plant", "--rate", "30", "--noise", "0.5", "--out", str(tmp_path / "p")]) == 2
    assert "--noise" in capsys.readouterr().err
    assert cli.main(["plant", "--rate", "30", "--effect", "bar_dispersion=-3",
                     "--out", str(tmp_path / "p")]) == 2
    assert "bar_dispersion" in capsys.readouterr().err
    assert not (tmp_path / "p").exists()


def test_lab_noise_is_the_documented_fraction_and_drops_the_nominal_rate():
    import numpy as np

    from peri_shpb.planting import add_lab_noise
    from peri_shpb.synthetic import SyntheticSpec, make_synthetic_test

    clean, _ = make_synthetic_test(SyntheticSpec(noise_std=0.0, nominal_strain_rate_per_s=50.0))
    noisy = add_lab_noise(clean, 0.01, seed=4)
    quiet = clean.time_s < 15e-6                       # before the incident foot
    level = np.std(noisy.incident_bar_strain[quiet])
    assert level == pytest.approx(0.01 * np.max(np.abs(clean.incident_bar_strain)), rel=0.2)
    assert noisy.setup.strain_rate_per_s is None
    assert np.array_equal(noisy.time_s, clean.time_s)


@pytest.mark.parametrize("command", [["study", "--out", "OUT", "--diagnose", "quick"],
                                     ["diagnose", "DATA", "--out", "OUT"]])
def test_max_causes_other_than_1_or_2_is_refused(tmp_path, capsys, command):
    args = [str(tmp_path / a) if a in ("OUT", "DATA") else a for a in command]
    with pytest.raises(SystemExit) as stop:
        cli.main([*args, "--max-causes", "3"])
    assert stop.value.code == 2
    assert "--max-causes: invalid choice: 3 (choose from 1, 2)" in capsys.readouterr().err
    assert not (tmp_path / "OUT").exists()
