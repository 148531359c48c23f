"""Reading, validating and writing the measured-data format (see doc/data_format.rst).

A *test* is a directory with ``gauges.csv`` (three raw gauge signals, in strain or in
volts) and ``test.json`` (geometry, bar properties and, for records in volts, the bridge
settings). A *test set* is a directory of test
directories and/or a summary ``tests.csv``. Every problem is reported as a
DataFormatError whose message names the file and the offending key, column or line,
because these files are typed by hand or exported from oscilloscopes and the user must
be able to find the mistake without reading this code.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional, Tuple

import numpy as np

from . import jsonio
from .errors import DataFormatError

GAUGES_FILE = "gauges.csv"
TEST_FILE = "test.json"
SUMMARY_FILE = "tests.csv"

GAUGE_COLUMNS = ("time_s", "incident_bar_strain", "transmitted_bar_strain", "specimen_strain")
# The gauges, as they are named in gauges.csv columns and test.json keys.
GAUGES = ("incident_bar", "transmitted_bar", "specimen")
# A gauge column holds strain (<gauge>_strain) or the bridge output in volts (<gauge>_V).
UNIT_SUFFIXES = {"strain": "strain", "V": "V"}
SUMMARY_COLUMNS = ("strain_rate_per_s", "peak_stress_MPa")

# Keys of test.json that must be strictly positive (sizes and material constants).
POSITIVE_KEYS = (
    "specimen_diameter_m",
    "specimen_thickness_m",
    "bar_youngs_modulus_Pa",
    "bar_density_kg_m3",
    "bar_diameter_m",
)
# Gauge-to-specimen distances may be zero (gauge at the bar end) but not negative.
NON_NEGATIVE_KEYS = ("incident_gauge_distance_m", "transmitted_gauge_distance_m")
REQUIRED_KEYS = POSITIVE_KEYS + NON_NEGATIVE_KEYS
# specimen_flat_angle_deg: the loading angle 2 alpha of a flattened disc (two flats cut across
# the loading axis); absent or 0 for the plain disc
OPTIONAL_KEYS = ("strain_rate_per_s", "specimen_flat_angle_deg")

# Bar properties: bar_<property> holds for both bars unless incident_bar_<property> or
# transmitted_bar_<property> overrides it for one. bar_<property> may be left out when both
# overrides are given. Poisson's ratio is optional (needed by the dispersion correction and
# the full bridge).
BAR_PROPERTIES = ("youngs_modulus_Pa", "density_kg_m3", "diameter_m")
BAR_OPTIONAL_PROPERTIES = ("poisson_ratio",)
BAR_OVERRIDE_KEYS = tuple(f"{bar}_{prop}" for bar in ("incident_bar", "transmitted_bar")
                          for prop in BAR_PROPERTIES + BAR_OPTIONAL_PROPERTIES)

# Bridge settings of gauges recorded in volts: common keys, and per-gauge objects
# "<gauge>_gauge" with the same keys that override them for one gauge.
BRIDGE_KEYS = ("gauge_factor", "bridge", "excitation_V", "gain", "poisson_ratio")
BRIDGES = ("quarter", "half", "full")

# Fewer samples than this cannot hold a pulse, a baseline and a fit window.
MIN_GAUGE_ROWS = 8

# What an SHPB test can plausibly hold, per test.json key: (lowest, highest, unit). A value
# outside is refused with its key, its value and the unit expected, because a number in the
# wrong unit (a diameter in mm, a modulus in GPa) otherwise reduces to a result off by
# powers of ten. Gauge distances may be 0 (a gauge at the bar end); the others are > 0.
_BAR_RANGES = {"youngs_modulus_Pa": (1e8, 1.5e12, "Pa"),
               "density_kg_m3": (500.0, 25000.0, "kg/m^3"),
               "diameter_m": (1e-3, 0.3, "m")}
RANGES = {
    "specimen_diameter_m": (1e-3, 0.2, "m"),
    "specimen_thickness_m": (1e-4, 0.2, "m"),
    "incident_gauge_distance_m": (0.0, 20.0, "m"),
    "transmitted_gauge_distance_m": (0.0, 20.0, "m"),
    "strain_rate_per_s": (1e-2, 1e5, "1/s"),
    "specimen_flat_angle_deg": (0.0, 60.0, "degrees (the loading angle 2 alpha of the flats)"),
    **{f"{bar}{prop}": limits for bar in ("bar_", "incident_bar_", "transmitted_bar_")
       for prop, limits in _BAR_RANGES.items()},
    # bridge settings; the gain is checked on its magnitude (it may invert the signal)
    "gauge_factor": (0.1, 500.0, "(dimensionless; 2 for a metal-foil gauge)"),
    "excitation_V": (1e-3, 100.0, "V"),
    "gain": (1e-3, 1e6, "(dimensionless, V/V)"),
}
# tests.csv columns
SUMMARY_RANGES = {"strain_rate_per_s": (1e-2, 1e5, "1/s"), "peak_stress_MPa": (1e-2, 1e5, "MPa")}
# gauges.csv: strain is m/m. A bar stays elastic (steel yields near 0.5%); a specimen gauge
# may read a large strain once a crack crosses it, but not 100%. The time step between
# samples: 0.1 ns to 0.1 ms.
STRAIN_LIMITS = {"incident_bar": 0.1, "transmitted_bar": 0.1, "specimen": 1.0}
SAMPLE_INTERVAL_RANGE = (1e-10, 1e-4)
# the same quantity in another unit, for the hint of a refusal: (factor to the unit, name)
_OTHER_UNITS = {"m": ((1e-3, "mm"), (1e-2, "cm")), "Pa": ((1e9, "GPa"), (1e6, "MPa")),
                "kg/m^3": ((1e3, "g/cm^3"),), "MPa": ((1e-6, "Pa"), (1e3, "GPa")),
                "1/s": ()}


def _range_hint(value: float, lo: float, hi: float, unit: str) -> str:
    for factor, name in _OTHER_UNITS.get(unit, ()):
        if lo <= value * factor <= hi:
            return f" ({value:g} looks like {name}: that is {value * factor:g} {unit})"
    return ""


def check_range(where: str, name: str, value: float, limits: tuple,
                magnitude: bool = False) -> float:
    """`value` (its magnitude with `magnitude`) within `limits` = (lo, hi, unit), else a
    DataFormatError naming it."""
    lo, hi, unit = limits
    if not lo <= (abs(value) if magnitude else value) <= hi:
        raise DataFormatError(f"{where}: {name} is {value:g}, outside {lo:g} to {hi:g} {unit} "
                              f"for an SHPB test{_range_hint(value, lo, hi, unit)}")
    return value


@dataclass(frozen=True)
class BarProperties:
    """One bar: Young's modulus, density, diameter and (optionally) Poisson's ratio, SI."""

    youngs_modulus_Pa: float
    density_kg_m3: float
    diameter_m: float
    poisson_ratio: Optional[float] = None

    @property
    def wave_speed_m_s(self) -> float:
        return math.sqrt(self.youngs_modulus_Pa / self.density_kg_m3)

    @property
    def area_m2(self) -> float:
        return math.pi * self.diameter_m ** 2 / 4.0

    @property
    def axial_stiffness_N(self) -> float:
        return self.area_m2 * self.youngs_modulus_Pa


@dataclass(frozen=True)
class BridgeSettings:
    """How a gauge recorded in volts turns into strain (see bridge_strain)."""

    gauge_factor: float
    bridge: str                      # "quarter", "half" or "full"
    excitation_V: float
    gain: float = 1.0                # amplifier gain; negative if it inverts the signal
    poisson_ratio: Optional[float] = None   # of the gauged material, for the full bridge

    def to_json_dict(self) -> dict:
        values = {key: getattr(self, key) for key in BRIDGE_KEYS}
        return {key: value for key, value in values.items() if value is not None}


def bridge_strain(volts, settings: BridgeSettings) -> np.ndarray:
    """Strain (tension positive) from a Wheatstone bridge's output, exactly (no small-strain
    linearisation), with V_r = V / (gain excitation) and x = gauge_factor * strain:

    quarter (one active axial gauge):                   V_r = x / (4 + 2x)
    half (two axial gauges in opposite arms, e.g. diametrically opposite on the bar, which
          cancels bending):                             V_r = x / (2 + x)
    full (two axial gauges in opposite arms and two transverse, Poisson, gauges in the
          other two):                                   V_r = x (1 + nu) / (2 + x (1 - nu))
    """
    vr = np.asarray(volts, dtype=float) / (settings.gain * settings.excitation_V)
    gf = settings.gauge_factor
    if settings.bridge == "quarter":
        numerator, denominator = 4.0 * vr, gf * (1.0 - 2.0 * vr)
    elif settings.bridge == "half":
        numerator, denominator = 2.0 * vr, gf * (1.0 - vr)
    else:
        nu = settings.poisson_ratio
        numerator, denominator = 2.0 * vr, gf * ((1.0 + nu) - vr * (1.0 - nu))
    if np.any(denominator <= 0.0):
        worst = float(np.max(np.abs(volts)))
        raise DataFormatError(f"a reading of {worst:g} V is beyond what a {settings.bridge} "
                              f"bridge excited at {settings.excitation_V:g} V with gain "
                              f"{settings.gain:g} can output: check excitation_V and gain")
    return numerator / denominator


def bridge_volts(strain, settings: BridgeSettings) -> np.ndarray:
    """The bridge output (V) for a strain: the inverse of bridge_strain."""
    x = settings.gauge_factor * np.asarray(strain, dtype=float)
    if settings.bridge == "quarter":
        vr = x / (4.0 + 2.0 * x)
    elif settings.bridge == "half":
        vr = x / (2.0 + x)
    else:
        nu = settings.poisson_ratio
        vr = x * (1.0 + nu) / (2.0 + x * (1.0 - nu))
    return vr * settings.gain * settings.excitation_V


@dataclass(frozen=True)
class TestSetup:
    """Contents of test.json, SI units.

    bar_* are the properties of both bars; incident_bar_* / transmitted_bar_* (None: same as
    bar_*) override them for one bar. Use ``incident_bar`` and ``transmitted_bar``.
    ``bridges`` holds, per gauge (GAUGES order), the bridge settings of a gauge recorded in
    volts, or None.
    """

    specimen_diameter_m: float
    specimen_thickness_m: float
    bar_youngs_modulus_Pa: float
    bar_density_kg_m3: float
    bar_diameter_m: float
    incident_gauge_distance_m: float
    transmitted_gauge_distance_m: float
    strain_rate_per_s: Optional[float] = None
    specimen_flat_angle_deg: Optional[float] = None
    bar_poisson_ratio: Optional[float] = None
    incident_bar_youngs_modulus_Pa: Optional[float] = None
    incident_bar_density_kg_m3: Optional[float] = None
    incident_bar_diameter_m: Optional[float] = None
    incident_bar_poisson_ratio: Optional[float] = None
    transmitted_bar_youngs_modulus_Pa: Optional[float] = None
    transmitted_bar_density_kg_m3: Optional[float] = None
    transmitted_bar_diameter_m: Optional[float] = None
    transmitted_bar_poisson_ratio: Optional[float] = None
    bridges: Tuple[Optional[BridgeSettings], ...] = (None, None, None)

    def _bar(self, which: str) -> BarProperties:
        values = {}
        for prop in BAR_PROPERTIES + BAR_OPTIONAL_PROPERTIES:
            own = getattr(self, f"{which}_{prop}")
            values[prop] = own if own is not None else getattr(self, f"bar_{prop}")
        return BarProperties(**values)

    @property
    def incident_bar(self) -> BarProperties:
        return self._bar("incident_bar")

    @property
    def transmitted_bar(self) -> BarProperties:
        return self._bar("transmitted_bar")

    def to_json_dict(self) -> dict:
        values = {key: getattr(self, key) for key in REQUIRED_KEYS}
        for key in OPTIONAL_KEYS + ("bar_poisson_ratio",) + BAR_OVERRIDE_KEYS:
            if getattr(self, key) is not None:
                values[key] = getattr(self, key)
        for gauge, settings in zip(GAUGES, self.bridges):
            if settings is not None:
                values[f"{gauge}_gauge"] = settings.to_json_dict()
        return values


@dataclass
class ShpbTest:
    """One test: the raw gauge signals (tension positive) and its setup."""

    setup: TestSetup
    time_s: np.ndarray
    incident_bar_strain: np.ndarray
    transmitted_bar_strain: np.ndarray
    specimen_strain: np.ndarray
    path: Optional[Path] = None
    signal_units: Tuple[str, ...] = ("strain", "strain", "strain")   # as in gauges.csv

    @property
    def name(self) -> str:
        return self.path.name if self.path is not None else "<in memory>"


@dataclass
class TestSummary:
    """Rows of a tests.csv: one (strain rate, peak stress) point per test."""

    strain_rate_per_s: np.ndarray
    peak_stress_MPa: np.ndarray
    path: Optional[Path] = None


@dataclass
class TestSet:
    """A directory of tests and/or a tests.csv summary; either part may be absent."""

    tests: list = field(default_factory=list)
    summary: Optional[TestSummary] = None
    path: Optional[Path] = None


# --------------------------------------------------------------------------- test.json


def _number(json_path: Path, key: str, value, kind: str = "any", where: str = "") -> float:
    """A test.json number, checked: kind is positive, non-negative, nonzero, poisson or any."""
    name = f"'{key}'" + (f" of '{where}'" if where else "")
    # bool is an int subclass in Python; "true" is never a length.
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DataFormatError(f"{json_path}: key {name} must be a number, got {value!r}")
    try:
        value = float(value)
    except OverflowError:
        raise DataFormatError(f"{json_path}: key {name} is an integer of {len(str(value))} "
                              "digits, too large for any quantity of a test") from None
    if not math.isfinite(value):
        raise DataFormatError(f"{json_path}: key {name} must be finite, got {value!r}")
    if kind == "non-negative" and value < 0.0:
        raise DataFormatError(f"{json_path}: key {name} must not be negative, got {value!r}")
    if kind == "positive" and value <= 0.0:
        raise DataFormatError(f"{json_path}: key {name} must be positive, got {value!r}")
    if kind == "nonzero" and value == 0.0:
        raise DataFormatError(f"{json_path}: key {name} must not be zero, got {value!r}")
    if kind == "poisson" and not -1.0 < value < 0.5:
        raise DataFormatError(f"{json_path}: key {name} is a Poisson's ratio, between -1 and "
                              f"0.5 (exclusive), got {value!r}")
    if key in RANGES:
        check_range(str(json_path), f"key {name}", value, RANGES[key], magnitude=key == "gain")
    return value


def _refuse_duplicates(pairs):
    keys = [key for key, _ in pairs]
    repeated = next((key for k, key in enumerate(keys) if key in keys[:k]), None)
    if repeated is not None:
        raise _DuplicateKey(repeated)
    return dict(pairs)


class _DuplicateKey(Exception):
    pass


def read_json(json_path: Path):
    """A JSON file as the format defines it: UTF-8, strict JSON, no key twice in an object;
    every problem (including a huge integer or deep nesting) a DataFormatError naming the
    file."""
    try:
        text = Path(json_path).read_text(encoding="utf-8")
    except OSError as err:
        raise DataFormatError(f"{json_path}: cannot read ({err.strerror})") from None
    except UnicodeDecodeError as err:
        raise DataFormatError(f"{json_path}: not UTF-8 text (byte {err.object[err.start]:#04x} "
                              f"at offset {err.start})") from None
    try:
        return json.loads(text, object_pairs_hook=_refuse_duplicates)
    except json.JSONDecodeError as err:
        raise DataFormatError(
            f"{json_path}: invalid JSON at line {err.lineno} column {err.colno}: {err.msg}"
        ) from None
    except _DuplicateKey as err:
        raise DataFormatError(f"{json_path}: key '{err.args[0]}' is given twice (one value "
                              "per key)") from None
    except RecursionError:
        raise DataFormatError(f"{json_path}: nested too deeply to be a test.json") from None
    except ValueError:              # an integer beyond Python's digit limit
        raise DataFormatError(f"{json_path}: a number has more than 4300 digits, more than "
                              "any quantity of a test needs") from None


def _bridge_values(json_path: Path, raw: dict, where: str = "") -> dict:
    """The bridge keys present in ``raw`` (test.json or one '<gauge>_gauge' object), checked."""
    values = {}
    for key in BRIDGE_KEYS:
        if key not in raw or raw[key] is None:
            continue
        if key == "bridge":
            if raw[key] not in BRIDGES:
                name = "'bridge'" + (f" of '{where}'" if where else "")
                raise DataFormatError(f"{json_path}: key {name} must be one of "
                                      f"{', '.join(BRIDGES)}, got {raw[key]!r}")
            values[key] = raw[key]
        else:
            kind = {"gain": "nonzero", "poisson_ratio": "poisson"}.get(key, "positive")
            values[key] = _number(json_path, key, raw[key], kind, where)
    return values


def _read_setup(json_path: Path):
    """(TestSetup without bridges, the bridge keys given for each gauge)."""
    raw = read_json(json_path)
    if not isinstance(raw, dict):
        raise DataFormatError(f"{json_path}: must hold a JSON object of key: value pairs")

    def overridden(key):      # bar_<prop> may go when both bars give their own
        prop = key[len("bar_"):]
        return key.startswith("bar_") and all(
            raw.get(f"{bar}_{prop}") is not None for bar in ("incident_bar", "transmitted_bar"))

    missing = [key for key in REQUIRED_KEYS if key not in raw and not overridden(key)]
    if missing:
        also = f" (also missing: {', '.join(missing[1:])})" if missing[1:] else ""
        first = missing[0]
        alternative = (f" (or both 'incident_{first}' and 'transmitted_{first}')"
                       if first.startswith("bar_") else "")
        raise DataFormatError(f"{json_path}: missing required key '{first}'{alternative}{also}")

    values = {}
    for key in REQUIRED_KEYS + OPTIONAL_KEYS + ("bar_poisson_ratio",) + BAR_OVERRIDE_KEYS:
        if key not in raw or (key not in REQUIRED_KEYS and raw[key] is None):
            continue
        if key in NON_NEGATIVE_KEYS or key == "specimen_flat_angle_deg":
            kind = "non-negative"
        elif key.endswith("poisson_ratio"):
            kind = "poisson"
        elif key in POSITIVE_KEYS or key in BAR_OVERRIDE_KEYS:
            kind = "positive"
        else:
            kind = "any"
        values[key] = _number(json_path, key, raw[key], kind)
    for prop in BAR_PROPERTIES:
        values.setdefault(f"bar_{prop}", values.get(f"incident_bar_{prop}"))

    common = _bridge_values(json_path, raw)
    bridges = []
    for gauge in GAUGES:
        own = raw.get(f"{gauge}_gauge")
        if own is None:
            bridges.append(dict(common))
            continue
        if not isinstance(own, dict):
            raise DataFormatError(f"{json_path}: key '{gauge}_gauge' must be an object of "
                                  f"bridge settings ({', '.join(BRIDGE_KEYS)}), got {own!r}")
        unknown = sorted(set(own) - set(BRIDGE_KEYS))
        if unknown:
            raise DataFormatError(f"{json_path}: unknown key '{unknown[0]}' in '{gauge}_gauge' "
                                  f"(expected {', '.join(BRIDGE_KEYS)})")
        bridges.append({**common, **_bridge_values(json_path, own, f"{gauge}_gauge")})
    return TestSetup(**values), bridges


def _bridge_settings(json_path: Path, setup: TestSetup, given: list, units: tuple) -> tuple:
    """BridgeSettings for each gauge recorded in volts (None for the others)."""
    if "V" not in units and any(given):
        key = next(k for k in BRIDGE_KEYS if any(k in g for g in given))
        raise DataFormatError(f"{json_path}: key '{key}' is a bridge setting, but "
                              f"{GAUGES_FILE} records no gauge in volts (no *_V column)")
    settings = []
    for gauge, unit, values in zip(GAUGES, units, given):
        if unit != "V":
            settings.append(None)
            continue
        for key in ("gauge_factor", "bridge", "excitation_V"):
            if key not in values:
                raise DataFormatError(
                    f"{json_path}: missing key '{key}' for the {gauge} gauge, which "
                    f"{GAUGES_FILE} records in volts (column '{gauge}_V'); give it at the top "
                    f"level or in '{gauge}_gauge'")
        values = dict(values)
        if values["bridge"] == "full" and values.get("poisson_ratio") is None:
            bar_nu = (getattr(setup, gauge).poisson_ratio if gauge != "specimen" else None)
            if bar_nu is None:
                hint = ("the bar's 'bar_poisson_ratio' or " if gauge != "specimen" else "")
                raise DataFormatError(
                    f"{json_path}: the full bridge of the {gauge} gauge needs a Poisson's "
                    f"ratio for its transverse arms: give {hint}'poisson_ratio' in "
                    f"'{gauge}_gauge'")
            values["poisson_ratio"] = bar_nu
        settings.append(BridgeSettings(**values))
    return tuple(settings)


# --------------------------------------------------------------------------- CSV tables


def _read_csv_table(csv_path: Path, required: tuple, exact_header: bool) -> dict:
    """Return {column: float array} for the required columns of a numeric CSV file.

    Line numbers in messages are 1-based file lines (the header is line 1) so that
    they match what an editor shows.
    """
    try:
        with open(csv_path, newline="", encoding="utf-8-sig") as handle:  # -sig: drop a BOM
            rows = [(line_no, row) for line_no, row in enumerate(csv.reader(handle), start=1)]
    except OSError as err:
        raise DataFormatError(f"{csv_path}: cannot read ({err.strerror})") from None
    except (csv.Error, UnicodeDecodeError) as err:
        raise DataFormatError(f"{csv_path}: not a readable CSV file ({err})") from None

    # Blank lines (often a trailing newline pair) carry no data.
    rows = [(line_no, row) for line_no, row in rows if any(cell.strip() for cell in row)]
    if not rows:
        raise DataFormatError(f"{csv_path}: file is empty (expected header {','.join(required)})")

    header_line, header = rows[0]
    header = [cell.strip() for cell in header]
    twice = next((c for k, c in enumerate(header) if c in header[:k]), None)
    if twice is not None:
        raise DataFormatError(f"{csv_path}: line {header_line}: column '{twice}' is named twice "
                              f"in the header '{','.join(header)}'")
    if exact_header and tuple(header) != required:
        raise DataFormatError(
            f"{csv_path}: line {header_line}: header must be exactly '{','.join(required)}', "
            f"found '{','.join(header)}'"
        )
    for column in required:
        if column not in header:
            raise DataFormatError(f"{csv_path}: line {header_line}: missing column '{column}' "
                                  f"(header is '{','.join(header)}')")

    data_rows = rows[1:]
    if not data_rows:
        raise DataFormatError(f"{csv_path}: no data rows after the header")
    for line_no, row in data_rows:
        if len(row) != len(header):
            raise DataFormatError(
                f"{csv_path}: line {line_no}: expected {len(header)} values, found {len(row)}"
            )

    cells = np.array([row for _, row in data_rows], dtype=object)
    line_numbers = np.array([line_no for line_no, _ in data_rows])
    table = {}
    for column in required:
        col = header.index(column)
        try:
            values = cells[:, col].astype(float)
        except ValueError:
            values = _locate_bad_cell(csv_path, cells[:, col], line_numbers, column)
        bad = ~np.isfinite(values)
        if bad.any():
            first = int(np.argmax(bad))
            raise DataFormatError(
                f"{csv_path}: line {line_numbers[first]}: column '{column}' is "
                f"{cells[first, col].strip()!r}; NaN and infinite values are not allowed"
            )
        table[column] = values
    table["_line_numbers"] = line_numbers
    return table


def _locate_bad_cell(csv_path, column_cells, line_numbers, column):
    """Slow path, only taken on error: find the first cell that is not a number."""
    for cell, line_no in zip(column_cells, line_numbers):
        try:
            float(cell)
        except ValueError:
            raise DataFormatError(
                f"{csv_path}: line {line_no}: column '{column}' is not a number: {cell.strip()!r}"
            ) from None
    raise AssertionError("astype(float) failed but every cell parses")  # pragma: no cover


def _gauge_units(csv_path: Path) -> tuple:
    """Each gauge's unit ('strain' or 'V') from the header of gauges.csv."""
    try:
        with open(csv_path, newline="", encoding="utf-8-sig") as handle:
            header = next((row for row in csv.reader(handle) if any(c.strip() for c in row)),
                          None)
    except OSError as err:
        raise DataFormatError(f"{csv_path}: cannot read ({err.strerror})") from None
    except (csv.Error, UnicodeDecodeError) as err:
        raise DataFormatError(f"{csv_path}: not a readable CSV file ({err})") from None
    if header is None:
        raise DataFormatError(f"{csv_path}: file is empty (expected header "
                              f"{','.join(GAUGE_COLUMNS)})")
    header = [cell.strip() for cell in header]
    units = []
    for position, gauge in enumerate(GAUGES, start=1):
        cell = header[position] if position < len(header) else ""
        unit = cell[len(gauge) + 1:] if cell.startswith(gauge + "_") else ""
        if unit not in UNIT_SUFFIXES or header[0] != "time_s" or len(header) != 4:
            raise DataFormatError(
                f"{csv_path}: line 1: header must be exactly '{','.join(GAUGE_COLUMNS)}' "
                f"(a gauge recorded in volts: <gauge>_V instead of <gauge>_strain), found "
                f"'{','.join(header)}'")
        units.append(unit)
    return tuple(units)


