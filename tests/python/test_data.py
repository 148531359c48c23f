"""Measured-data format: loading valid tests and sets, and naming every kind of mistake."""

import json

import numpy as np
import pytest

from peri_shpb.data import (GAUGE_COLUMNS, DataFormatError, load_summary, load_test,
                            load_test_set, write_summary)
from peri_shpb.synthetic import SyntheticSpec, make_synthetic_test


def test_load_test_reads_back_what_was_written(make_test_dir):
    directory, _ = make_test_dir(nominal_strain_rate_per_s=42.0)
    test = load_test(directory)
    expected, _ = make_synthetic_test(SyntheticSpec(nominal_strain_rate_per_s=42.0))
    assert test.name == directory.name
    assert test.setup == expected.setup
    assert test.setup.strain_rate_per_s == 42.0
    for column in GAUGE_COLUMNS:
        np.testing.assert_allclose(getattr(test, column), getattr(expected, column),
                                   rtol=1e-11, atol=1e-20)


def test_strain_rate_is_optional(make_test_dir):
    directory, _ = make_test_dir()
    assert "strain_rate_per_s" not in json.loads((directory / "test.json").read_text())
    assert load_test(directory).setup.strain_rate_per_s is None


# --------------------------------------------------------------------------- malformed tests


def _edit_json(directory, **changes):
    path = directory / "test.json"
    values = json.loads(path.read_text())
    for key, value in changes.items():
        if value is _DELETE:
            del values[key]
        else:
            values[key] = value
    path.write_text(json.dumps(values))


def _edit_csv_line(directory, line_number, edit):
    """Replace 1-based line ``line_number`` of gauges.csv by edit(old_line)."""
    path = directory / "gauges.csv"
    lines = path.read_text().splitlines()
    lines[line_number - 1] = edit(lines[line_number - 1])
    path.write_text("\n".join(lines) + "\n")


def _set_cell(column, value):
    index = GAUGE_COLUMNS.index(column)

    def edit(line):
        cells = line.split(",")
        cells[index] = value
        return ",".join(cells)
    return edit


_DELETE = object()


def _to_volts(directory, gauge, **settings):
    """Relabel one gauge column as volts and add the given test.json keys."""
    _edit_csv_line(directory, 1, lambda line: line.replace(f"{gauge}_strain", f"{gauge}_V"))
    _edit_json(directory, **settings)


def _swap_times(directory):
    path = directory / "gauges.csv"
    lines = path.read_text().splitlines()
    lines[19], lines[20] = lines[20], lines[19]  # file lines 20 and 21
    path.write_text("\n".join(lines) + "\n")


