"""Issue 4 evidence: m-convergence of an elastic Brazilian disc (2d plane stress, delta = D/20)
under the quadratures of fix peri/dg (tests/decks/brazil_disc.py; the full study with the
corrections and the delta-convergence is bench/bench_dg_convergence.py).

Measured centre-stress error (sigma_PD / sigma_classical - 1), bulk-lattice prediction in brackets:

    quadrature     m = 3             m = 4             m = 6             m = 8
    none           -11.1% (-10.3%)   -2.8% (-3.5%)     +8.1% (+5.3%)     +8.7% (+6.5%)
    gauss 2         -0.5%  (-1.8%)  -12.1% (-10.0%)    -3.2% (-4.2%)     -1.7% (-2.2%)
    gauss 3         -3.4%  (-3.7%)   +7.2% (+3.5%)     +3.9% (+2.2%)     +2.6% (+1.6%)
    reference       -5.6%  (-6.0%)   -1.7% (-2.7%)     -0.15% (-1.0%)    +0.19% (-0.5%)

The error is mostly the anisotropy of the bulk lattice sum, amplified about 2x by the
centre's stress state (sigma_yy = -3 sigma_xx), so it follows the quadrature's lattice error:
smooth and fast for the exact cell fractions (reference), erratic for the Gauss rules, whose
integrand is an indicator. What holds, and is asserted: the reference error falls with m at an
order above 2, to below 1% and below the all-in/out error at m = 6; at m = 6 the Gauss rules beat
the all-in/out count (test_dg_convergence_gauss.py); and each run's error is the bulk-lattice
prediction (computed here from independently built weights) within 4%, the rest being surface
and horizon-scale effects.
"""

from brazil_disc import bulk_lattice_centre_error, observed_order, run_disc

M_DELTA_N = 20    # delta = D / 20


_RUNS = {}


def disc(tmp_path, m, fixargs, rule):
    """One relaxed disc (each case run once per session: the all-in/out m = 6 disc is shared)."""
    if (m, fixargs) in _RUNS:
        return _RUNS[(m, fixargs)]
    r = run_disc(tmp_path / f"{fixargs.replace(' ', '_')}_{m}", M_DELTA_N * m, m, fixargs)
    r["predicted"] = bulk_lattice_centre_error(m, rule)
    print(f"{fixargs:22s} m={m}: centre stress error {r['error']:+.3%} "
          f"(bulk lattice {r['predicted']:+.3%}), {r['natoms']} particles, cg {r['iterations']}")
    # the relaxation converged
    assert r["fnorm_ratio"] < 1e-5
    _RUNS[(m, fixargs)] = r
    return r


def test_reference_quadrature_converges_in_m(tmp_path):
    ms = [3, 4, 6]
    ref = [disc(tmp_path, m, "quadrature reference", "reference") for m in ms]
    none = [disc(tmp_path, m, "quadrature none", "none") for m in ms]
    err = [abs(r["error"]) for r in ref]
    assert err[0] > err[1] > err[2]
    order = observed_order([1 / m for m in ms], err)
    print(f"reference: observed order {order:.2f}; all-in/out: "
          f"{observed_order([1 / m for m in ms], [r['error'] for r in none]):.2f}")
    assert order > 2.0
    assert err[-1] < 0.01 and err[-1] < abs(none[-1]["error"])
    for r in ref + none:
        assert abs(r["error"] - r["predicted"]) < 0.04


def test_minimize_as_first_run_builds_the_family(tmp_path):
    """The disc is relaxed by minimize; a minimize that is the first run must build the family
    (it once had no bonds, zero energy and stopped at once)."""
    from decks import YOUNGS, block
    from lmprun import run_ok

    deck = block(6, 6, 6, dx=1e-4, m=3.0001) + f"""
pair_style      peri/pmb/rate
pair_coeff      * * youngs {YOUNGS} horizon ${{delta}} gc constant 1e12
fix             PD all peri/dg
region          right block 4.5 INF INF INF INF INF
region          left block INF 0.5 INF INF INF INF
group           right region right
group           left region left
fix             pull right addforce 1e12 0.0 0.0
fix             push left addforce -1e12 0.0 0.0
fix_modify      pull energy yes
fix_modify      push energy yes
compute         bonds all pair peri/pmb/rate
thermo_style    custom step pe c_bonds f_PD[3] f_PD[2]
min_modify      dmax 1e-8
minimize        0 1e-20 50 500
"""
    res = run_ok(deck, tmp_path)
    assert "fix peri/dg: " in res.log
    t = res.thermo()
    assert t["f_PD[3]"][0] > 1000
    # the bonds took up the load: stretched, none broken
    assert t["c_bonds"][-1] > 0 and t["f_PD[2]"][-1] == 0