def _read_numeric_fast(csv_path: Path, ncolumns: int):
    """The data rows of a plain numeric CSV file with one header line, read by numpy's C
    parser (a record of millions of samples takes seconds and only the memory of its
    arrays), or None when it is not that plain (a blank or short line, a non-number, a
    non-finite value, a BOM, quotes): the careful reader then finds and names the problem."""
    try:
        with open(csv_path, "rb") as handle:
            head = handle.read(3)
        if head == b"\xef\xbb\xbf":
            return None
        with warnings.catch_warnings():      # "no data" is the careful reader's to name
            warnings.simplefilter("ignore")
            data = np.loadtxt(csv_path, delimiter=",", skiprows=1, ndmin=2, comments=None,
                              encoding="utf-8")
    except (ValueError, UnicodeDecodeError):
        return None
    if data.shape[1] != ncolumns or data.shape[0] == 0 or not np.isfinite(data).all():
        return None
    return data


def _read_gauges(csv_path: Path):
    """(table of the columns, each gauge's unit)."""
    units = _gauge_units(csv_path)
    columns = ("time_s",) + tuple(f"{g}_{u}" for g, u in zip(GAUGES, units))
    data = _read_numeric_fast(csv_path, len(columns))
    if data is not None:
        table = {name: np.ascontiguousarray(data[:, k]) for k, name in enumerate(columns)}
        del data
    else:
        table = _read_csv_table(csv_path, columns, exact_header=True)
    time = table["time_s"]
    if time.size < MIN_GAUGE_ROWS:
        raise DataFormatError(f"{csv_path}: only {time.size} data rows, at least "
                              f"{MIN_GAUGE_ROWS} are needed")
    not_increasing = np.diff(time) <= 0.0
    if not_increasing.any():
        first = int(np.argmax(not_increasing)) + 1
        # the fast reader skips no line: data row k is file line k + 2
        line_numbers = table.get("_line_numbers", np.arange(time.size) + 2)
        raise DataFormatError(
            f"{csv_path}: line {line_numbers[first]}: column 'time_s' must increase strictly "
            f"({time[first]!r} follows {time[first - 1]!r} on line {line_numbers[first - 1]})"
        )
    interval = float(np.median(np.diff(time)))
    lo, hi = SAMPLE_INTERVAL_RANGE
    if not lo <= interval <= hi:
        hint = next((f" ({interval:g} looks like {name}: {interval * f:g} s)"
                     for f, name in ((1e-6, "µs"), (1e-3, "ms"), (1e-9, "ns"))
                     if lo <= interval * f <= hi), "")
        raise DataFormatError(f"{csv_path}: column 'time_s' steps by {interval:g} between "
                              f"samples, outside {lo:g} to {hi:g} s for an SHPB record: time "
                              f"is in s{hint}")
    return table, units


