// Unit tests of the Pochhammer-Chree first-mode dispersion and the FFT propagation.
// Bar of the study: steel, 19 mm diameter, E = 190 GPa, rho = 7850 kg/m^3, nu = 0.3.

#include "shpb_dispersion.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

using PeriShpb::PochhammerChreeDispersion;
using PeriShpb::PropagationDirection;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double poisson = 0.3;
constexpr double radius = 0.0095;
const double bar_wave_speed = std::sqrt(190.0e9 / 7850.0);

// The tabulation is the slow part; share one table among the tests.
const PochhammerChreeDispersion &study_bar()
{
  static const PochhammerChreeDispersion dispersion(poisson, radius, bar_wave_speed);
  return dispersion;
}

// Bancroft's (1941) form of the frequency equation, written independently of the library:
// (x-1)^2 F(h) - (b x - 1)(x - F(k)) with x = (1+nu)(c/c0)^2, b = (1-2nu)/(1-nu),
// (ha)^2 = (ka)^2 (b x - 1), (ka)^2 -> (ka)^2 (2x - 1) and F(y) = y J0(y)/J1(y) (even in y).
double bancroft(double nu, double a_over_lambda, double ratio)
{
  const auto even_ratio = [](double q) {
    const double y = std::sqrt(std::fabs(q));
    if (q > 0.0) return y * std::cyl_bessel_j(0.0, y) / std::cyl_bessel_j(1.0, y);
    return y * std::cyl_bessel_i(0.0, y) / std::cyl_bessel_i(1.0, y);
  };
  const double x = (1.0 + nu) * ratio * ratio;
  const double b = (1.0 - 2.0 * nu) / (1.0 - nu);
  const double ka2 = std::pow(2.0 * pi * a_over_lambda, 2);
  return (x - 1.0) * (x - 1.0) * even_ratio(ka2 * (b * x - 1.0)) -
      (b * x - 1.0) * (x - even_ratio(ka2 * (2.0 * x - 1.0)));
}

double energy_centroid(const std::vector<double> &signal, double sample_interval)
{
  double weighted = 0.0, total = 0.0;
  for (std::size_t i = 0; i < signal.size(); ++i) {
    weighted += static_cast<double>(i) * sample_interval * signal[i] * signal[i];
    total += signal[i] * signal[i];
  }
  return weighted / total;
}

double energy(const std::vector<double> &signal)
{
  double total = 0.0;
  for (double value : signal) total += value * value;
  return total;
}

}    // namespace

// ------------------------------------------------------------------------- frequency equation

TEST(Dispersion, RayleighApproximationAtSmallRadiusOverWavelength)
{
  for (double x : {0.005, 0.01, 0.02, 0.05}) {
    const double exact = PeriShpb::first_mode_velocity_ratio(poisson, x);
    const double rayleigh = PeriShpb::rayleigh_rod_approximation(poisson, x);
    // Rayleigh's formula is the O(x^2) term; the remainder is O(x^4) (~5.6 x^4 for nu = 0.3).
    EXPECT_LT(std::fabs(exact - rayleigh), 8.0 * std::pow(x, 4)) << x;
    EXPECT_NEAR((1.0 - exact) / (1.0 - rayleigh), 1.0, 8.0 * x * x) << x;
  }
  EXPECT_EQ(PeriShpb::first_mode_velocity_ratio(poisson, 0.0), 1.0);
}

TEST(Dispersion, KnownValuesAgreeWithBancroftForm)
{
  // Computed from the exact equation (see shpb_dispersion.h). The often quoted "c/c0 ~ 0.9
  // near a/Lambda ~ 0.3" is loose: 0.9 is reached at a/Lambda ~ 0.27, 0.87 at 0.3.
  EXPECT_NEAR(PeriShpb::first_mode_velocity_ratio(poisson, 0.27), 0.90035, 2e-5);
  EXPECT_NEAR(PeriShpb::first_mode_velocity_ratio(poisson, 0.3), 0.86964, 2e-5);
  EXPECT_NEAR(PeriShpb::first_mode_velocity_ratio(poisson, 0.5), 0.68814, 2e-5);
  for (double nu : {0.29, 0.3}) {
    for (double x : {0.1, 0.3, 0.5, 1.0, 2.0}) {
      const double root = PeriShpb::first_mode_velocity_ratio(nu, x);
      const double scale = std::fabs(PeriShpb::pochhammer_frequency_function(nu, x, root + 1e-3));
      EXPECT_LT(std::fabs(PeriShpb::pochhammer_frequency_function(nu, x, root)), 1e-10 * scale);
      // The independent form changes sign across the root.
      EXPECT_LT(bancroft(nu, x, root - 1e-7) * bancroft(nu, x, root + 1e-7), 0.0) << nu << " " << x;
    }
  }
}

