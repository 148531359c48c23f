"""Where the package finds its decks, potentials and LAMMPS.

The decks (examples/) and potentials (potentials/) are found, in this order:

1. in the tree named by the environment variable PERI_SHPB_ROOT (a PERI-SHPB checkout);
2. as package data, ``peri_shpb/share/`` (what ``pip install .`` puts there);
3. in the checkout the package runs from (python/peri_shpb inside it).

LAMMPS is the executable named by PERI_SHPB_LMP (an ``lmp`` that loads the PERI-SHPB plugin,
or a launcher such as the checkout's bin/lmp), else ``bin/lmp`` of the PERI_SHPB_ROOT tree or
of the checkout. Nothing is looked up at import: ``reduce`` works without decks or LAMMPS,
and a command that needs them fails with a message that says what to set.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from .errors import PeriShpbError

ENV_ROOT = "PERI_SHPB_ROOT"
ENV_LMP = "PERI_SHPB_LMP"
PACKAGE_SHARE = Path(__file__).resolve().parent / "share"
CHECKOUT = Path(__file__).resolve().parents[2]
# what a tree must hold to serve the package
MARKERS = ("examples/shpb/in.shpb", "examples/brazil/brazil.include",
           "examples/brazil/data/tests.csv", "potentials/ZrB2-SiC.peri")


def _missing(root: Path) -> list:
    return [m for m in MARKERS if not (root / m).is_file()]


def data_root() -> Path:
    """The tree holding examples/ and potentials/ (see the module's docstring)."""
    given = os.environ.get(ENV_ROOT)
    if given:
        root = Path(given).expanduser()
        missing = _missing(root)
        if missing:
            raise PeriShpbError(f"{ENV_ROOT}={given} is not a PERI-SHPB tree: it has no "
                                f"{missing[0]}; point it at a checkout of PERI-SHPB")
        return root
    for root in (PACKAGE_SHARE, CHECKOUT):
        if not _missing(root):
            return root
    raise PeriShpbError("cannot find the PERI-SHPB decks and potentials: this installation "
                        "has no package data (peri_shpb/share) and does not run from a "
                        f"checkout; set {ENV_ROOT} to a PERI-SHPB checkout")


def examples_dir() -> Path:
    return data_root() / "examples"


def potentials_dir() -> Path:
    return data_root() / "potentials"


def lammps_executable() -> Path:
    """The LAMMPS to run decks with (see the module's docstring)."""
    given = os.environ.get(ENV_LMP)
    if given:
        found = shutil.which(given)
        if found is None:
            raise PeriShpbError(f"{ENV_LMP}={given}: no such executable; give the path of an "
                                "lmp that loads the PERI-SHPB plugin (e.g. the checkout's "
                                "bin/lmp)")
        return Path(found)
    roots = [Path(os.environ[ENV_ROOT]).expanduser()] if os.environ.get(ENV_ROOT) else []
    roots.append(CHECKOUT)
    for root in roots:
        launcher = root / "bin" / "lmp"
        if launcher.is_file() and os.access(launcher, os.X_OK):
            return launcher
    raise PeriShpbError(f"cannot find LAMMPS: set {ENV_LMP} to an lmp that loads the PERI-SHPB "
                        f"plugin (the checkout's bin/lmp does), or {ENV_ROOT} to a built "
                        "PERI-SHPB checkout")
