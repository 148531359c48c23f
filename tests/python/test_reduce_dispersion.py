"""peri_shpb.dispersion: the first Pochhammer-Chree mode and the per-frequency propagation,
against known values and against the C++ kernel of fix shpb/bar (compiled here)."""

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from peri_shpb.dispersion import (BACKWARD, FORWARD, PochhammerChreeDispersion,
                                  first_mode_velocity_ratio, rayleigh_surface_wave_ratio)

REPO_ROOT = Path(__file__).resolve().parents[2]
KERNEL = REPO_ROOT / "src" / "PERI-SHPB"
C0_STEEL = math.sqrt(190e9 / 7850.0)


def test_first_mode_matches_the_published_values_and_its_limits():
    # the values quoted in shpb_dispersion.h (nu = 0.30), to their 5 digits
    x = np.array([0.1, 0.2, 0.27, 0.3, 0.5, 1.0])
    expected = [0.99054, 0.95411, 0.90035, 0.86964, 0.68814, 0.58524]
    np.testing.assert_allclose(first_mode_velocity_ratio(0.3, x), expected, atol=6e-6)
    # Rayleigh's long-wave approximation, error ~5.6 (a/Lambda)^4
    small = np.array([0.005, 0.01, 0.02])
    error = first_mode_velocity_ratio(0.3, small) - (1 - 0.09 * math.pi ** 2 * small ** 2)
    assert np.all(np.abs(error) < 6 * small ** 4)
    # the short-wave limit is the Rayleigh surface wave (0.57516 c0 for nu = 0.3)
    assert rayleigh_surface_wave_ratio(0.3) == pytest.approx(0.57516, abs=1e-5)
    assert first_mode_velocity_ratio(0.3, 50.0) == pytest.approx(0.57516, abs=3e-4)
    with pytest.raises(ValueError, match="Poisson"):
        first_mode_velocity_ratio(0.5, 0.1)


def _half_sine(t, start, duration):
    phase = (t - start) / duration
    return np.where((phase >= 0) & (phase <= 1), np.sin(np.pi * phase), 0.0)


def test_backward_undoes_forward_and_slow_waves_pass_unchanged():
    bar = PochhammerChreeDispersion(0.29, 0.0095, C0_STEEL)
    dt = 0.1e-6
    t = np.arange(4000) * dt
    # a smooth 10 us pulse (sin^2: no kink, so nothing is left past the record's end) has
    # content up to a/Lambda ~ 0.4 and disperses
    short = _half_sine(t, 20e-6, 10e-6) ** 2
    forward = bar.propagate(short, dt, 0.6, FORWARD)
    assert np.max(np.abs(forward - short)) > 0.2
    np.testing.assert_allclose(bar.propagate(forward, dt, 0.6, BACKWARD), short, atol=1e-8)
    # a smooth 2 ms pulse has a/Lambda < 0.005 in its spectrum: c within 3e-6 of c0
    long_pulse = _half_sine(np.arange(40000) * dt, 0.2e-3, 2e-3) ** 2
    np.testing.assert_allclose(bar.propagate(long_pulse, dt, 0.6, FORWARD), long_pulse,
                               atol=3e-5)
    # energy trails the 1D arrival: the dispersed short pulse peaks later and lower
    assert t[np.argmax(forward)] > t[np.argmax(short)] and forward.max() < 0.9


def test_record_continuation_removes_the_end_step():
    """A record cut off on a plateau: zero padding makes the forward output end at ~2/3 of
    the plateau (the Airy integral of the step it adds); the held continuation does not."""
    bar = PochhammerChreeDispersion(0.3, 0.0095, C0_STEEL)
    dt = 0.1e-6
    t = np.arange(3000) * dt
    ramp = np.clip((t - 20e-6) / 10e-6, 0.0, 1.0)     # on its plateau at the end
    padded = bar.propagate(ramp, dt, 0.6, FORWARD)
    continued = bar.propagate_record(ramp, dt, 0.6, FORWARD)
    assert padded[-1] == pytest.approx(2 / 3, abs=0.05)
    assert continued[-1] == pytest.approx(1.0, abs=1e-3)
    reach = bar.continuation_reach(dt, 0.6, FORWARD)
    airy = (3 * 0.6 * 0.09 * 0.0095 ** 2 / (4 * C0_STEEL ** 3)) ** (1 / 3)
    assert 2 * airy < reach < 5 * airy


