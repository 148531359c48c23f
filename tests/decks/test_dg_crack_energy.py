"""Issue 4 evidence: a mode-I crack dissipates G_c per unit area of new crack.

A pre-strained periodic pure-shear strip (2d plane stress, m = 3) with a slit: two cracks run
from the slit tips through the strip (tests/decks/crack_strip.py). The energy of the broken
bonds at their critical stretch, per unit crack area, is compared with the G_c of the input.

Measured (DRIVE 1.15, i.e. stored energy 1.21-1.28 G_c per unit crack area):

    quadrature                        bonds/G_c   balance/G_c   lattice PD-theory value
    none                              1.067       1.165         1.026
    gauss 3                           1.047       1.142         0.992
    gauss 3 + correction energy       1.038       1.139         0.992
    gauss 3 + correction isotropic    1.043       1.132         0.992

(with correction isotropic the bond factors vary from bond to bond; the probe is divided by the
point's mean factor, f_PD[6], so "bonds" is approximate there, "balance" is not)

In 3d the PD-theory lattice value at m = 3 is 1.148 (none), 1.023 (gauss 3), 1.016 (exact
fractions): see doc/fix_peri_dg.rst. The dissipated energy rises with the drive (crack speed):
none at DRIVE 1.05/1.25/1.35/1.5: 1.074/1.096/1.159/1.278 G_c, as the faster crack breaks bonds
off the crack plane too.
"""

import pytest

from crack_strip import A0, L, lattice_crack_energy_ratio, rule_of, run_crack

M = 3.0001


@pytest.mark.parametrize("fixargs", ["quadrature none", "quadrature gauss 3 correction energy",
                                     "quadrature gauss 3 correction isotropic"])
def test_crack_dissipates_gc_per_unit_area(tmp_path, fixargs):
    r = run_crack(tmp_path, M, fixargs)
    lattice = lattice_crack_energy_ratio(M, rule_of(fixargs))
    print(f"{fixargs}: bonds {r['g_bonds_ratio']:.4f} G_c, balance {r['g_balance_ratio']:.4f} G_c, "
          f"lattice PD-theory {lattice:.4f}, stored {r['g_applied_ratio']:.3f} G_c, "
          f"crack {r['crack_length']:.0f} columns, {r['broken']} bonds, probe {r['probe_check']:+.1e}")
    # the probe measures the bond sum it is meant to (exact up to rounding)
    assert abs(r["probe_check"]) < 1e-7
    # the two cracks crossed the whole ligament and the window is long
    assert r["crack_length"] >= L - A0 - 2
    assert r["window_columns"] >= 100
    assert r["damaged_off_path"] == 0
    # the target: within 10% of G_c, column by column too
    assert abs(r["g_bonds_ratio"] - 1) < 0.10
    assert r["g_column_spread"] < 0.10
    # the balance also counts the overshoot beyond s0, never less than the bond energy (a few
    # per mille of time-stepping error aside), and cannot exceed the energy stored
    assert r["g_bonds_ratio"] * 0.99 < r["g_balance_ratio"] < r["g_applied_ratio"] * 1.01
    # PD theory on the lattice: the bonds across a plane hold G_c within the quadrature error
    assert abs(lattice - 1) < 0.03
