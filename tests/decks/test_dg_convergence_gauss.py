"""Issue 4 evidence, second half of test_dg_convergence.py (split so that each ctest test stays
short): at m = 6 (delta = D/20) the Gauss rules are closer to the classical centre stress of the
Brazilian disc than the all-in/out count, and each run is its bulk-lattice prediction within 4%.
Measured: gauss 2 -3.2% (predicted -4.2%), gauss 3 +3.9% (+2.2%), none +8.1% (+5.3%)."""

import pytest

from test_dg_convergence import disc


@pytest.mark.parametrize("fixargs,rule", [("quadrature gauss 2", 2), ("quadrature gauss 3", 3)])
def test_gauss_rules_beat_all_in_or_out_at_m6(tmp_path, fixargs, rule):
    gauss = disc(tmp_path, 6, fixargs, rule)
    none = disc(tmp_path, 6, "quadrature none", "none")
    assert abs(gauss["error"]) < 0.6 * abs(none["error"])
    for r in (gauss, none):
        assert abs(r["error"] - r["predicted"]) < 0.04
