"""Input the CLI must refuse, from the reproductions of issue 17 (items 8, 9 and 11): numbers
in the wrong unit, keys given twice, tables that cannot be studied or diagnosed, and files
that used to end in a traceback. Each ends with exit status 2 and one line naming the key,
the value and the unit expected, before any simulation."""

import json

import numpy as np
import pytest

from peri_shpb import cli
from peri_shpb.data import load_test, write_test
from peri_shpb.reduce import reduce_test


def one_line(code, stderr, *fragments):
    lines = stderr.strip().splitlines()
    assert code == 2, stderr
    assert len(lines) == 1 and lines[0].startswith("peri-shpb: error: "), stderr
    assert "Traceback" not in stderr
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


def edit_json(directory, **changes):
    path = directory / "test.json"
    values = json.loads(path.read_text())
    values.update(changes)
    path.write_text(json.dumps(values))


# ------------------------------------------------------------------ item 8: units, duplicates


def test_a_diameter_in_mm_is_refused_not_reduced_to_a_thousandth(make_test_dir, capsys):
    directory, _ = make_test_dir()
    # what it did: 400 MPa became 0.4 MPa (sigma = 2P / (pi D B) with D 1000 times too large)
    assert reduce_test(load_test(directory)).peak_stress_MPa == pytest.approx(400.0, rel=2e-3)
    edit_json(directory, specimen_diameter_m=10)
    one_line(cli.main(["reduce", str(directory)]), capsys.readouterr().err,
             "'specimen_diameter_m' is 10", "0.001 to 0.2 m", "looks like mm", "0.01 m")


def test_strains_in_microstrain_are_refused(make_test_dir, tmp_path, capsys):
    directory, _ = make_test_dir()
    test = load_test(directory)
    test.incident_bar_strain = test.incident_bar_strain * 1e6
    test.transmitted_bar_strain = test.transmitted_bar_strain * 1e6
    test.specimen_strain = test.specimen_strain * 1e6
    write_test(tmp_path / "micro", test)
    one_line(cli.main(["reduce", str(tmp_path / "micro")]), capsys.readouterr().err,
             "column 'incident_bar_strain'", "strain is in m/m", "in microstrain?")


def test_a_negative_nominal_rate_is_refused(make_test_dir, capsys):
    directory, _ = make_test_dir()
    edit_json(directory, strain_rate_per_s=-50)
    one_line(cli.main(["reduce", str(directory)]), capsys.readouterr().err,
             "'strain_rate_per_s' is -50", "1/s")


@pytest.mark.parametrize("key, value, unit, hint", [
    ("bar_youngs_modulus_Pa", 190, "Pa", "looks like GPa"),
    ("bar_density_kg_m3", 7.85, "kg/m^3", "looks like g/cm^3"),
    ("incident_gauge_distance_m", 600, "m", "looks like mm"),
    ("bar_diameter_m", 19, "m", "looks like mm"),
    ("specimen_thickness_m", 5e-6, "m", ""),
])
def test_every_quantity_is_checked_against_an_shpb_range(make_test_dir, capsys, key, value,
                                                         unit, hint):
    directory, _ = make_test_dir()
    edit_json(directory, **{key: value})
    one_line(cli.main(["reduce", str(directory)]), capsys.readouterr().err,
             f"'{key}' is {value:g}", f" {unit} for an SHPB test", hint)


def test_a_time_column_in_microseconds_is_refused(make_test_dir, tmp_path, capsys):
    directory, _ = make_test_dir()
    test = load_test(directory)
    test.time_s = test.time_s * 1e6
    write_test(tmp_path / "us", test)
    one_line(cli.main(["reduce", str(tmp_path / "us")]), capsys.readouterr().err,
             "column 'time_s' steps by", "time is in s", "looks like µs")


def test_a_key_given_twice_is_refused_not_the_last_taken(make_test_dir, capsys):
    directory, _ = make_test_dir()
    text = (directory / "test.json").read_text().rstrip().rstrip("}")
    (directory / "test.json").write_text(text + ', "specimen_diameter_m": 0.02\n}\n')
    one_line(cli.main(["reduce", str(directory)]), capsys.readouterr().err,
             "key 'specimen_diameter_m' is given twice")


# ------------------------------------------------------------------ item 9: tables


def table(tmp_path, rows, name="tests.csv"):
    path = tmp_path / name
    path.write_text("strain_rate_per_s,peak_stress_MPa\n" + "".join(f"{r},{p}\n"
                                                                   for r, p in rows))
    return path


