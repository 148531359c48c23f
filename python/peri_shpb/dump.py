"""Reading LAMMPS 'dump custom' text files (the damage dumps of the decks)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .errors import PeriShpbError


def read_dump_frames(path) -> list[tuple[int, dict]]:
    """Every frame of a dump file: (timestep, {column: array}), rows sorted by atom id."""
    path = Path(path)
    lines = path.read_text().splitlines()
    frames, i = [], 0
    while i < len(lines):
        if not lines[i].startswith("ITEM: TIMESTEP"):
            i += 1
            continue
        try:
            step = int(lines[i + 1])
            natoms = int(lines[i + 3])
            columns = lines[i + 8].split()[2:]
            body = lines[i + 9:i + 9 + natoms]
            data = np.loadtxt(body, ndmin=2) if natoms else np.zeros((0, len(columns)))
        except (IndexError, ValueError) as err:
            raise PeriShpbError(f"{path}: not a complete 'dump custom' frame ({err})") from None
        if "id" in columns:
            data = data[np.argsort(data[:, columns.index("id")], kind="stable")]
        frames.append((step, {name: data[:, k] for k, name in enumerate(columns)}))
        i += 9 + natoms
    if not frames:
        raise PeriShpbError(f"{path}: no dump frames")
    return frames


def read_dump(path) -> tuple[int, dict]:
    """The last frame of a dump file."""
    return read_dump_frames(path)[-1]


def dump_series(directory, pattern: str = "damage.*.dump") -> list[tuple[int, dict]]:
    """The frames of numbered dump files (damage.<step>.dump), in step order."""
    files = []
    for path in Path(directory).glob(pattern):
        middle = path.name.split(".")[1]
        if middle.isdigit():
            files.append((int(middle), path))
    return [read_dump(path) for _, path in sorted(files)]
