"""The Brazilian-disc decks' box (issue 17, item 7): fixed and padded across the loading axis,
so that fragments flying off are lost instead of growing a shrink-wrapped box, and losing
them changes nothing else. Also the contact's owners: a particle squeezed out of the contact
no longer carries its surface points (fix shpb/bar), and the specimen gauge stays where the
first run placed it."""

import re

import numpy as np
import pytest

from lmprun import parse_thermo
from test_brazil_decks import run_deck

# the 53.61 1/s deck at the quick resolution: the disc splits, and particles ejected from the
# contacts leave the default box (a horizon of padding) before the peak
QUICK = (("dx", 4e-4), ("tpost", 0))


def series(log):
    """step, P1, sigma of every chunk of the run, in order, each step once."""
    rows = {}
    for table in parse_thermo(log):
        for step, p1, sigma in zip(table["Step"], table["v_P1"], table["v_sigma_MPa"]):
            rows[int(step)] = (p1, sigma)
    steps = np.array(sorted(rows))
    p1, sigma = np.array([rows[s] for s in steps]).T
    return steps, p1, sigma


def lost(log):
    return int(re.search(r"^particles lost through the fixed sides of the box: (\d+)", log,
                         re.M).group(1))


@pytest.mark.parametrize("np_", [1, 2])
def test_particles_lost_through_the_fixed_box_change_nothing_up_to_failure(tmp_path, np_):
    """The default box loses particles; a box padded by 20 mm loses none. Up to the peak the
    two runs are the same run (before the contact owners' rule, the first particle lost took a
    share of its contact points with it and the peak moved from 618 to 796 MPa)."""
    fixed = run_deck("53.61", tmp_path / "fixed", *QUICK, nranks=np_)
    wide = run_deck("53.61", tmp_path / "wide", *QUICK, ("box_pad", 0.02), nranks=np_)
    assert "boundary f s f" in fixed
    assert lost(fixed) > 10 and lost(wide) == 0
    s1, p1, sig1 = series(fixed)
    s2, p2, sig2 = series(wide)
    peak = int(np.argmax(sig2))
    assert s1[peak] == s2[peak]
    # 1 rank: the same to round-off (the bins differ); 2 ranks split the two boxes differently
    tol = 1e-7 if np_ == 1 else 1e-4
    np.testing.assert_allclose(p1[:peak + 1], p2[:peak + 1], rtol=tol, atol=1e-6 * p2.max())
    np.testing.assert_allclose(sig1[:peak + 1], sig2[:peak + 1], rtol=tol,
                               atol=1e-6 * sig2.max())


def test_the_gauge_stays_where_the_first_run_placed_it(tmp_path):
    """Every set-up of the run (each chunk and the final run 0) reports the gauge at the same
    place with the same particles, though particles were lost in between (it used to move
    with the centroid of the particles left)."""
    log = run_deck("53.61", tmp_path, *QUICK)
    assert lost(log) > 0
    placements = set(re.findall(r"^compute shpb/gauge sg: (.*)$", log, re.M))
    assert len(placements) == 1, placements


def test_a_shrink_wrapped_box_is_still_available_and_loses_nothing(tmp_path):
    log = run_deck("53.61", tmp_path, ("dx", 1e-3), ("horizon", 0), ("tmax", 4e-6),
                   ("tpost", 0), ("boundary", "s"))
    assert "boundary s s s" in log
    assert not re.search(r"^particles lost", log, re.M)


def test_an_unknown_boundary_is_refused(tmp_path):
    with pytest.raises(AssertionError, match="boundary must be f"):
        run_deck("53.61", tmp_path, ("dx", 1e-3), ("horizon", 0), ("boundary", "p"))


def test_a_negative_padding_is_refused(tmp_path):
    with pytest.raises(AssertionError, match="box_pad must be >= 0"):
        run_deck("53.61", tmp_path, ("dx", 1e-3), ("horizon", 0), ("box_pad", -1e-3))