TEST(Dispersion, HighFrequencyLimitIsRayleighSurfaceWave)
{
  const double rayleigh = PeriShpb::rayleigh_surface_wave_ratio(poisson);
  // cR/cT = 0.92741 for nu = 0.3; Viktorov's fit (0.87 + 1.12 nu)/(1 + nu) is within 1e-3.
  const double shear_ratio = 1.0 / std::sqrt(2.0 * (1.0 + poisson));
  EXPECT_NEAR(rayleigh / shear_ratio, 0.92741, 1e-5);
  EXPECT_NEAR(rayleigh / shear_ratio, (0.87 + 1.12 * poisson) / (1.0 + poisson), 1e-3);

  double previous_gap = 1.0;
  for (double x : {4.0, 8.0, 16.0}) {
    const double gap = std::fabs(PeriShpb::first_mode_velocity_ratio(poisson, x) - rayleigh);
    EXPECT_LT(gap, 2.5e-3) << x;
    EXPECT_LT(gap, previous_gap) << x;    // converging
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 1e-3);
}

// ---------------------------------------------------------------------------------- the table

TEST(Dispersion, TableMatchesExactRootsAndIsMonotoneInFrequency)
{
  const PochhammerChreeDispersion &bar = study_bar();
  const std::vector<double> &x = bar.table_a_over_lambda();
  const std::vector<double> &ratio = bar.table_velocity_ratio();
  for (std::size_t i :
       {std::size_t(1), std::size_t(50), std::size_t(120), std::size_t(400), std::size_t(1999)})
    EXPECT_NEAR(ratio[i], PeriShpb::first_mode_velocity_ratio(poisson, x[i]), 1e-12) << x[i];
  for (double probe : {0.1234, 0.3011, 0.777})
    EXPECT_NEAR(bar.velocity_ratio_at_a_over_lambda(probe),
                PeriShpb::first_mode_velocity_ratio(poisson, probe), 1e-5);
  const std::vector<double> &frequency = bar.table_normalised_frequency();
  EXPECT_TRUE(std::is_sorted(frequency.begin(), frequency.end()));

  // Group velocity from the table against differences of exact roots.
  for (double probe : {0.05, 0.2, 0.4, 1.0}) {
    const double f = probe * PeriShpb::first_mode_velocity_ratio(poisson, probe);
    EXPECT_NEAR(bar.group_velocity_ratio_at_normalised_frequency(f),
                PeriShpb::first_mode_group_velocity_ratio(poisson, probe), 1e-4)
        << probe;
  }
  // Dimensional accessors: 100 kHz in the study bar.
  const double f_hz = 1.0e5;
  EXPECT_NEAR(bar.phase_velocity(f_hz) / bar_wave_speed,
              bar.velocity_ratio_at_normalised_frequency(f_hz * radius / bar_wave_speed), 1e-15);
  EXPECT_LT(bar.phase_velocity(f_hz), bar_wave_speed);
}

// ---------------------------------------------------------------------------------- propagation

TEST(Dispersion, ForwardThenBackwardIsIdentity)
{
  const PochhammerChreeDispersion &bar = study_bar();
  const double dt = 1.0e-7;
  // A smooth (Hann) pulse in a window long enough that the slowest, Airy-phase part stays
  // inside it. (Sampled kinks put content up to Nyquist whose tails leave a finite window;
  // a 300-sample half-sine comes back to ~1e-6.)
  std::vector<double> signal(6000, 0.0);
  for (std::size_t i = 200; i < 500; ++i) signal[i] = std::pow(std::sin(pi * (i - 200) / 300.0), 2);
  const std::vector<double> dispersed =
      bar.propagate(signal, dt, 0.6, PropagationDirection::Forward);
  const std::vector<double> restored =
      bar.propagate(dispersed, dt, 0.6, PropagationDirection::Backward);
  double worst = 0.0;
  for (std::size_t i = 0; i < signal.size(); ++i)
    worst = std::max(worst, std::fabs(restored[i] - signal[i]));
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(bar.propagate(signal, dt, 0.0, PropagationDirection::Forward), signal);
}

