"""Pochhammer-Chree dispersion in both bars."""

from ._base import Effect, Search

# the decks' own bar (potentials/SHPB-bars.txt, steel-19mm)
DECK_BAR_DIAMETER_MM = 19.0


def start(d):
    """The decks' bar diameter."""
    return DECK_BAR_DIAMETER_MM


EFFECT = Effect(
    name="bar_dispersion",
    unit="mm",
    description="Pochhammer-Chree dispersion in both bars, for an effective diameter d",
    parameter="effective diameter d of the Pochhammer-Chree dispersion of both bars (mm)",
    symbol="d",
    variable="disp_d",  # brazil.include's variable
    to_deck=lambda v, dx: v * 1e-3,
    lower=0.0,
    search=Search("bar_dispersion", log=True, bounds=(2.0, 100.0), step=0.4,
                  baseline="d = 0 (1D bars)", baseline_end=-1),
    start=start,
    signature=("P1 and P2 from a 1D reduction of dispersed waves disagree: P1/P2, the peak and "
               "the loading rate shift; the waves after the peak ring"),
    blind_ranges=((16.0, 30.0),),
    blind_seed=16,
)