def _check_strains(csv_path: Path, strains: dict, units: tuple):
    """Every gauge within STRAIN_LIMITS once in strain (m/m)."""
    for gauge, unit in zip(GAUGES, units):
        values = strains[f"{gauge}_strain"]
        worst = int(np.argmax(np.abs(values)))
        value, limit = float(values[worst]), STRAIN_LIMITS[gauge]
        if abs(value) > limit:
            hint = (f" (in microstrain? that is {value * 1e-6:g})" if abs(value) * 1e-6 <= limit
                    else f" (in percent? that is {value * 1e-2:g})"
                    if abs(value) * 1e-2 <= limit else "")
            reading = "reaches" if unit == "strain" else "converts to"
            raise DataFormatError(f"{csv_path}: column '{gauge}_{unit}' {reading} a strain of "
                                  f"{value:g} (data row {worst + 1}), beyond +-{limit:g}: "
                                  f"strain is in m/m, of order 1e-6 to 1e-1{hint}")


# --------------------------------------------------------------------------- public loaders


def _require_directory(directory, what: str) -> Path:
    path = Path(directory)
    if not path.exists():
        raise DataFormatError(f"{path}: {what} directory does not exist")
    if not path.is_dir():
        raise DataFormatError(f"{path}: is not a directory (expected a {what} directory)")
    return path