TEST(Dispersion, ShortPulseGrowsTrailingOscillation)
{
  // A 10 us half-sine (energy up to f a/c0 ~ 0.3) after 1 m of bar, in the frame moving at c0.
  const PochhammerChreeDispersion &bar = study_bar();
  const double dt = 1.0e-7;
  const std::size_t start = 500, width = 100;
  std::vector<double> signal(6000, 0.0);
  for (std::size_t i = 0; i <= width; ++i) signal[start + i] = std::sin(pi * i / double(width));
  const std::vector<double> out = bar.propagate(signal, dt, 1.0, PropagationDirection::Forward);

  // Every component is slower than c0, so little arrives ahead of the 1D arrival: only the
  // Airy-type smoothing of the front, over (3 z nu^2 a^2 / 4 c0^3)^(1/3) ~ 3.7 us here.
  double ahead = 0.0;
  for (std::size_t i = 0; i + 150 < start; ++i) ahead = std::max(ahead, std::fabs(out[i]));
  EXPECT_LT(ahead, 1e-3);
  double energy_ahead = 0.0, energy_behind = 0.0;
  for (std::size_t i = 0; i + 50 < start; ++i) energy_ahead += out[i] * out[i];
  for (std::size_t i = start + width + 50; i < out.size(); ++i) energy_behind += out[i] * out[i];
  EXPECT_GT(energy_behind, 0.1 * energy(signal));    // a fifth of the energy trails
  EXPECT_GT(energy_behind, 100.0 * energy_ahead);

  // Behind the pulse the high frequencies trail as an oscillation of growing frequency.
  const double peak = *std::max_element(out.begin(), out.end());
  EXPECT_LT(peak, 0.99);
  int sign_changes = 0;
  double previous = 0.0;
  for (std::size_t i = start + width; i < start + width + 600; ++i) {
    if (std::fabs(out[i]) < 0.01 * peak) continue;
    if (previous != 0.0 && (out[i] > 0.0) != (previous > 0.0)) ++sign_changes;
    previous = out[i];
  }
  EXPECT_GE(sign_changes, 3);
  EXPECT_NEAR(energy(out), energy(signal), 1e-6 * energy(signal));    // phase-only filter
}

TEST(Dispersion, ToneBurstArrivesWithTheGroupDelay)
{
  const PochhammerChreeDispersion &bar = study_bar();
  const double dt = 1.0e-7;
  const double centre_frequency = 0.15 * bar_wave_speed / radius;    // f a/c0 = 0.15, ~78 kHz
  const double envelope_width = 4.0 / centre_frequency;
  const double centre = 6.0 * envelope_width;
  std::vector<double> burst(static_cast<std::size_t>(14.0 * envelope_width / dt), 0.0);
  for (std::size_t i = 0; i < burst.size(); ++i) {
    const double t = static_cast<double>(i) * dt - centre;
    burst[i] = std::exp(-0.5 * t * t / (envelope_width * envelope_width)) *
        std::sin(2.0 * pi * centre_frequency * t);
  }
  const double distance = 1.0;
  const std::vector<double> out = bar.propagate(burst, dt, distance, PropagationDirection::Forward);

  // Dispersive part of the group delay at the centre frequency (1D transit removed).
  const double group_velocity = bar.group_velocity(centre_frequency);
  const double expected_delay = distance * (1.0 / group_velocity - 1.0 / bar_wave_speed);
  const double delay = energy_centroid(out, dt) - energy_centroid(burst, dt);
  EXPECT_GT(expected_delay, 5e-6);
  EXPECT_NEAR(delay, expected_delay, 0.01 * expected_delay);    // 0.3% seen
  // The phase travels faster than the envelope: the phase delay is smaller.
  const double phase_delay =
      distance * (1.0 / bar.phase_velocity(centre_frequency) - 1.0 / bar_wave_speed);
  EXPECT_LT(phase_delay, 0.8 * expected_delay);
}

// ------------------------------------------------------------------------- finite records

