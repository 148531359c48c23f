"""`peri-shpb reduce --out`, `reduce-batch` and the lab options on the command line."""

import json
import struct
from pathlib import Path

import pytest

from peri_shpb import cli
from peri_shpb.data import load_summary


def _png_size(path):
    header = Path(path).read_bytes()[:24]
    assert header[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", header[16:24])


def _one_line_error(code, stderr, *fragments):
    assert code == 2
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("peri-shpb: error: "), stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


def test_reduce_out_leaves_the_raw_data_alone_and_plots_the_paper_figures(make_test_dir,
                                                                         tmp_path, capsys):
    directory, truth = make_test_dir(peak_stress_MPa=230.0, second_passage_fraction=0.7)
    before = sorted(p.name for p in directory.iterdir())
    out = tmp_path / "results" / "t1"
    assert cli.main(["reduce", str(directory), "--out", str(out), "--plot", "--lowpass", "1e6",
                     "--align", "measured"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert sorted(p.name for p in directory.iterdir()) == before
    assert printed == json.loads((out / "summary.json").read_text())
    assert printed["peak_stress_MPa"] == pytest.approx(230.0, rel=2e-3)
    assert printed["strain_rate_per_s"] == pytest.approx(50.0, rel=5e-3)
    assert printed["options"]["lowpass_Hz"] == 1e6
    assert printed["alignment"]["method"] == "measured"
    # 150 dpi: 6.4 x 4.4, 7 x 4.4 and 7 x 4.6 inches, and the overview of 7.5 x 7
    assert _png_size(out / "fig5_specimen_strain.png") == (960, 660)
    assert _png_size(out / "fig6_bar_waves.png") == (1050, 660)
    assert _png_size(out / "fig9_stress_time.png") == (1050, 690)
    assert _png_size(out / "reduced.png") == (1125, 1050)


def test_reduce_batch_writes_tests_csv_and_names_the_test_that_fails(make_test_dir, tmp_path,
                                                                     capsys):
    make_test_dir("lab/a_slow", strain_rate_per_s=20.0, peak_stress_MPa=200.0)
    make_test_dir("lab/b_fast", strain_rate_per_s=45.0, peak_stress_MPa=450.0,
                  second_passage_fraction=0.5)
    broken, _ = make_test_dir("lab/c_broken")
    (broken / "gauges.csv").unlink()
    (tmp_path / "lab" / "photos").mkdir()                # not a test: skipped
    out = tmp_path / "reduced"
    code = cli.main(["reduce-batch", str(tmp_path / "lab"), "--out", str(out)])
    captured = capsys.readouterr()
    _one_line_error(code, captured.err, "c_broken", "gauges.csv: missing file")
    assert "reduced 2 of 3 tests" in captured.out
    summary = load_summary(out / "tests.csv")           # the study's summary format
    assert summary.strain_rate_per_s == pytest.approx([20.0, 45.0], rel=5e-3)
    assert summary.peak_stress_MPa == pytest.approx([200.0, 450.0], rel=1e-3)
    lines = (out / "tests.csv").read_text().splitlines()
    assert lines[0].split(",")[:3] == ["test", "strain_rate_per_s", "peak_stress_MPa"]
    assert [line.split(",")[0] for line in lines[1:]] == ["a_slow", "b_fast"]
    assert (out / "a_slow" / "summary.json").is_file() and not (out / "c_broken").exists()
    report = json.loads((out / "batch.json").read_text())
    assert report["reduced"] == ["a_slow", "b_fast"] and report["failed"][0]["test"] == "c_broken"
    # the raw data folder is never the output
    _one_line_error(cli.main(["reduce-batch", str(tmp_path / "lab"), "--out",
                              str(tmp_path / "lab")]), capsys.readouterr().err, "raw-data")


@pytest.mark.parametrize("arguments, fragments", [
    (["--lowpass", "-5"], ["invalid option", "--lowpass", "Hz", "-5"]),
    (["--lowpass", "6e6"], ["Nyquist frequency 5e+06 Hz", "6e+06"]),
    (["--lowpass-order", "0"], ["--lowpass-order", "0"]),
    (["--align-tolerance", "0.9"], ["--align-tolerance", "0.9"]),
    (["--dispersion"], ["'bar_poisson_ratio'", "Poisson"]),
    (["--align", "measured"], ["measured alignment", "--align nominal"]),
])
def test_bad_options_and_unusable_records_are_one_line_and_exit_2(make_test_dir, capsys,
                                                                   arguments, fragments):
    directory, _ = make_test_dir()      # the study's defaults: a 400 MPa, stiff-looking disc
    code = cli.main(["reduce", str(directory), *arguments])
    _one_line_error(code, capsys.readouterr().err, *fragments)


def test_volts_without_their_bridge_settings_exit_2(make_test_dir, capsys):
    directory, _ = make_test_dir()
    path = directory / "gauges.csv"
    path.write_text(path.read_text().replace("incident_bar_strain", "incident_bar_V", 1))
    _one_line_error(cli.main(["reduce", str(directory)]), capsys.readouterr().err,
                    "missing key 'gauge_factor'", "incident_bar_V", "volts")