def load_test(directory) -> ShpbTest:
    """Load and validate one test directory (gauges.csv + test.json); gauges recorded in
    volts come back in strain (the bridge settings stay in ``setup.bridges``). A LAMMPS run
    directory of the decks (incident_bar.csv, transmitted_bar.csv, specimen_gauge.txt and
    log.lammps, no gauges.csv) is a test directory too (rundir.load_run)."""
    from .rundir import RUN_FILES, is_run_directory, load_run

    path = _require_directory(directory, "test")
    if not (path / GAUGES_FILE).exists() and is_run_directory(path):
        return load_run(path)
    for name in (GAUGES_FILE, TEST_FILE):
        if not (path / name).is_file():
            raise DataFormatError(f"{path / name}: missing file (a test directory needs "
                                  f"{GAUGES_FILE} and {TEST_FILE}, or a LAMMPS run's "
                                  f"{', '.join(RUN_FILES)})")
    setup, given = _read_setup(path / TEST_FILE)
    table, units = _read_gauges(path / GAUGES_FILE)
    bridges = _bridge_settings(path / TEST_FILE, setup, given, units)
    setup = dataclasses.replace(setup, bridges=bridges)
    strains = {}
    for gauge, unit, settings in zip(GAUGES, units, bridges):
        column = f"{gauge}_{unit}"
        if settings is None:
            strains[f"{gauge}_strain"] = table[column]
            continue
        try:
            strains[f"{gauge}_strain"] = bridge_strain(table[column], settings)
        except DataFormatError as err:
            raise DataFormatError(f"{path / GAUGES_FILE}: column '{column}': {err}") from None
    _check_strains(path / GAUGES_FILE, strains, units)
    return ShpbTest(setup=setup, time_s=table["time_s"], path=path, signal_units=units,
                    incident_bar_strain=strains["incident_bar_strain"],
                    transmitted_bar_strain=strains["transmitted_bar_strain"],
                    specimen_strain=strains["specimen_strain"])