TEST(Dispersion, RecordEndingOnAPlateauPropagatesLikeTheSignalItBegins)
{
  // A gauge record cut off while the wave is still large (a reflected wave at the end of a
  // run): a smooth rise to a slowly varying plateau, cut at `cut`. The signal it is the
  // beginning of carries on along the plateau and falls smoothly to 0 much later, so
  // propagating it (zero padding is exact for it) is the reference.
  const PochhammerChreeDispersion &bar = study_bar();
  const double dt = 1.0e-7, distance = 0.6;
  const std::size_t rise_start = 500, rise = 300, cut = 3000, fall_start = 5000, fall = 400;
  std::vector<double> full(9000, 0.0);
  for (std::size_t i = rise_start; i < fall_start + fall; ++i) {
    const double up =
        i < rise_start + rise ? std::pow(std::sin(0.5 * pi * (i - rise_start) / rise), 2) : 1.0;
    const double down = i < fall_start ? 1.0
                                       : std::pow(std::cos(0.5 * pi * (i - fall_start) / fall), 2);
    full[i] = up * down * (1.0 + 0.2 * std::sin(2.0 * pi * (double(i) - 1000.0) / 1800.0));
  }
  const std::vector<double> record(full.begin(), full.begin() + cut);
  ASSERT_GT(std::fabs(record.back()), 0.8);
  std::vector<double> reference = bar.propagate(full, dt, distance, PropagationDirection::Forward);
  reference.resize(cut);
  const std::vector<double> continued =
      bar.propagate_record(record, dt, distance, PropagationDirection::Forward);
  const std::vector<double> zero_padded =
      bar.propagate(record, dt, distance, PropagationDirection::Forward);
  ASSERT_EQ(continued.size(), record.size());

  // The span the continuation still reaches: the Airy-type smoothing of a front, a few
  // (3 z nu^2 a^2 / 4 c0^3)^(1/3) = 3.1 us here (3.4 of them at the default tolerance 1e-3).
  const double airy = std::cbrt(3.0 * distance * poisson * poisson * radius * radius /
                                (4.0 * std::pow(bar_wave_speed, 3)));
  const double reach = bar.continuation_reach(dt, distance, PropagationDirection::Forward);
  EXPECT_GT(reach, 2.0 * airy);
  EXPECT_LT(reach, 6.0 * airy);
  const std::size_t trusted = cut - static_cast<std::size_t>(std::ceil(reach / dt));

  double worst_continued = 0.0, worst_zero_trusted = 0.0, worst_zero = 0.0, end_continued = 0.0;
  for (std::size_t i = 0; i < cut; ++i) {
    const double zero_error = std::fabs(zero_padded[i] - reference[i]);
    worst_zero = std::max(worst_zero, zero_error);
    if (i < trusted) {
      worst_continued = std::max(worst_continued, std::fabs(continued[i] - reference[i]));
      worst_zero_trusted = std::max(worst_zero_trusted, zero_error);
    } else {
      end_continued = std::max(end_continued, std::fabs(continued[i] - reference[i]));
    }
  }
  // The trusted part is the longer signal's to 1e-4 of the plateau (5e-6 seen; the plateau
  // departs from the held value by up to 0.4 after the cut, and 1e-3 of that bounds it) ...
  EXPECT_LT(worst_continued, 1e-4);
  // ... where zero padding is off by a third of the plateau at the end (0.39 seen: the
  // record's end is a step down to 0 for it), and by 1e-3 even in the trusted part.
  EXPECT_GT(worst_zero, 0.25);
  EXPECT_GT(worst_zero_trusted, 1e-4);
  // Even the samples the continuation reaches are far better than zero padding's (4e-3).
  EXPECT_LT(end_continued, 0.1 * worst_zero);
  std::printf("continuation reach %.2f us (%.2f Airy scales); trusted part: continued %.1e, "
              "zero padded %.1e; last %.2f us: continued %.1e, zero padded %.1e\n",
              reach * 1e6, reach / airy, worst_continued, worst_zero_trusted, reach * 1e6,
              end_continued, worst_zero);
}

TEST(Dispersion, RecordContinuationLeavesCompleteSignalsAlone)
{
  // A record that already ends at 0 continues at 0: propagate_record is then propagate (to
  // the round-off of the different FFT lengths).
  const PochhammerChreeDispersion &bar = study_bar();
  const double dt = 1.0e-7;
  std::vector<double> signal(3000, 0.0);
  for (std::size_t i = 200; i < 500; ++i) signal[i] = std::pow(std::sin(pi * (i - 200) / 300.0), 2);
  const std::vector<double> a =
      bar.propagate_record(signal, dt, 0.6, PropagationDirection::Forward);
  const std::vector<double> b = bar.propagate(signal, dt, 0.6, PropagationDirection::Forward);
  for (std::size_t i = 0; i < signal.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9) << i;
  EXPECT_EQ(bar.propagate_record(signal, dt, 0.0, PropagationDirection::Forward), signal);
  EXPECT_EQ(bar.continuation_reach(dt, 0.0, PropagationDirection::Forward), 0.0);
  // Backward the step's oscillation leads: the continuation reaches much further back.
  EXPECT_GT(bar.continuation_reach(dt, 0.6, PropagationDirection::Backward),
            3.0 * bar.continuation_reach(dt, 0.6, PropagationDirection::Forward));
}

TEST(Dispersion, BadSampleIntervalOrDistanceIsRefusedByEveryPropagation)
{
  const auto &bar = study_bar();
  const std::vector<double> signal(64, 1.0);
  const auto forward = PropagationDirection::Forward;
  for (double dt : {0.0, -1e-7, std::nan("")}) {
    EXPECT_THROW(bar.propagate(signal, dt, 0.6, forward), std::invalid_argument);
    EXPECT_THROW(bar.propagate_record(signal, dt, 0.6, forward), std::invalid_argument);
    EXPECT_THROW(bar.continuation_reach(dt, 0.6, forward), std::invalid_argument);
  }
  for (double distance : {-0.1, std::nan("")}) {
    EXPECT_THROW(bar.propagate(signal, 1e-7, distance, forward), std::invalid_argument);
    EXPECT_THROW(bar.propagate_record(signal, 1e-7, distance, forward), std::invalid_argument);
    EXPECT_THROW(bar.continuation_reach(1e-7, distance, forward), std::invalid_argument);
  }
}
