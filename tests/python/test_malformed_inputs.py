"""A generated set of malformed inputs of the CLI (issue 17): every key of test.json, every
column of gauges.csv and of tests.csv, each with a wrong type, a wrong unit, NaN, inf, an
empty value and given twice. Every case must end with exit status 2 and one line on stderr
that names the key or column (and, for a wrong unit, the unit expected), before any
simulation. The counts of cases and outcomes are printed at the end of the test session
(conftest.py)."""

import json
import math

import pytest

from peri_shpb import cli
from peri_shpb.data import GAUGE_COLUMNS, SUMMARY_COLUMNS

OUTCOMES = []          # (case, outcome), read by conftest.pytest_terminal_summary

BAR = ("youngs_modulus_Pa", "density_kg_m3", "diameter_m", "poisson_ratio")
KEYS = ("specimen_diameter_m", "specimen_thickness_m", "bar_youngs_modulus_Pa",
        "bar_density_kg_m3", "bar_diameter_m", "incident_gauge_distance_m",
        "transmitted_gauge_distance_m", "strain_rate_per_s", "bar_poisson_ratio") + tuple(
    f"{bar}_{prop}" for bar in ("incident_bar", "transmitted_bar") for prop in BAR)


def wrong_unit(key):
    """(factor, unit expected in the message): the value as a common wrong unit gives it."""
    if key.endswith("_m"):
        return 1e3, " m "                     # mm given for m
    if key.endswith("_Pa"):
        return 1e-9, " Pa "                   # GPa given for Pa
    if key.endswith("_kg_m3"):
        return 1e-3, "kg/m^3"                 # g/cm^3 given for kg/m^3
    if key.endswith("_per_s"):
        return 1e-6, "1/s"                    # 1/us given for 1/s
    return 100.0, "between -1 and 0.5"        # a Poisson's ratio in percent


# the base value of each key in the synthetic test (for the overrides: the bar's)
BASE = {"specimen_diameter_m": 0.010, "specimen_thickness_m": 0.005,
        "bar_youngs_modulus_Pa": 190e9, "bar_density_kg_m3": 7850.0, "bar_diameter_m": 0.019,
        "incident_gauge_distance_m": 0.6, "transmitted_gauge_distance_m": 0.3,
        "strain_rate_per_s": 50.0, "bar_poisson_ratio": 0.29}
for _bar in ("incident_bar", "transmitted_bar"):
    for _prop in BAR:
        BASE[f"{_bar}_{_prop}"] = BASE.get(f"bar_{_prop}", 0.29)

KINDS = ("wrong type", "wrong unit", "NaN", "inf", "empty", "duplicated")


def json_text(values: dict, key: str, kind: str) -> str:
    """test.json with `key` spoiled as `kind` (the JSON text, so NaN and duplicates can be
    written)."""
    others = {k: v for k, v in values.items() if k != key}
    body = [f"{json.dumps(k)}: {json.dumps(v)}" for k, v in others.items()]
    spoiled = {"wrong type": json.dumps("0.01 m"),
               "wrong unit": repr(BASE[key] * wrong_unit(key)[0]),
               "NaN": "NaN", "inf": "Infinity", "empty": '""'}.get(kind)
    if kind == "duplicated":
        body += [f"{json.dumps(key)}: {BASE[key]!r}", f"{json.dumps(key)}: {BASE[key]!r}"]
    else:
        body.append(f"{json.dumps(key)}: {spoiled}")
    return "{\n  " + ",\n  ".join(body) + "\n}\n"


def expected_fragments(name, kind):
    fragments = [f"'{name}'"]
    if kind == "wrong unit":
        fragments.append(wrong_unit(name)[1].strip() if name in BASE else "")
    return [f for f in fragments if f]


def check(case, code, stderr, fragments):
    lines = stderr.strip().splitlines()
    ok = code == 2 and len(lines) == 1 and lines[0].startswith("peri-shpb: error: ") and \
        all(f in lines[0] for f in fragments)
    OUTCOMES.append((case, "refused, exit 2, named" if ok else
                     f"NOT handled (exit {code}): {stderr.strip()[:200]}"))
    assert ok, (case, code, stderr)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("key", KEYS)
def test_test_json_key(make_test_dir, capsys, key, kind):
    directory, _ = make_test_dir()
    values = json.loads((directory / "test.json").read_text())
    values.setdefault(key, BASE[key])
    (directory / "test.json").write_text(json_text(values, key, kind))
    code = cli.main(["reduce", str(directory)])
    check(f"test.json {key}: {kind}", code, capsys.readouterr().err,
          expected_fragments(key, kind))


def spoil_csv(path, column, kind, header_line=1):
    lines = path.read_text().splitlines()
    header = lines[header_line - 1].split(",")
    k = header.index(column)
    if kind == "duplicated":
        other = (k + 1) % len(header)
        header[other] = column
        lines[header_line - 1] = ",".join(header)
    elif kind == "wrong unit":
        for n in range(header_line, len(lines)):
            cells = lines[n].split(",")
            cells[k] = repr(float(cells[k]) * (1e6 if column != "peak_stress_MPa" else 1e6))
            lines[n] = ",".join(cells)
    else:
        n = min(header_line + 5, len(lines) - 1)
        cells = lines[n].split(",")
        cells[k] = {"wrong type": "1.2.3", "NaN": "nan", "inf": "inf", "empty": ""}[kind]
        lines[n] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")


GAUGE_UNITS = {"time_s": "time is in s", "incident_bar_strain": "strain is in m/m",
               "transmitted_bar_strain": "strain is in m/m", "specimen_strain": "strain is in m/m"}


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("column", GAUGE_COLUMNS)
def test_gauges_csv_column(make_test_dir, capsys, column, kind):
    directory, _ = make_test_dir()
    spoil_csv(directory / "gauges.csv", column, kind)
    code = cli.main(["reduce", str(directory)])
    fragments = [column if kind == "duplicated" else f"'{column}'"]
    if kind == "wrong unit":
        fragments.append(GAUGE_UNITS[column])
    check(f"gauges.csv {column}: {kind}", code, capsys.readouterr().err, fragments)


SUMMARY_UNITS = {"strain_rate_per_s": "1/s", "peak_stress_MPa": "MPa"}


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("column", SUMMARY_COLUMNS)
def test_tests_csv_column(tmp_path, capsys, column, kind):
    """study reads tests.csv before any run: a bad table never starts LAMMPS."""
    data = tmp_path / "tests.csv"
    data.write_text("strain_rate_per_s,peak_stress_MPa\n13.48,230.85\n24.47,267.48\n"
                    "35.17,382.16\n45.17,410.25\n53.61,498.14\n")
    spoil_csv(data, column, kind)
    code = cli.main(["study", "--data", str(data), "--out", str(tmp_path / "out")])
    fragments = [column if kind == "duplicated" else f"'{column}'"]
    if kind == "wrong unit":
        fragments.append(SUMMARY_UNITS[column])
    check(f"tests.csv {column}: {kind}", code, capsys.readouterr().err, fragments)
    assert not (tmp_path / "out").exists()


def test_the_set_covers_every_key_and_column():
    assert len(KEYS) == 17 and len(KINDS) == 6
    assert math.prod((len(KEYS) + len(GAUGE_COLUMNS) + len(SUMMARY_COLUMNS), len(KINDS))) == 138