def load_summary(csv_path) -> TestSummary:
    """Load a tests.csv summary (columns strain_rate_per_s, peak_stress_MPa; others ignored)."""
    csv_path = Path(csv_path)
    if not csv_path.is_file():
        raise DataFormatError(f"{csv_path}: missing file")
    table = _read_csv_table(csv_path, SUMMARY_COLUMNS, exact_header=False)
    lines = table["_line_numbers"]
    for column in SUMMARY_COLUMNS:
        not_positive = table[column] <= 0.0
        if not_positive.any():
            first = int(np.argmax(not_positive))
            raise DataFormatError(f"{csv_path}: line {lines[first]}: column "
                                  f"'{column}' must be positive, got {table[column][first]!r}")
        for k, value in enumerate(table[column]):
            check_range(f"{csv_path}: line {lines[k]}", f"column '{column}'", float(value),
                        SUMMARY_RANGES[column])
    rows = list(zip(table["strain_rate_per_s"], table["peak_stress_MPa"]))
    for k, row in enumerate(rows):
        if row in rows[:k]:
            raise DataFormatError(f"{csv_path}: line {lines[k]} repeats line "
                                  f"{lines[rows.index(row)]} ({row[0]:g} 1/s, {row[1]:g} MPa): "
                                  "one row per test")
    return TestSummary(strain_rate_per_s=table["strain_rate_per_s"],
                       peak_stress_MPa=table["peak_stress_MPa"], path=csv_path)


