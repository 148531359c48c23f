#!/usr/bin/python3
"""Write a study's calibration into the per-rate decks: each examples/brazil/in.brazil_<rate>
gets the pulse amplitude and the rate-independent G_c that the study's inversion found for
its test (study.json, per_rate), so that the deck alone reproduces the measured peak at the
resolution the study ran at. Refuses a study that is not at the decks' default resolution
or whose inversion missed a test.

Usage: tools/update_decks.py STUDY_DIR [--dry-run]
"""

import argparse
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DECKS = ROOT / "examples" / "brazil"


def rewrite(text: str, name: str, value: str) -> str:
    pattern = re.compile(rf"^(variable\s+{name}\s+index\s+)(\S+)", re.M)
    if not pattern.search(text):
        raise SystemExit(f"no 'variable {name} index' line to rewrite")
    return pattern.sub(lambda m: m.group(1) + value, text, count=1)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("study", type=Path)
    parser.add_argument("--dry-run", action="store_true")
    args = parser.parse_args(argv)
    study = json.loads((args.study / "study.json").read_text())
    if study["resolution"] != "default":
        raise SystemExit(f"the study ran at resolution {study['resolution']}; the decks carry "
                         "the default resolution's calibration")
    # every deck's new text first, so that a refused row leaves all decks as they were
    updates = []
    for row in study["per_rate"]:
        rate = row["strain_rate_per_s"]
        deck = DECKS / f"in.brazil_{rate:g}"
        if not deck.exists():
            continue
        if not row["inversion_within_tolerance"]:
            raise SystemExit(f"{rate:g} 1/s: the inversion did not reach the measured peak")
        amp = f"{row['pulse_amplitude_MPa']:.6g}e6"
        gc = f"{row['inverted_gc_J_m2']:.6g}"
        updates.append((deck, rewrite(rewrite(deck.read_text(), "amp", amp), "gc", gc)))
        print(f"{deck.name}: amp {amp} Pa, gc {gc} J/m^2")
    if not args.dry_run:
        for deck, text in updates:
            deck.write_text(text)


if __name__ == "__main__":
    sys.exit(main())
