"""Each effect of simulate --effect changes the simulated test the way its physics says, at
the quick resolution and one fixed pulse (the planting side of issue 6): a rate-dependent
G_c raises the peak by the G_c it sets (the log shows it), a softer specimen has a smaller
micro-modulus and strains faster, a compliant contact loads the disc more slowly, and
dispersion reshapes the bar waves."""

import re
import sys

import numpy as np
import pytest

from lmprun import ROOT

sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.data import load_test  # noqa: E402
from peri_shpb.reduce import reduce_test  # noqa: E402
from peri_shpb.simulate import RESOLUTIONS, parse_effects, run_once  # noqa: E402

RATE, AMPLITUDE, DURATION, TMAX = 30.0, 300e6, 100e-6, 30e-6


def simulated(workdir, *effects, material="ZrB2-SiC-static"):
    result = run_once(AMPLITUDE, RESOLUTIONS["quick"], RATE, workdir, 1, DURATION, TMAX,
                      material, True, parse_effects(effects))
    log = (workdir / "log.lammps").read_text()
    return result, reduce_test(load_test(workdir)), log


@pytest.fixture(scope="module")
def baseline(tmp_path_factory):
    return simulated(tmp_path_factory.mktemp("baseline"))


def stress_at(reduction, t_after_arrival):
    t = reduction.time_s - reduction.incident_arrival_s
    return float(np.interp(t_after_arrival, t, reduction.stress_MPa))


def log_gc(log):
    return float(re.search(r"at rate \S+: G_c = (\S+)", log).group(1))


def test_rate_dependent_gc_sets_the_law_and_raises_the_peak(baseline, tmp_path):
    base, base_red, base_log = baseline
    assert "G_c = 43.8" in base_log
    linear, linear_red, linear_log = simulated(tmp_path / "lin", "rate_gc_linear=27.13")
    power, power_red, power_log = simulated(tmp_path / "pow", "rate_gc_power=1")
    assert log_gc(linear_log) == pytest.approx(27.13 * RATE + 43.80, rel=1e-6)
    assert log_gc(power_log) == pytest.approx(43.80 * (1 + RATE / 10.0), rel=1e-6)
    # G_c 19.6x and 4x the baseline's: PMB strength grows like sqrt(G_c), less inertia
    assert linear_red.peak_stress_MPa > 2.5 * base_red.peak_stress_MPa
    assert 1.4 * base_red.peak_stress_MPa < power_red.peak_stress_MPa \
        < linear_red.peak_stress_MPa


def test_a_softer_specimen_has_a_smaller_micro_modulus_and_strains_faster(baseline, tmp_path):
    _, base_red, base_log = baseline
    _, soft_red, soft_log = simulated(tmp_path / "soft", "specimen_modulus=300")
    c_base = float(re.search(r"c = (\S+) delta", base_log).group(1))
    c_soft = float(re.search(r"c = (\S+) delta", soft_log).group(1))
    assert c_soft / c_base == pytest.approx(300 / 500, rel=1e-6)
    # 17% faster here: the strain per stress grows 5/3, the stress rate falls with the
    # impedance the bars see
    assert soft_red.strain_rate_per_s > 1.1 * base_red.strain_rate_per_s


def test_a_compliant_contact_loads_the_disc_more_slowly(baseline, tmp_path):
    _, base_red, _ = baseline
    _, soft_red, log = simulated(tmp_path / "contact", "contact_compliance=2")
    assert "stiffness" in log
    assert stress_at(soft_red, 5e-6) < 0.8 * stress_at(base_red, 5e-6)


def test_bar_dispersion_reshapes_the_waves(baseline, tmp_path):
    base, base_red, _ = baseline
    disp, disp_red, _ = simulated(tmp_path / "disp", "bar_dispersion=40")
    assert "dispersion yes" in (tmp_path / "disp" / "incident_bar.csv").read_text()[:2000]
    assert "dispersion no" in (base.directory / "incident_bar.csv").read_text()[:2000]
    t = base_red.time_s
    incident = np.interp(t, disp_red.time_s, disp_red.incident_strain)
    change = np.max(np.abs(incident - base_red.incident_strain))
    assert change > 1e-3 * np.max(np.abs(base_red.incident_strain))