MALFORMED = {
    "missing gauges.csv": (lambda d: (d / "gauges.csv").unlink(), ["gauges.csv", "missing file"]),
    "missing test.json": (lambda d: (d / "test.json").unlink(), ["test.json", "missing file"]),
    "missing key": (lambda d: _edit_json(d, bar_diameter_m=_DELETE),
                    ["test.json", "missing required key 'bar_diameter_m'"]),
    "string value": (lambda d: _edit_json(d, incident_gauge_distance_m="0.6"),
                     ["test.json", "'incident_gauge_distance_m'", "must be a number"]),
    "boolean value": (lambda d: _edit_json(d, bar_density_kg_m3=True),
                      ["'bar_density_kg_m3'", "must be a number"]),
    "negative thickness": (lambda d: _edit_json(d, specimen_thickness_m=-0.005),
                           ["test.json", "'specimen_thickness_m'", "positive", "-0.005"]),
    "zero bar diameter": (lambda d: _edit_json(d, bar_diameter_m=0),
                          ["'bar_diameter_m'", "positive"]),
    "negative gauge distance": (lambda d: _edit_json(d, transmitted_gauge_distance_m=-0.3),
                                ["'transmitted_gauge_distance_m'", "negative"]),
    "non-numeric strain rate": (lambda d: _edit_json(d, strain_rate_per_s="fast"),
                                ["'strain_rate_per_s'", "must be a number"]),
    "invalid json": (lambda d: (d / "test.json").write_text('{"bar_diameter_m": 0.019,\n}'),
                     ["test.json", "invalid JSON", "line 2"]),
    "json not an object": (lambda d: (d / "test.json").write_text("[1, 2]"),
                           ["test.json", "JSON object"]),
    "wrong header": (lambda d: _edit_csv_line(d, 1, lambda _: "t,incident,transmitted,specimen"),
                     ["gauges.csv", "line 1", ",".join(GAUGE_COLUMNS), "found 't,incident"]),
    "reordered header": (lambda d: _edit_csv_line(
        d, 1, lambda _: "time_s,transmitted_bar_strain,incident_bar_strain,specimen_strain"),
        ["gauges.csv", "header must be exactly"]),
    "non-numeric value": (lambda d: _edit_csv_line(d, 6, _set_cell("specimen_strain", "abc")),
                          ["gauges.csv", "line 6", "'specimen_strain'", "not a number", "'abc'"]),
    "empty value": (lambda d: _edit_csv_line(d, 9, _set_cell("time_s", "")),
                    ["gauges.csv", "line 9", "'time_s'", "not a number"]),
    "NaN value": (lambda d: _edit_csv_line(d, 11, _set_cell("transmitted_bar_strain", "nan")),
                  ["gauges.csv", "line 11", "'transmitted_bar_strain'", "NaN"]),
    "infinite value": (lambda d: _edit_csv_line(d, 12, _set_cell("incident_bar_strain", "-inf")),
                       ["gauges.csv", "line 12", "'incident_bar_strain'", "infinite"]),
    "missing value": (lambda d: _edit_csv_line(d, 7, lambda line: line.rsplit(",", 1)[0]),
                      ["gauges.csv", "line 7", "expected 4 values, found 3"]),
    "non-monotonic time": (_swap_times, ["gauges.csv", "line 21", "'time_s'", "increase"]),
    "empty gauges.csv": (lambda d: (d / "gauges.csv").write_text(""), ["gauges.csv", "empty"]),
    "header only": (lambda d: (d / "gauges.csv").write_text(",".join(GAUGE_COLUMNS) + "\n"),
                    ["gauges.csv", "no data rows"]),
    "too few rows": (lambda d: (d / "gauges.csv").write_text(
        ",".join(GAUGE_COLUMNS) + "\n0,0,0,0\n1e-7,0,0,0\n"), ["gauges.csv", "only 2 data rows"]),
    # records in volts and their bridge settings
    "volts without gauge factor": (lambda d: _to_volts(d, "incident_bar"),
                                   ["test.json", "missing key 'gauge_factor'", "incident_bar_V"]),
    "unknown bridge": (lambda d: _to_volts(d, "specimen", gauge_factor=2.0, bridge="quarterly",
                                           excitation_V=10.0),
                       ["'bridge'", "quarter, half, full", "'quarterly'"]),
    "full bridge without Poisson": (lambda d: _to_volts(d, "specimen", gauge_factor=2.0,
                                                        bridge="full", excitation_V=10.0),
                                    ["full bridge of the specimen gauge", "'poisson_ratio'"]),
    "zero gain": (lambda d: _to_volts(d, "incident_bar", gauge_factor=2.0, bridge="half",
                                      excitation_V=10.0, gain=0),
                  ["'gain'", "must not be zero"]),
    "string excitation": (lambda d: _to_volts(d, "incident_bar", gauge_factor=2.0,
                                              bridge="half", excitation_V="10 V"),
                          ["'excitation_V'", "must be a number", "'10 V'"]),
    "bridge keys without volts": (lambda d: _edit_json(d, gauge_factor=2.0),
                                  ["'gauge_factor'", "no gauge in volts"]),
    "unknown key in a gauge object": (lambda d: _to_volts(d, "specimen", specimen_gauge={"gf": 2}),
                                      ["unknown key 'gf' in 'specimen_gauge'"]),
    "volts beyond the bridge": (lambda d: _to_volts(d, "incident_bar", gauge_factor=2.0,
                                                    bridge="quarter", excitation_V=1e-3, gain=1),
                                ["gauges.csv", "'incident_bar_V'", "beyond what a quarter bridge"]),
    "bad units": (lambda d: _edit_csv_line(d, 1, lambda line: line.replace(
        "specimen_strain", "specimen_mV")), ["header must be exactly", "_V instead of"]),
    # bar properties
    "Poisson's ratio out of range": (lambda d: _edit_json(d, bar_poisson_ratio=0.7),
                                     ["'bar_poisson_ratio'", "Poisson's ratio", "0.7"]),
    "negative transmitted modulus": (lambda d: _edit_json(d, transmitted_bar_youngs_modulus_Pa=-1),
                                     ["'transmitted_bar_youngs_modulus_Pa'", "positive"]),
    "one bar's override only": (lambda d: _edit_json(d, bar_diameter_m=_DELETE,
                                                     incident_bar_diameter_m=0.02),
                                ["missing required key 'bar_diameter_m'",
                                 "or both 'incident_bar_diameter_m' and "
                                 "'transmitted_bar_diameter_m'"]),
}


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_malformed_test_directory_is_named_in_the_error(make_test_dir, case):
    damage, expected_fragments = MALFORMED[case]
    directory, _ = make_test_dir()
    damage(directory)
    with pytest.raises(DataFormatError) as caught:
        load_test(directory)
    message = str(caught.value)
    for fragment in expected_fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"


def test_missing_and_non_directory_paths(tmp_path):
    with pytest.raises(DataFormatError, match="does not exist"):
        load_test(tmp_path / "nowhere")
    (tmp_path / "file").write_text("x")
    with pytest.raises(DataFormatError, match="is not a directory"):
        load_test(tmp_path / "file")


