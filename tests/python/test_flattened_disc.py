"""The flattened Brazilian disc (issue 12): its loading angle in test.json and in a LAMMPS run
directory, and the stress factor the reduction applies to 2P/(pi D B)."""

import dataclasses
import json
import math

import pytest

from peri_shpb.data import load_test, write_test
from peri_shpb.errors import DataFormatError
from peri_shpb.reduce import flattened_disc_factor, reduce_test
from peri_shpb.rundir import flat_angle
from peri_shpb.synthetic import SyntheticSpec, make_synthetic_test


def test_the_factor_is_hondros_centre_stress_of_an_arc_load():
    # a line load is the plain disc's 2P/(pi D B)
    assert flattened_disc_factor(None) == 1.0
    assert flattened_disc_factor(0.0) == 1.0
    # (sin 2a - a) / a, computed independently for 2a = 30 degrees: 0.5 / (pi/12) - 1
    assert flattened_disc_factor(30.0) == pytest.approx(6.0 / math.pi - 1.0, rel=1e-12)
    # small angles: 1 - 4 a^2 / 3, continuous through the series branch
    for angle in (1e-5, 1e-4, 2.0):
        a = 0.5 * math.radians(angle)
        assert flattened_disc_factor(angle) == pytest.approx(1 - 4 * a * a / 3, abs=1e-6)
    # wider flats spread the load: the centre tension falls
    factors = [flattened_disc_factor(a) for a in (0, 10, 20, 30, 40, 60)]
    assert factors == sorted(factors, reverse=True)
    assert factors[-1] == pytest.approx(3 * math.sqrt(3) / math.pi - 1)   # 2a = 60 degrees


def test_the_reduction_scales_the_stress_and_keeps_the_forces(tmp_path):
    test, _ = make_synthetic_test(SyntheticSpec())
    plain = reduce_test(test)
    flat = dataclasses.replace(test, setup=dataclasses.replace(
        test.setup, specimen_flat_angle_deg=30.0))
    flattened = reduce_test(flat)
    assert flattened.P1_N == pytest.approx(plain.P1_N)
    assert flattened.peak_stress_MPa == pytest.approx(
        plain.peak_stress_MPa * flattened_disc_factor(30.0), rel=1e-9)
    # the angle survives the measured-data format
    write_test(tmp_path / "t", flat)
    assert json.loads((tmp_path / "t" / "test.json").read_text())["specimen_flat_angle_deg"] == 30
    assert load_test(tmp_path / "t").setup.specimen_flat_angle_deg == 30.0


@pytest.mark.parametrize("value, message", [
    (75.0, "outside 0 to 60 degrees"),
    (-5.0, "must not be negative"),
    ("20", "must be a number"),
])
def test_a_bad_angle_in_test_json_is_refused(tmp_path, value, message):
    test, _ = make_synthetic_test(SyntheticSpec())
    write_test(tmp_path / "t", test)
    path = tmp_path / "t" / "test.json"
    raw = json.loads(path.read_text())
    raw["specimen_flat_angle_deg"] = value
    path.write_text(json.dumps(raw))
    with pytest.raises(DataFormatError, match=message):
        load_test(tmp_path / "t")


def test_a_run_directory_gives_the_angle_of_its_fix_command():
    log = ("fix             inc all shpb/bar incident y pulse halfsine 3e8 2e-4 contact hertz "
           "surface cylinder z 0 0 0.005 0 0.005 specimen 5e11 0.25 flat 20 output x.csv\n"
           "fix             tra all shpb/bar transmitted y contact hertz surface cylinder z 0 0 "
           "0.005 0 0.005 specimen 5e11 0.25 flat 20\n")
    assert flat_angle(log) == 20.0
    assert flat_angle(log.replace(" flat 20", "")) is None
    assert flat_angle("fix inc all shpb/bar incident y flat 0\n") is None
