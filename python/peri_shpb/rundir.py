"""A LAMMPS run directory read as a test: what fix shpb/bar and the decks write is a test
directory, with no assembly step on disk.

A run of the decks (examples/brazil/brazil.include, examples/shpb/in.shpb) leaves

* ``incident_bar.csv``, ``transmitted_bar.csv``: fix shpb/bar's gauge records on the bar
  clock (time_s, then per gauge its strain and the waves toward and away from the
  specimen); their header names the bar (``d=``, ``rho=``, ``E=``, ``nu=``) and the gauge
  distances from the specimen;
* ``specimen_gauge.txt``: fix ave/time of the bar clock (f_inc[6]) and compute shpb/gauge;
* ``log.lammps``: where the specimen's size (the ``region ... cylinder`` the disc is made
  of) and the rate of the G_c law (``pair_style peri/pmb/rate rate constant R``) are read.

load_run turns them into the ShpbTest that gauges.csv + test.json would give: the first
gauge of each bar, every STRIDE-th bar sample, the specimen gauge interpolated onto that
clock (0 before the disc's first step).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from .data import ShpbTest, TestSetup
from .errors import DataFormatError

RUN_FILES = ("incident_bar.csv", "transmitted_bar.csv", "specimen_gauge.txt")
LOG_FILE = "log.lammps"
STRIDE = 5
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def is_run_directory(path) -> bool:
    path = Path(path)
    return path.is_dir() and all((path / name).is_file() for name in RUN_FILES)


def read_bar_record(path: Path) -> tuple[dict, np.ndarray, np.ndarray]:
    """(bar properties and first gauge distance, bar clock, strain of the first gauge) of a
    fix shpb/bar output file."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as err:
        raise DataFormatError(f"{path}: cannot read ({err})") from None
    comments = [l for l in lines if l.startswith("#")]
    body = [l for l in lines if l.strip() and not l.startswith("#")]
    bar = {}
    for key, name in (("diameter_m", "d"), ("density_kg_m3", "rho"), ("youngs_modulus_Pa", "E"),
                      ("poisson_ratio", "nu")):
        match = next((m for m in (re.search(rf"\s{name}=({_NUMBER})", c) for c in comments)
                      if m), None)
        if match:
            bar[key] = float(match.group(1))
    distance = next((m for m in (re.search(rf"gauge distances[^:]*:\s*({_NUMBER})", c)
                                 for c in comments) if m), None)
    missing = [k for k in ("diameter_m", "density_kg_m3", "youngs_modulus_Pa") if k not in bar]
    if missing or distance is None:
        what = ", ".join(missing + ([] if distance else ["gauge distances"]))
        raise DataFormatError(f"{path}: not a fix shpb/bar record (its header gives no {what})")
    bar["gauge_distance_m"] = float(distance.group(1))
    if not body or not body[0].startswith("time_s"):
        raise DataFormatError(f"{path}: no 'time_s,...' column header after the comments")
    try:
        data = np.loadtxt(body[1:], delimiter=",", ndmin=2)
    except ValueError as err:
        raise DataFormatError(f"{path}: unreadable gauge record ({err})") from None
    if data.shape[0] < 2 or data.shape[1] < 2:
        raise DataFormatError(f"{path}: holds {data.shape[0]} samples; the run wrote no record")
    return bar, data[:, 0], data[:, 1]


def specimen_size(log: str, where: Path) -> tuple[float, float]:
    """(diameter, thickness) of the disc: the last fully substituted 'region ID cylinder
    AXIS c1 c2 R lo hi' command of the log."""
    found = re.findall(rf"^region\s+\S+\s+cylinder\s+[xyz]\s+{_NUMBER}\s+{_NUMBER}\s+"
                       rf"({_NUMBER})\s+({_NUMBER})\s+({_NUMBER})\b", log, re.M)
    if not found:
        raise DataFormatError(f"{where}: no 'region ... cylinder' command with numbers: the "
                              "specimen's diameter and thickness are unknown (a run of "
                              "examples/brazil/brazil.include has them)")
    radius, lo, hi = (float(v) for v in found[-1])
    return 2.0 * radius, hi - lo