DRIVER = r"""
#include "shpb_dispersion.h"
#include <cstdio>
#include <vector>
using namespace PeriShpb;
int main() {
  double nu, radius, c0, dt, z; int n;
  if (std::scanf("%lf %lf %lf %lf %lf %d", &nu, &radius, &c0, &dt, &z, &n) != 6) return 1;
  std::vector<double> s(n);
  for (int i = 0; i < n; i++) if (std::scanf("%lf", &s[i]) != 1) return 1;
  PochhammerChreeDispersion pc(nu, radius, c0);
  const auto &r = pc.table_velocity_ratio();
  const auto &g = pc.table_group_velocity_ratio();
  for (size_t i = 0; i < r.size(); i++) std::printf("T %.17g %.17g\n", r[i], g[i]);
  for (auto dir : {PropagationDirection::Forward, PropagationDirection::Backward}) {
    auto a = pc.propagate(s, dt, z, dir);
    auto b = pc.propagate_record(s, dt, z, dir);
    for (int i = 0; i < n; i++) std::printf("P %.17g %.17g\n", a[i], b[i]);
    std::printf("R %.17g\n", pc.continuation_reach(dt, z, dir));
  }
  for (double f : {1e3, 5e4, 1e5, 3e5, 1e6, 5e6})
    std::printf("V %.17g %.17g\n", pc.phase_velocity(f), pc.group_velocity(f));
}
"""


@pytest.fixture(scope="module")
def kernel_driver(tmp_path_factory):
    """The C++ kernel of fix shpb/bar, compiled with a small driver (no LAMMPS needed)."""
    compiler = shutil.which("g++") or shutil.which("c++")
    if compiler is None or not Path("/usr/include/fftw3.h").exists():
        pytest.skip("needs a C++17 compiler and FFTW3 headers to build the C++ kernel")
    where = tmp_path_factory.mktemp("kernel")
    (where / "driver.cpp").write_text(DRIVER)
    build = subprocess.run([compiler, "-std=c++17", "-O2", f"-I{KERNEL}", "driver.cpp",
                            str(KERNEL / "shpb_dispersion.cpp"), "-lfftw3", "-o", "driver"],
                           cwd=where, capture_output=True, text=True, timeout=300)
    assert build.returncode == 0, build.stderr
    return where / "driver"


def test_python_and_cpp_kernels_agree_to_round_off(kernel_driver):
    nu, radius, c0, dt, z = 0.29, 0.0095, 4919.7, 1e-7, 0.6
    t = np.arange(3000) * dt
    # a short pulse (disperses), and a step still on at the end (exercises the continuation)
    signal = _half_sine(t, 20e-6, 40e-6) + 0.5 * (t > 250e-6)
    text = f"{nu} {radius} {c0} {dt} {z} {signal.size}\n" + "\n".join(map(repr, signal))
    run = subprocess.run([str(kernel_driver)], input=text, capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 0, run.stderr
    rows = {key: [] for key in "TPRV"}
    for line in run.stdout.splitlines():
        key, *values = line.split()
        rows[key].append([float(v) for v in values])
    table, prop = np.array(rows["T"]), np.array(rows["P"])
    bar = PochhammerChreeDispersion(nu, radius, c0)
    # roots: round-off; group velocity: the kernel's own central differences of the
    # frequency function carry ~1e-9 of Bessel-library round-off
    np.testing.assert_allclose(bar.table_velocity_ratio, table[:, 0], rtol=0, atol=1e-14)
    np.testing.assert_allclose(bar.table_group_velocity_ratio, table[:, 1], rtol=0, atol=1e-8)
    for k, direction in enumerate((FORWARD, BACKWARD)):
        cpp = prop[k * t.size:(k + 1) * t.size]
        ours = bar.propagate(signal, dt, z, direction)
        assert np.max(np.abs(ours - signal)) > 0.1          # dispersion is visible ...
        np.testing.assert_allclose(ours, cpp[:, 0], atol=1e-7)   # ... and the same
        np.testing.assert_allclose(bar.propagate_record(signal, dt, z, direction), cpp[:, 1],
                                   atol=1e-7)
        assert bar.continuation_reach(dt, z, direction) == pytest.approx(rows["R"][k][0],
                                                                         abs=1e-12)
    velocities = np.array(rows["V"])
    f = np.array([1e3, 5e4, 1e5, 3e5, 1e6, 5e6])
    np.testing.assert_allclose(bar.phase_velocity(f), velocities[:, 0], rtol=1e-10)
    np.testing.assert_allclose(bar.group_velocity(f), velocities[:, 1], rtol=1e-8)