# Two rows of a summary table closer than this in strain rate are at the same rate (study
# matches --rates to 0.1% too).
SAME_RATE = 1e-3


def check_summary_rates(summary: TestSummary, what: str):
    """A summary table that a rate study or a diagnosis can use: at least two rows, one row
    per strain rate (repeated tests at one rate averaged, or given as test directories).
    A DataFormatError naming the lines otherwise."""
    rates = np.asarray(summary.strain_rate_per_s, dtype=float)
    where = summary.path if summary.path is not None else SUMMARY_FILE
    if rates.size < 2:
        raise DataFormatError(f"{where}: {rates.size} row; {what} needs at least two tests "
                              "(at two strain rates)")
    order = np.argsort(rates, kind="stable")
    close = np.nonzero(np.diff(rates[order]) <= SAME_RATE * rates[order][1:])[0]
    if close.size:
        a, b = sorted((int(order[close[0]]), int(order[close[0] + 1])))
        same = int(np.sum(np.abs(rates / rates[a] - 1) <= SAME_RATE))
        raise DataFormatError(
            f"{where}: lines {a + 2} and {b + 2} are both at {rates[a]:g} 1/s ({same} rows at "
            f"that rate): {what} takes one row per strain rate; average repeated tests into "
            "one row, or give them as test directories")