def test_all_missing_keys_are_listed(make_test_dir):
    directory, _ = make_test_dir()
    (directory / "test.json").write_text("{}")
    message = str(pytest.raises(DataFormatError, load_test, directory).value)
    assert "missing required key 'specimen_diameter_m'" in message
    assert "transmitted_gauge_distance_m" in message


def test_byte_order_mark_and_trailing_blank_lines_are_accepted(make_test_dir):
    directory, _ = make_test_dir()
    path = directory / "gauges.csv"
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes().replace(b"\n", b"\r\n") + b"\r\n\r\n")
    assert load_test(directory).time_s.size > 100


# --------------------------------------------------------------------------- test sets


def test_directory_of_tests_is_loaded_sorted_and_unrelated_folders_are_skipped(make_test_dir,
                                                                               tmp_path):
    make_test_dir("set/rate_b", strain_rate_per_s=30.0)
    make_test_dir("set/rate_a", strain_rate_per_s=50.0)
    (tmp_path / "set" / "plots").mkdir()
    test_set = load_test_set(tmp_path / "set")
    assert [t.name for t in test_set.tests] == ["rate_a", "rate_b"]
    assert test_set.summary is None


def test_summary_only_set(tmp_path):
    (tmp_path / "tests.csv").write_text(
        "strain_rate_per_s,peak_stress_MPa,label\n13.48,230.85,a\n53.61,498.14,b\n")
    test_set = load_test_set(tmp_path)
    assert test_set.tests == []
    np.testing.assert_array_equal(test_set.summary.strain_rate_per_s, [13.48, 53.61])
    np.testing.assert_array_equal(test_set.summary.peak_stress_MPa, [230.85, 498.14])


def test_set_with_both_parts_and_summary_round_trip(make_test_dir, tmp_path):
    make_test_dir("set/one")
    write_summary(tmp_path / "set" / "tests.csv", [20.0, 40.0], [300.0, 400.0])
    test_set = load_test_set(tmp_path / "set")
    assert len(test_set.tests) == 1
    np.testing.assert_allclose(test_set.summary.peak_stress_MPa, [300.0, 400.0])


def test_empty_set_and_half_test_in_set_are_rejected(make_test_dir, tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(DataFormatError, match="no test directories and no tests.csv"):
        load_test_set(tmp_path / "empty")
    directory, _ = make_test_dir("set/broken")
    (directory / "gauges.csv").unlink()
    with pytest.raises(DataFormatError, match=r"broken/gauges\.csv: missing file"):
        load_test_set(tmp_path / "set")


def test_single_test_is_not_a_set(make_test_dir):
    directory, _ = make_test_dir()
    with pytest.raises(DataFormatError, match="single test directory"):
        load_test_set(directory)


@pytest.mark.parametrize("content, fragments", [
    ("strain_rate_per_s,peak_MPa\n10,200\n", ["tests.csv", "missing column 'peak_stress_MPa'"]),
    ("strain_rate_per_s,peak_stress_MPa\n10,200\n20,x\n", ["line 3", "not a number"]),
    ("strain_rate_per_s,peak_stress_MPa\n10,200\n-5,300\n", ["line 3", "must be positive"]),
    ("strain_rate_per_s,peak_stress_MPa\n10,nan\n", ["line 2", "NaN"]),
])
def test_malformed_summary(tmp_path, content, fragments):
    (tmp_path / "tests.csv").write_text(content)
    message = str(pytest.raises(DataFormatError, load_summary, tmp_path / "tests.csv").value)
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"


# --------------------------------------------------------------------------- the two bars


def test_each_bar_has_its_own_properties(make_test_dir):
    directory, _ = make_test_dir()
    _edit_json(directory, bar_youngs_modulus_Pa=_DELETE, incident_bar_youngs_modulus_Pa=200e9,
               transmitted_bar_youngs_modulus_Pa=70e9, transmitted_bar_density_kg_m3=2700.0,
               bar_poisson_ratio=0.29, transmitted_bar_poisson_ratio=0.33)
    setup = load_test(directory).setup
    incident, transmitted = setup.incident_bar, setup.transmitted_bar
    assert (incident.youngs_modulus_Pa, incident.density_kg_m3, incident.poisson_ratio) == \
        (200e9, 7850.0, 0.29)
    assert (transmitted.youngs_modulus_Pa, transmitted.density_kg_m3, transmitted.diameter_m,
            transmitted.poisson_ratio) == (70e9, 2700.0, 0.019, 0.33)
    assert transmitted.wave_speed_m_s == pytest.approx((70e9 / 2700.0) ** 0.5)
    # without bar_youngs_modulus_Pa the shared field holds the incident bar's
    assert setup.bar_youngs_modulus_Pa == 200e9
    written = setup.to_json_dict()
    assert written["transmitted_bar_density_kg_m3"] == 2700.0
    assert "incident_bar_density_kg_m3" not in written