def flat_angle(log: str) -> float | None:
    """The loading angle 2 alpha (degrees) of a flattened disc: the 'flat' keyword of the
    last substituted fix shpb/bar command of the log (None: a plain disc)."""
    found = re.findall(rf"^fix\s+\S+\s+\S+\s+shpb/bar\b.*?\bflat\s+({_NUMBER})", log, re.M)
    if not found:
        return None
    value = float(found[-1])
    return value if value > 0 else None


def law_rate(log: str) -> float | None:
    """The strain rate the G_c law was evaluated at, the deck's `rate` (None if not found)."""
    found = re.findall(rf"^pair_style\s+peri/pmb/rate\b.*\brate\s+constant\s+({_NUMBER})", log,
                       re.M)
    if not found:
        return None
    value = float(found[-1])
    return value if math.isfinite(value) and value > 0 else None


def load_run(directory, rate: float | None = None, stride: int = STRIDE) -> ShpbTest:
    """The test a LAMMPS run directory holds (see the module's docstring); `rate` (1/s) is
    its nominal strain rate, by default the rate of the deck's G_c law."""
    path = Path(directory)
    for name in RUN_FILES + (LOG_FILE,):
        if not (path / name).is_file():
            raise DataFormatError(f"{path / name}: missing file (a LAMMPS run directory needs "
                                  f"{', '.join(RUN_FILES + (LOG_FILE,))})")
    incident, t_inc, e_inc = read_bar_record(path / "incident_bar.csv")
    transmitted, t_tra, e_tra = read_bar_record(path / "transmitted_bar.csv")
    log = (path / LOG_FILE).read_text(errors="replace")
    diameter, thickness = specimen_size(log, path / LOG_FILE)
    try:
        spec = np.loadtxt(path / "specimen_gauge.txt", comments="#", ndmin=2)
    except ValueError as err:
        raise DataFormatError(f"{path / 'specimen_gauge.txt'}: unreadable ({err})") from None
    if spec.shape[0] < 1 or spec.shape[1] < 3:
        raise DataFormatError(f"{path / 'specimen_gauge.txt'}: expected the columns step, bar "
                              "clock, gauge strain (fix ave/time of f_inc[6] and compute "
                              "shpb/gauge)")
    n = min(len(t_inc), len(t_tra))
    t = t_inc[:n:stride]
    # before the first specimen step the disc is at rest: its gauge reads 0
    e_spec = np.interp(t, spec[:, 1], spec[:, 2], left=0.0, right=spec[-1, 2])

    def bar_keys(prefix, bar):
        keys = {f"{prefix}youngs_modulus_Pa": bar["youngs_modulus_Pa"],
                f"{prefix}density_kg_m3": bar["density_kg_m3"],
                f"{prefix}diameter_m": bar["diameter_m"]}
        if "poisson_ratio" in bar:
            keys[f"{prefix}poisson_ratio"] = bar["poisson_ratio"]
        return keys

    same = all(incident.get(k) == transmitted.get(k) for k in
               ("youngs_modulus_Pa", "density_kg_m3", "diameter_m", "poisson_ratio"))
    bars = bar_keys("bar_", incident)
    if not same:
        bars.update(bar_keys("transmitted_bar_", transmitted))
    setup = TestSetup(specimen_diameter_m=diameter, specimen_thickness_m=thickness,
                      specimen_flat_angle_deg=flat_angle(log),
                      incident_gauge_distance_m=incident["gauge_distance_m"],
                      transmitted_gauge_distance_m=transmitted["gauge_distance_m"],
                      strain_rate_per_s=rate if rate is not None else law_rate(log), **bars)
    return ShpbTest(setup=setup, time_s=t, incident_bar_strain=e_inc[:n:stride],
                    transmitted_bar_strain=e_tra[:n:stride], specimen_strain=e_spec, path=path)