def is_test_directory(path: Path) -> bool:
    """A sub-directory counts as a test as soon as it holds either test file.

    Holding only one of them is then an error (reported by load_test) rather than a
    reason to skip it silently, so a half-copied test is never dropped from a study.
    """
    return path.is_dir() and ((path / GAUGES_FILE).exists() or (path / TEST_FILE).exists())


def test_set_contents(directory) -> tuple:
    """(test sub-directories sorted by name, the tests.csv summary or None) of a test set,
    the directories not yet loaded (a record can be hundreds of MB: load_test each in turn)."""
    path = _require_directory(directory, "test set")
    if (path / GAUGES_FILE).exists() or (path / TEST_FILE).exists():
        raise DataFormatError(f"{path}: is a single test directory, not a test set "
                              f"(a test set holds test directories and/or {SUMMARY_FILE})")
    directories = [sub for sub in sorted(path.iterdir()) if is_test_directory(sub)]
    summary = load_summary(path / SUMMARY_FILE) if (path / SUMMARY_FILE).exists() else None
    if not directories and summary is None:
        raise DataFormatError(f"{path}: no test directories and no {SUMMARY_FILE} found")
    return directories, summary


def load_test_set(directory) -> TestSet:
    """Load a test set: every test sub-directory (sorted by name) and tests.csv if present."""
    directories, summary = test_set_contents(directory)
    return TestSet(tests=[load_test(sub) for sub in directories], summary=summary,
                   path=Path(directory))