@pytest.mark.parametrize("rows, fragments", [
    ([(13.48, 230.85)], ["1 row", "at least two tests"]),
    ([(13.48, 230.85), (13.48, 250.0), (53.61, 498.14)],
     ["lines 2 and 3 are both at 13.48 1/s (2 rows at that rate)", "one row per strain rate"]),
    ([(13.48, 230.85), (13.48, 230.85), (53.61, 498.14)], ["line 3 repeats line 2"]),
    ([(30.0, 300.0), (30.0, 310.0), (30.0, 320.0), (30.0, 330.0)],
     ["both at 30 1/s (4 rows at that rate)"]),
    ([(13.48, 230.85e6), (53.61, 498.14e6)],
     ["column 'peak_stress_MPa' is 2.3085e+08", "MPa", "looks like Pa"]),
    ([(13.48, 230.85), (1e9, 498.14)], ["column 'strain_rate_per_s' is 1e+09", "1/s"]),
])
@pytest.mark.parametrize("command", ["study", "diagnose"])
def test_tables_that_cannot_be_studied_are_refused_before_any_run(tmp_path, capsys, rows,
                                                                    fragments, command):
    data = tmp_path / "data"
    data.mkdir()
    path = table(data, rows)
    out = tmp_path / "out"
    argv = (["study", "--data", str(path), "--out", str(out)] if command == "study" else
            ["diagnose", str(data), "--out", str(out)])
    one_line(cli.main(argv), capsys.readouterr().err, *fragments)
    assert not out.exists()


def test_diagnose_on_one_test_says_the_held_out_check_cannot_be_made(make_test_dir, tmp_path,
                                                                    capsys):
    directory, _ = make_test_dir("data/only")
    out = tmp_path / "out"
    one_line(cli.main(["diagnose", str(directory.parent), "--out", str(out)]),
             capsys.readouterr().err, "one test; diagnose needs at least two",
             "held-out check")
    assert not out.exists()


# ------------------------------------------------------------------ item 11: no tracebacks


def full_json_with(directory, key, literal):
    values = json.loads((directory / "test.json").read_text())
    values.pop(key)
    body = json.dumps(values)[:-1]
    (directory / "test.json").write_text(body + f', "{key}": {literal}}}')


def test_a_huge_integer_is_an_input_error(make_test_dir, capsys):
    directory, _ = make_test_dir()
    full_json_with(directory, "specimen_diameter_m", "1" + "0" * 400)      # OverflowError
    one_line(cli.main(["reduce", str(directory)]), capsys.readouterr().err,
             "'specimen_diameter_m' is an integer of 401 digits")
    full_json_with(directory, "specimen_diameter_m", "1" + "0" * 5000)     # ValueError
    one_line(cli.main(["reduce", str(directory)]), capsys.readouterr().err,
             "test.json: a number has more than 4300 digits")


def test_deep_nesting_is_an_input_error(make_test_dir, capsys):
    directory, _ = make_test_dir()
    (directory / "test.json").write_text("[" * 100_000 + "]" * 100_000)   # RecursionError
    one_line(cli.main(["reduce", str(directory)]), capsys.readouterr().err,
             "test.json: nested too deeply")


@pytest.mark.parametrize("name", ["test.json", "gauges.csv"])
def test_a_byte_that_is_not_utf8_is_an_input_error(make_test_dir, capsys, name):
    directory, _ = make_test_dir()
    path = directory / name
    raw = path.read_bytes()
    path.write_bytes(raw[:40] + b"\xff" + raw[40:])                          # UnicodeDecodeError
    one_line(cli.main(["reduce", str(directory)]), capsys.readouterr().err, name)


def test_a_tests_csv_that_is_not_utf8_is_an_input_error(tmp_path, capsys):
    path = table(tmp_path, [(13.48, 230.85), (53.61, 498.14)])
    path.write_bytes(path.read_bytes().replace(b"13.48", b"13\xe9.48"))
    one_line(cli.main(["study", "--data", str(path), "--out", str(tmp_path / "o")]),
             capsys.readouterr().err, "tests.csv", "not a readable CSV file")


def test_a_large_record_is_read_by_the_fast_path_with_the_same_numbers(make_test_dir):
    """gauges.csv of plain numbers goes through numpy's C reader; a quirk (here a BOM)
    sends it through the careful one: the same arrays."""
    directory, _ = make_test_dir()
    fast = load_test(directory)
    path = directory / "gauges.csv"
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    careful = load_test(directory)
    for name in ("time_s", "incident_bar_strain", "transmitted_bar_strain", "specimen_strain"):
        assert np.array_equal(getattr(fast, name), getattr(careful, name)), name
