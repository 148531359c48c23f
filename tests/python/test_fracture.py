"""Fracture measures of python/peri_shpb/fracture.py on built particle sets."""

import math

import numpy as np
import pytest

from peri_shpb import fracture

R = 0.005


def lattice_disc(h=2.5e-4):
    g = np.arange(-R, R + h / 2, h)
    x, y = np.meshgrid(g, g)
    keep = x ** 2 + y ** 2 <= R ** 2
    return x[keep], y[keep]


def cracked(x, y, angle_deg, half_width):
    """Damage 0.5 within half_width of a line through the centre at angle_deg to y."""
    a = math.radians(angle_deg)
    distance = np.abs(x * math.cos(a) - y * math.sin(a))
    return np.where(distance <= half_width, 0.5, 0.0)


@pytest.mark.parametrize("angle", [0.0, 15.0, 30.0, 60.0, 90.0])
def test_crack_angle_is_the_angle_of_the_damaged_line_to_the_loading_axis(angle):
    x, y = lattice_disc()
    damage = cracked(x, y, angle, 3e-4)
    # the measure looks at |y| < R/2 only: a steep line gives few points there but the
    # right axis; a horizontal one (90 deg) still lies in the band
    assert fracture.crack_angle_deg(x, y, damage, R) == pytest.approx(angle, abs=1.5)


def test_fracture_width_measures_the_band_of_damage():
    x, y = lattice_disc()
    for half in (2.5e-4, 7.5e-4, 1.5e-3):
        width = fracture.fracture_width(x, y, cracked(x, y, 0.0, half), R)
        # 5th-95th percentile of a uniform band of width 2 half: 0.9 of it, within a spacing
        assert width == pytest.approx(0.9 * 2 * half, abs=2.6e-4)
    assert fracture.fracture_width(x, y, np.zeros_like(x), R) == 0.0


def test_damaged_fraction_counts_particles_at_the_threshold():
    damage = np.array([0.0, 0.1, 0.25, 0.5, 1.0])
    assert fracture.damaged_fraction(damage) == pytest.approx(3 / 5)
    assert fracture.damaged_fraction(damage, threshold=0.6) == pytest.approx(1 / 5)


def test_fragment_measures_two_halves_and_loose_particles():
    ids = np.array([1] * 45 + [2] * 45 + [3, 4, 5, 6, 7] + [8] * 5)
    m = fracture.fragment_measures(ids)
    assert m["fragments"] == 8
    assert m["large_fragments"] == 2     # 45% each; the 5% one is not more than 5%
    assert m["large_fragment_shares"] == pytest.approx([0.45, 0.45])
    assert m["isolated_particles"] == 5
    assert fracture.fragment_measures(ids, large_share=0.5)["large_fragments"] == 0
    assert fracture.fragment_measures(np.ones(10))["large_fragments"] == 1


def test_damage_onset_reports_the_first_damaged_frame_and_where():
    x, y = lattice_disc()
    at_contacts = np.where(np.abs(y) > 0.9 * R, 0.5, 0.0)
    frames = [(0, {"x": x, "y": y, "damage": np.zeros_like(x)}),
              (100, {"x": x, "y": y, "damage": at_contacts})]
    step, where, count = fracture.damage_onset(frames, R)
    assert step == 100 and count == np.count_nonzero(at_contacts)
    assert where > 0.9                       # both contact ends at once is still the ends
    centre = np.where(x ** 2 + y ** 2 < (0.1 * R) ** 2, 0.5, 0.0)
    assert fracture.damage_onset([(5, {"x": x, "y": y, "damage": centre})], R)[1] < 0.1
    assert fracture.damage_onset(frames[:1], R) is None


def test_the_face_layer_ignores_debris_above_it():
    """The damage figures show the top lattice layer, even when many loose particles have
    flown above it: a dense cloud just above the face and a thin one spread over many layers
    (which pulls a median over layers down to the debris)."""
    from peri_shpb.study_report import face_layer

    dx = 3e-4
    layers = np.repeat(np.arange(17) * dx, 400)                  # 17 layers of 400 particles
    near = 4.8e-3 + np.linspace(0.6, 3.4, 300) * dx               # 100 a layer just above
    spread = 6e-3 + np.linspace(0.0, 40.0, 800) * dx              # 20 a layer over 40 layers
    z = np.concatenate([layers + 1e-6 * np.sin(np.arange(layers.size)), near, spread])
    top = face_layer(z, dx)
    assert top.sum() == 400
    assert np.allclose(z[top], 16 * dx, atol=1e-5)