# --------------------------------------------------------------------------- writers


def write_test(directory, test: ShpbTest) -> Path:
    """Write a test in the measured-data format; the directory is created if needed. A gauge
    with bridge settings in ``test.setup.bridges`` is written in volts, as a lab records it."""
    path = Path(directory)
    path.mkdir(parents=True, exist_ok=True)
    (path / TEST_FILE).write_text(jsonio.dumps(test.setup.to_json_dict(), indent=2) + "\n",
                                  encoding="utf-8")
    header, columns = ["time_s"], [test.time_s]
    for gauge, settings in zip(GAUGES, test.setup.bridges):
        strain = getattr(test, f"{gauge}_strain")
        header.append(f"{gauge}_strain" if settings is None else f"{gauge}_V")
        columns.append(strain if settings is None else bridge_volts(strain, settings))
    # 12 significant digits: far below gauge resolution, and keeps round-trips exact
    # enough that the synthetic-data tests are limited by physics, not by formatting.
    np.savetxt(path / GAUGES_FILE, np.column_stack(columns), fmt="%.12e", delimiter=",",
               header=",".join(header), comments="")
    return path


def write_summary(csv_path, strain_rate_per_s, peak_stress_MPa) -> Path:
    """Write a tests.csv summary."""
    csv_path = Path(csv_path)
    np.savetxt(csv_path, np.column_stack([strain_rate_per_s, peak_stress_MPa]), fmt="%.10g",
               delimiter=",", header=",".join(SUMMARY_COLUMNS), comments="")
    return csv_path
