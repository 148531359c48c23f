"""Fracture measures of a split Brazilian disc, from one damage dump (see doc/study.rst).

The disc lies in the x-y plane with its centre at the origin and is loaded along y; x is
the tension direction. Every measure is a plain function of particle arrays, so that it can
be checked on built cases (tests/python/test_fracture.py).

- damaged: a particle whose damage (the share of its family's volume no longer bonded,
  column 1 of fix peri/dg) is at least DAMAGED (0.25); a particle on one face of a clean
  crack has about 0.5, one inside a crushed zone more.
- damaged fraction: share of the particles that are damaged.
- fracture width: the x-extent (5th to 95th percentile) of the damaged particles in the
  central band |y| < R/2, away from the crushed contact zones: the paper's "fracture
  region", which it sees widen with the strain rate.
- crack angle: angle between the loading direction (y) and the principal axis of the
  damaged particles' (x, y) positions in the central band, 0 to 90 degrees; the paper's
  main crack runs along the loading direction (angle near 0).
- fragments: from the fragment IDs of compute peri/fragments; a fragment is large when it
  holds more than LARGE_SHARE (5%) of the particles (the compute's default) (all particles have the same volume in
  these decks, so this is the mass share).
- damage onset: where the first damaged particles appear, as the mean of their |y|/R:
  near 1 at the contact ends (either or both), near 0 at the centre.
"""

from __future__ import annotations

import numpy as np

DAMAGED = 0.25
LARGE_SHARE = 0.05


def damaged_mask(damage: np.ndarray, threshold: float = DAMAGED) -> np.ndarray:
    return np.asarray(damage) >= threshold


def damaged_fraction(damage: np.ndarray, threshold: float = DAMAGED) -> float:
    damage = np.asarray(damage)
    return float(np.mean(damaged_mask(damage, threshold))) if damage.size else 0.0


def central_band(y: np.ndarray, radius: float) -> np.ndarray:
    return np.abs(np.asarray(y)) < 0.5 * radius


def fracture_width(x, y, damage, radius: float, threshold: float = DAMAGED) -> float:
    """x-extent of the damaged particles of the central band (5th-95th percentile), or 0."""
    x = np.asarray(x)
    selected = damaged_mask(damage, threshold) & central_band(y, radius)
    if np.count_nonzero(selected) < 2:
        return 0.0
    lo, hi = np.percentile(x[selected], [5.0, 95.0])
    return float(hi - lo)


def crack_angle_deg(x, y, damage, radius: float, threshold: float = DAMAGED) -> float:
    """Angle (degrees, 0-90) between y and the principal axis of the damaged central band;
    NaN when fewer than three particles are damaged there."""
    x, y = np.asarray(x), np.asarray(y)
    selected = damaged_mask(damage, threshold) & central_band(y, radius)
    if np.count_nonzero(selected) < 3:
        return float("nan")
    points = np.column_stack([x[selected], y[selected]])
    points = points - points.mean(axis=0)
    _, vectors = np.linalg.eigh(points.T @ points)
    axis = vectors[:, -1]                      # largest spread
    return float(np.degrees(np.arccos(min(1.0, abs(axis[1])))))


def fragment_sizes(fragment_ids: np.ndarray) -> np.ndarray:
    """Particle counts of the fragments, largest first."""
    _, counts = np.unique(np.asarray(fragment_ids).astype(np.int64), return_counts=True)
    return np.sort(counts)[::-1]


def fragment_measures(fragment_ids: np.ndarray, large_share: float = LARGE_SHARE) -> dict:
    sizes = fragment_sizes(fragment_ids)
    total = sizes.sum()
    large = sizes[sizes > large_share * total]
    return {"fragments": int(sizes.size), "large_fragments": int(large.size),
            "large_fragment_shares": [float(s / total) for s in large],
            "isolated_particles": int(np.count_nonzero(sizes == 1))}


def damage_onset(frames, radius: float, threshold: float = DAMAGED):
    """(step, mean |y|/R of the damaged particles, their number) for the first frame with
    any damaged particle; None when no frame has one. `frames` are (step, columns)."""
    for step, cols in frames:
        mask = damaged_mask(cols["damage"], threshold)
        if mask.any():
            return step, float(np.mean(np.abs(cols["y"][mask])) / radius), int(mask.sum())
    return None


def crack_extent(x, y, damage, radius: float, half_width: float,
                 threshold: float = DAMAGED) -> float:
    """Length along y (as a share of the diameter) covered by damaged particles within
    half_width of the loading axis: the main crack's length."""
    x, y = np.asarray(x), np.asarray(y)
    selected = damaged_mask(damage, threshold) & (np.abs(x) <= half_width)
    if not selected.any():
        return 0.0
    # count the covered y-bins of one particle spacing, so gaps along the crack do count
    bins = np.unique(np.floor((y[selected] + radius) / half_width).astype(int))
    return float(min(1.0, bins.size * half_width / (2 * radius)))


def fracture_measures(cols: dict, radius: float, large_share: float = LARGE_SHARE,
                      threshold: float = DAMAGED) -> dict:
    """All the measures of one frame; the frame's columns are x, y, damage and, when the
    deck dumps compute peri/fragments, fragment."""
    x, y, damage = cols["x"], cols["y"], cols["damage"]
    measures = {"damaged_fraction": damaged_fraction(damage, threshold),
                "fracture_width_mm": fracture_width(x, y, damage, radius, threshold) * 1e3,
                "crack_angle_deg": crack_angle_deg(x, y, damage, radius, threshold)}
    if "fragment" in cols:
        measures.update(fragment_measures(cols["fragment"], large_share))
    return measures
