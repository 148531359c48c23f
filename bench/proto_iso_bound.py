#!/usr/bin/env python3
"""Per-point lower bound of the isotropic fit with non-negative bond moduli: the non-negative
least squares of one point's stiffness tensor against the isotropic one with all of its bonds
free (no sharing between points, no regularisation), at a face, an edge and a corner point of
the 12^3 block of bench/proto_iso_corr.py (m = 3, gauss 3). doc/fix_peri_dg.rst quotes the
figures (edge 27.6%, corner 47.8% of |C|).

Usage: bench/proto_iso_bound.py
"""

import sys
from pathlib import Path

import numpy as np
from scipy.optimize import nnls

sys.path.insert(0, str(Path(__file__).resolve().parent))
from proto_iso_corr import C_ISO, C_NORM2, MULT, Body, quartic  # noqa: E402


def main():
    body = Body((13, 13, 13))
    surfaces, depth = body.nsurf(), body.depth()
    # the Frobenius norm with the multiplicities of the symmetric tensor's components
    root_mult = np.sqrt(MULT)
    diagonal = np.ones(3) / np.sqrt(3)
    diagonal_quartic = MULT * quartic(diagonal[None])[0]
    points = {"face": np.nonzero((depth == 0) & (surfaces == 1))[0][40],
              "edge": np.nonzero(surfaces == 2)[0][5],
              "corner": np.nonzero(surfaces == 3)[0][0]}
    for name, point in points.items():
        bonds = (body.i == point) | (body.j == point)
        design = (body.a[bonds, None] * body.T[bonds] * root_mult).T
        factors, residual = nnls(design, C_ISO * root_mult)
        tensor = (body.a[bonds] * factors) @ body.T[bonds]
        # the modulus along the body diagonal, against the isotropic 0.6 E
        along_diagonal = 0.5 * tensor @ diagonal_quartic / 0.6 - 1
        print(f"{name}: per-point NNLS lower bound |D-C|/|C| = "
              f"{residual / np.sqrt(C_NORM2):.3f}, body-diagonal modulus error "
              f"{along_diagonal:+.3%}")


if __name__ == "__main__":
    main()
