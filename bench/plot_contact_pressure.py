#!/usr/bin/python3
"""The contact pressure at the peak against Hertz's: reads the contact_incident.csv files that
examples/brazil/brazil.include writes (fix_modify ... write_contact), averages each file's
points over the disc thickness at every transverse position, and draws them with Hertz's
elliptical pressure p(x) = (2 P' / pi a^2) sqrt(a^2 - x^2), a = sqrt(4 P' R / (pi E*)), for the
same force. Prints, for each file, the loaded half-width (second moment of the load) against
Hertz's a.

Usage: bench/plot_contact_pressure.py LABEL=FILE [LABEL=FILE ...] --png OUT.png
        [--radius 0.005] [--thickness 0.005] [--modulus 150.05e9]
"""

import argparse
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    text = Path(path).read_text().splitlines()
    force = float(re.search(r"largest contact force ([0-9.eE+-]+) N", "\n".join(text)).group(1))
    rows = [l for l in text if not l.startswith("#")]
    names = rows[0].split(",")
    data = np.array([[float(w) for w in l.split(",")] for l in rows[1:]])
    return force, {n: data[:, k] for k, n in enumerate(names)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("files", nargs="+", metavar="LABEL=FILE")
    parser.add_argument("--png", type=Path, required=True)
    parser.add_argument("--radius", type=float, default=0.005)
    parser.add_argument("--thickness", type=float, default=0.005)
    parser.add_argument("--modulus", type=float, default=150.049e9, help="E* (Pa)")
    args = parser.parse_args(argv)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for k, item in enumerate(args.files):
        label, _, path = item.rpartition("=")
        force, c = read(path)
        t, area, p = c["transverse_m"], c["measure"], c["traction_at_peak"]
        load = area * p
        width = 2 * np.sqrt(np.sum(load * t ** 2) / np.sum(load) - (np.sum(load * t) / np.sum(load)) ** 2)
        per_length = force / args.thickness
        a = np.sqrt(4 * per_length * args.radius / (np.pi * args.modulus))
        print(f"{label}: peak contact force {force / 1e3:.2f} kN, loaded half-width {width * 1e3:.3f} "
              f"mm, Hertz a {a * 1e3:.3f} mm, ratio {width / a:.3f}")
        keys, inverse = np.unique(np.round(t, 9), return_inverse=True)
        mean = np.bincount(inverse, weights=load) / np.bincount(inverse, weights=area)
        colour = f"C{k}"
        ax.plot(keys * 1e3, mean / 1e9, "o-", ms=3, color=colour,
                label=f"{label}: {force / 1e3:.1f} kN, half-width {width * 1e3:.2f} mm")
        x = np.linspace(-a, a, 201)
        ax.plot(x * 1e3, 2 * per_length / (np.pi * a * a) * np.sqrt(a * a - x * x) / 1e9, "--",
                color=colour, label=f"Hertz at {force / 1e3:.1f} kN: a = {a * 1e3:.2f} mm")
    ax.set_xlim(-2.0, 2.0)
    ax.set_xlabel("position across the bar on the disc surface (mm)")
    ax.set_ylabel("contact pressure at the peak (GPa)")
    ax.set_title("Bar-specimen contact pressure at the peak force (contact hertz)")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.png, dpi=150)


if __name__ == "__main__":
    main()
