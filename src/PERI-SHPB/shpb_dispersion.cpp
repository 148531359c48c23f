/* ----------------------------------------------------------------------
   PERI-SHPB: Pochhammer-Chree dispersion and FFT propagation (see shpb_dispersion.h).
------------------------------------------------------------------------- */

#include "shpb_dispersion.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <functional>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace PeriShpb {

namespace {

  constexpr double pi = 3.14159265358979323846;
  constexpr double max_supported_a_over_lambda = 50.0;

  void check_poisson(double poisson)
  {
    if (!std::isfinite(poisson) || poisson <= -1.0 || poisson >= 0.5)
      throw std::invalid_argument("shpb dispersion: Poisson's ratio must lie in (-1, 0.5)");
  }

  // Even functions of alpha (argument given as q = alpha^2, radius a = 1), real for q of
  // either sign: J_n(i y) = i^n I_n(y).
  double alpha_j1(double q)    // alpha J1(alpha)
  {
    if (q > 0.0) return std::sqrt(q) * std::cyl_bessel_j(1.0, std::sqrt(q));
    if (q < 0.0) return -std::sqrt(-q) * std::cyl_bessel_i(1.0, std::sqrt(-q));
    return 0.0;
  }

  double j0_even(double q)    // J0(alpha)
  {
    if (q > 0.0) return std::cyl_bessel_j(0.0, std::sqrt(q));
    if (q < 0.0) return std::cyl_bessel_i(0.0, std::sqrt(-q));
    return 1.0;
  }

  double j1_over_argument(double q)    // J1(beta) / beta
  {
    const double root = std::sqrt(std::fabs(q));
    if (root < 1e-4) return 0.5 - q / 16.0;    // series; avoids 0/0
    if (q > 0.0) return std::cyl_bessel_j(1.0, root) / root;
    return std::cyl_bessel_i(1.0, root) / root;
  }

  // Illinois (modified regula falsi) on a bracket with f(lo), f(hi) of opposite sign; falls
  // back to bisection whenever the secant point is not strictly inside the bracket.
  double refine_root(const std::function<double(double)> &f, double lo, double f_lo, double hi,
                     double f_hi)
  {
    int side = 0;
    for (int iteration = 0; iteration < 300; ++iteration) {
      if (hi - lo <= 2e-16 * std::max(1.0, std::fabs(lo))) break;
      double x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
      if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
      const double f_x = f(x);
      if (f_x == 0.0) return x;
      if ((f_x > 0.0) == (f_hi > 0.0)) {
        hi = x;
        f_hi = f_x;
        if (side == 1) f_lo *= 0.5;
        side = 1;
      } else {
        lo = x;
        f_lo = f_x;
        if (side == -1) f_hi *= 0.5;
        side = -1;
      }
    }
    return std::fabs(f_lo) < std::fabs(f_hi) ? lo : hi;
  }

  // Smallest odd n >= minimum whose prime factors are 3, 5 and 7: FFTW is fast on these, and
  // an odd length has no Nyquist bin, so Backward undoes Forward exactly.
  std::size_t odd_smooth_length(std::size_t minimum)
  {
    for (std::size_t n = minimum | 1U;; n += 2) {
      std::size_t rest = n;
      for (std::size_t factor : {3U, 5U, 7U})
        while (rest % factor == 0) rest /= factor;
      if (rest == 1) return n;
    }
  }

  // The arguments that propagate(), propagate_record() and continuation_reach() share.
  void check_propagation_arguments(double sample_interval, double distance)
  {
    if (!std::isfinite(sample_interval) || sample_interval <= 0.0)
      throw std::invalid_argument("shpb dispersion: sample interval must be positive");
    if (!std::isfinite(distance) || distance < 0.0)
      throw std::invalid_argument("shpb dispersion: propagation distance must be >= 0");
  }

  struct FftwDeleter {
    void operator()(void *memory) const { fftw_free(memory); }
  };
  struct PlanDeleter {
    void operator()(fftw_plan plan) const { fftw_destroy_plan(plan); }
  };
  using FftwPlan = std::unique_ptr<std::remove_pointer_t<fftw_plan>, PlanDeleter>;

}    // namespace

// ---------------------------------------------------------------------------------------------

double pochhammer_frequency_function(double poisson, double a_over_lambda, double velocity_ratio)
{
  // With a = 1 and c = r c0: (alpha a)^2 = (ka)^2 (r^2 c0^2/cL^2 - 1), likewise for beta with
  // cT, where c0^2/cL^2 = (1+nu)(1-2nu)/(1-nu) and c0^2/cT^2 = 2(1+nu).
  const double ka = 2.0 * pi * a_over_lambda;
  const double k2 = ka * ka;
  const double r2 = velocity_ratio * velocity_ratio;
  const double alpha2 = k2 * (r2 * (1.0 + poisson) * (1.0 - 2.0 * poisson) / (1.0 - poisson) - 1.0);
  const double beta2 = k2 * (r2 * 2.0 * (1.0 + poisson) - 1.0);
  const double a_j1 = alpha_j1(alpha2);
  const double shear_term = beta2 - k2;
  return 2.0 * (beta2 + k2) * a_j1 * j1_over_argument(beta2) -
      shear_term * shear_term * j0_even(alpha2) * j1_over_argument(beta2) -
      4.0 * k2 * a_j1 * j0_even(beta2);
}

double first_mode_velocity_ratio(double poisson, double a_over_lambda)
{
  check_poisson(poisson);
  if (!std::isfinite(a_over_lambda) || a_over_lambda < 0.0)
    throw std::invalid_argument("shpb dispersion: a/Lambda must be >= 0");
  // Beyond this the unscaled I0, I1 products overflow; c is within 3e-4 of cR there anyway.
  if (a_over_lambda > max_supported_a_over_lambda)
    throw std::invalid_argument("shpb dispersion: a/Lambda above 50 is not supported");
  if (a_over_lambda == 0.0) return 1.0;
  const auto f = [&](double r) {
    return pochhammer_frequency_function(poisson, a_over_lambda, r);
  };

  // At fixed wavenumber the modes are ordered by frequency, i.e. by phase velocity, so the
  // first mode is the lowest root. It lies just below cR at worst, and below c0.
  const double step = 1e-3;
  double lo = 0.95 * rayleigh_surface_wave_ratio(poisson);
  double f_lo = f(lo);
  for (double hi = lo + step; hi < 1.0 + 2.0 * step; hi += step) {
    const double f_hi = f(hi);
    if (f_hi == 0.0) return hi;
    if ((f_hi > 0.0) != (f_lo > 0.0)) return refine_root(f, lo, f_lo, hi, f_hi);
    lo = hi;
    f_lo = f_hi;
  }
  throw std::runtime_error("shpb dispersion: no first-mode root found at a/Lambda = " +
                           std::to_string(a_over_lambda));
}

double first_mode_group_velocity_ratio(double poisson, double a_over_lambda)
{
  const double h = 1e-5 * std::max(1.0, a_over_lambda);
  const double x_lo = std::max(0.0, a_over_lambda - h);
  const double x_hi = a_over_lambda + h;
  return (x_hi * first_mode_velocity_ratio(poisson, x_hi) -
          x_lo * first_mode_velocity_ratio(poisson, x_lo)) /
      (x_hi - x_lo);
}

double rayleigh_surface_wave_ratio(double poisson)
{
  check_poisson(poisson);
  // Rayleigh equation in x = cR/cT: (2 - x^2)^2 = 4 sqrt(1 - x^2) sqrt(1 - x^2 cT^2/cL^2).
  const double shear_over_longitudinal = (1.0 - 2.0 * poisson) / (2.0 * (1.0 - poisson));
  const auto f = [&](double x) {
    const double x2 = x * x;
    return (2.0 - x2) * (2.0 - x2) -
        4.0 * std::sqrt(1.0 - x2) * std::sqrt(1.0 - x2 * shear_over_longitudinal);
  };
  const double lo = 0.5, hi = 1.0;    // f(lo) < 0 < f(hi) = 1 for nu in (-1, 0.5)
  const double f_lo = f(lo);
  if (!(f_lo < 0.0)) throw std::runtime_error("shpb dispersion: Rayleigh root not bracketed");
  const double x = refine_root(f, lo, f_lo, hi, f(hi));
  return x / std::sqrt(2.0 * (1.0 + poisson));    // cT / c0 = 1 / sqrt(2 (1 + nu))
}

double rayleigh_rod_approximation(double poisson, double a_over_lambda)
{
  return 1.0 - poisson * poisson * pi * pi * a_over_lambda * a_over_lambda;
}

// ---------------------------------------------------------------------------------------------

PochhammerChreeDispersion::PochhammerChreeDispersion(double poisson, double radius,
                                                     double bar_wave_speed,
                                                     double max_a_over_lambda,
                                                     int table_intervals) :
    poisson_(poisson),
    radius_(radius), bar_wave_speed_(bar_wave_speed)
{
  check_poisson(poisson);
  if (!std::isfinite(radius) || radius <= 0.0 || !std::isfinite(bar_wave_speed) ||
      bar_wave_speed <= 0.0)
    throw std::invalid_argument("shpb dispersion: radius and bar wave speed must be positive");
  if (!std::isfinite(max_a_over_lambda) || max_a_over_lambda <= 0.0 ||
      max_a_over_lambda > max_supported_a_over_lambda || table_intervals < 2)
    throw std::invalid_argument("shpb dispersion: table needs 0 < max a/Lambda <= 50 and at "
                                "least 2 intervals");

  const std::size_t points = static_cast<std::size_t>(table_intervals) + 1;
  a_over_lambda_.resize(points);
  velocity_ratio_.resize(points);
  frequency_.resize(points);
  group_velocity_ratio_.resize(points);

  // Continuation along the curve: the nearest sign change around the previous root is the
  // same mode (the curve moves far less per table step than the ~0.05 c0 gap to mode 2).
  // This also follows the shallow minimum below cR, where the curve turns upward.
  a_over_lambda_[0] = 0.0;
  velocity_ratio_[0] = 1.0;
  const double spacing = max_a_over_lambda / table_intervals;
  for (std::size_t i = 1; i < points; ++i) {
    const double x = spacing * static_cast<double>(i);
    const auto f = [&](double r) {
      return pochhammer_frequency_function(poisson, x, r);
    };
    // Linear extrapolation from the last two roots lands within ~h^2 of the new one.
    const double guess = i >= 2 ? 2.0 * velocity_ratio_[i - 1] - velocity_ratio_[i - 2]
                                : velocity_ratio_[i - 1];
    const double f_guess = f(guess);
    double root = guess;
    if (f_guess != 0.0) {
      bool found = false;
      for (double offset = 1e-7; offset < 0.2 && !found; offset *= 2.0) {
        for (double side : {-1.0, 1.0}) {
          const double probe = guess + side * offset;
          const double f_probe = f(probe);
          if ((f_probe > 0.0) != (f_guess > 0.0)) {
            root = side < 0 ? refine_root(f, probe, f_probe, guess, f_guess)
                            : refine_root(f, guess, f_guess, probe, f_probe);
            found = true;
            break;
          }
        }
      }
      if (!found)
        throw std::runtime_error("shpb dispersion: lost the first mode at a/Lambda = " +
                                 std::to_string(x));
    }
    a_over_lambda_[i] = x;
    velocity_ratio_[i] = root;
  }

  // Group velocity c_g/c0 = d(f a/c0)/d(a/Lambda) = r + x dr/dx with dr/dx = -F_x / F_r by
  // implicit differentiation of the frequency function F(x, r) = 0 at each root.
  frequency_[0] = 0.0;
  group_velocity_ratio_[0] = 1.0;
  for (std::size_t i = 1; i < points; ++i) {
    const double x = a_over_lambda_[i];
    const double r = velocity_ratio_[i];
    frequency_[i] = x * r;
    const double dx = 1e-6 * x, dr = 1e-7;
    const double f_x = (pochhammer_frequency_function(poisson, x + dx, r) -
                        pochhammer_frequency_function(poisson, x - dx, r)) /
        (2.0 * dx);
    const double f_r = (pochhammer_frequency_function(poisson, x, r + dr) -
                        pochhammer_frequency_function(poisson, x, r - dr)) /
        (2.0 * dr);
    group_velocity_ratio_[i] = r - x * f_x / f_r;
    // Frequency must increase with wavenumber for the frequency lookup to be well defined.
    if (!(frequency_[i] > frequency_[i - 1]) || !(group_velocity_ratio_[i] > 0.0))
      throw std::runtime_error("shpb dispersion: tabulated frequency is not increasing");
  }
}

namespace {

  // Cubic Hermite interpolation of y(x) with nodal slopes on [x0, x1]; optional derivative.
  double hermite(double x, double x0, double x1, double y0, double y1, double slope0, double slope1,
                 double *derivative)
  {
    const double h = x1 - x0;
    const double t = (x - x0) / h;
    const double t2 = t * t, t3 = t2 * t;
    if (derivative)
      *derivative = ((6.0 * t2 - 6.0 * t) * y0 + (3.0 * t2 - 4.0 * t + 1.0) * h * slope0 +
                     (6.0 * t - 6.0 * t2) * y1 + (3.0 * t2 - 2.0 * t) * h * slope1) /
          h;
    return (2.0 * t3 - 3.0 * t2 + 1.0) * y0 + (t3 - 2.0 * t2 + t) * h * slope0 +
        (3.0 * t2 - 2.0 * t3) * y1 + (t3 - t2) * h * slope1;
  }

}    // namespace

// Smooth (C1) interpolation matters: the propagation phase is z (k - omega/c0), and a kink
// in it (a jump in group delay, as linear interpolation of c would give) spreads slowly
// decaying 1/t tails over the whole signal. Beyond the table the curve is continued along
// its last tangent, so c tends to the last group velocity (~cR).
double PochhammerChreeDispersion::frequency_at_wavenumber(double a_over_lambda,
                                                          double *group_velocity_ratio) const
{
  const std::size_t last = a_over_lambda_.size() - 1;
  if (a_over_lambda >= a_over_lambda_[last]) {
    if (group_velocity_ratio) *group_velocity_ratio = group_velocity_ratio_[last];
    return frequency_[last] + group_velocity_ratio_[last] * (a_over_lambda - a_over_lambda_[last]);
  }
  const double spacing = a_over_lambda_[1];
  const std::size_t i =
      std::min(last - 1, static_cast<std::size_t>(std::max(0.0, a_over_lambda / spacing)));
  return hermite(a_over_lambda, a_over_lambda_[i], a_over_lambda_[i + 1], frequency_[i],
                 frequency_[i + 1], group_velocity_ratio_[i], group_velocity_ratio_[i + 1],
                 group_velocity_ratio);
}

double PochhammerChreeDispersion::wavenumber_at_frequency(double frequency,
                                                          double *group_velocity_ratio) const
{
  const std::size_t last = frequency_.size() - 1;
  if (frequency >= frequency_[last]) {
    if (group_velocity_ratio) *group_velocity_ratio = group_velocity_ratio_[last];
    return a_over_lambda_[last] + (frequency - frequency_[last]) / group_velocity_ratio_[last];
  }
  const auto upper = std::upper_bound(frequency_.begin(), frequency_.end(), frequency);
  const std::size_t i = upper == frequency_.begin()
      ? 0
      : std::min(last - 1, static_cast<std::size_t>(upper - frequency_.begin()) - 1);
  double slowness_derivative = 0.0;
  const double wavenumber = hermite(frequency, frequency_[i], frequency_[i + 1], a_over_lambda_[i],
                                    a_over_lambda_[i + 1], 1.0 / group_velocity_ratio_[i],
                                    1.0 / group_velocity_ratio_[i + 1], &slowness_derivative);
  if (group_velocity_ratio) *group_velocity_ratio = 1.0 / slowness_derivative;
  return wavenumber;
}

double PochhammerChreeDispersion::velocity_ratio_at_a_over_lambda(double a_over_lambda) const
{
  if (!(a_over_lambda > 0.0)) return 1.0;
  return frequency_at_wavenumber(a_over_lambda, nullptr) / a_over_lambda;
}

double PochhammerChreeDispersion::velocity_ratio_at_normalised_frequency(
    double frequency_radius_over_c0) const
{
  if (!(frequency_radius_over_c0 > 0.0)) return 1.0;
  return frequency_radius_over_c0 / wavenumber_at_frequency(frequency_radius_over_c0, nullptr);
}

double PochhammerChreeDispersion::group_velocity_ratio_at_normalised_frequency(
    double frequency_radius_over_c0) const
{
  if (!(frequency_radius_over_c0 > 0.0)) return 1.0;
  double group_velocity_ratio = 1.0;
  wavenumber_at_frequency(frequency_radius_over_c0, &group_velocity_ratio);
  return group_velocity_ratio;
}

double PochhammerChreeDispersion::phase_velocity(double frequency) const
{
  return bar_wave_speed_ *
      velocity_ratio_at_normalised_frequency(std::fabs(frequency) * radius_ / bar_wave_speed_);
}

double PochhammerChreeDispersion::group_velocity(double frequency) const
{
  return bar_wave_speed_ *
      group_velocity_ratio_at_normalised_frequency(std::fabs(frequency) * radius_ /
                                                   bar_wave_speed_);
}

double PochhammerChreeDispersion::max_dispersive_shift(double distance) const
{
  // Energy moves with the group velocity, whose minimum (~0.39 c0 near a/Lambda ~ 0.42 for
  // nu = 0.3, the Airy phase) is well below the slowest phase velocity.
  const double slowest_group = bar_wave_speed_ *
      *std::min_element(group_velocity_ratio_.begin(), group_velocity_ratio_.end());
  const double slowest_phase =
      bar_wave_speed_ * *std::min_element(velocity_ratio_.begin(), velocity_ratio_.end());
  const double slowest = std::min(slowest_group, slowest_phase);
  if (!(slowest > 0.0)) throw std::runtime_error("shpb dispersion: non-positive group velocity");
  return distance * (1.0 / slowest - 1.0 / bar_wave_speed_);
}

std::vector<double> PochhammerChreeDispersion::propagate(const std::vector<double> &signal,
                                                         double sample_interval, double distance,
                                                         PropagationDirection direction) const
{
  check_propagation_arguments(sample_interval, distance);
  if (signal.empty() || distance == 0.0) return signal;

  // Pad enough that shifted content cannot wrap into the output window (Forward delays,
  // Backward advances, both by at most the largest shift).
  const double max_shift = max_dispersive_shift(distance);
  const std::size_t pad = static_cast<std::size_t>(std::ceil(max_shift / sample_interval));
  const std::size_t length = odd_smooth_length(signal.size() + pad + signal.size() / 8 + 16);
  const std::size_t bins = length / 2 + 1;

  std::unique_ptr<double, FftwDeleter> samples(
      static_cast<double *>(fftw_malloc(sizeof(double) * length)));
  std::unique_ptr<fftw_complex, FftwDeleter> spectrum(
      static_cast<fftw_complex *>(fftw_malloc(sizeof(fftw_complex) * bins)));
  if (!samples || !spectrum) throw std::bad_alloc();

  const int n = static_cast<int>(length);
  FftwPlan forward_plan(fftw_plan_dft_r2c_1d(n, samples.get(), spectrum.get(), FFTW_ESTIMATE));
  FftwPlan inverse_plan(fftw_plan_dft_c2r_1d(n, spectrum.get(), samples.get(), FFTW_ESTIMATE));
  if (!forward_plan || !inverse_plan)
    throw std::runtime_error("shpb dispersion: FFTW could not create a plan");

  std::fill(samples.get(), samples.get() + length, 0.0);
  std::copy(signal.begin(), signal.end(), samples.get());
  fftw_execute(forward_plan.get());

  // FFTW's inverse transform sums X_k exp(+i omega_k t), so a travel z multiplies X_k by
  // exp(-i omega z / c); relative to the 1D transit, exp(-i omega z (1/c - 1/c0)).
  const double sign = direction == PropagationDirection::Forward ? -1.0 : 1.0;
  const double frequency_step = 1.0 / (static_cast<double>(length) * sample_interval);
  // In table units, z (k - omega/c0) = 2 pi (z/a) (a/Lambda - f a/c0).
  for (std::size_t k = 1; k < bins; ++k) {
    const double frequency = frequency_step * static_cast<double>(k) * radius_ / bar_wave_speed_;
    const double phase = sign * 2.0 * pi * (distance / radius_) *
        (wavenumber_at_frequency(frequency, nullptr) - frequency);
    const std::complex<double> value(spectrum.get()[k][0], spectrum.get()[k][1]);
    const std::complex<double> shifted = value * std::polar(1.0, phase);
    spectrum.get()[k][0] = shifted.real();
    spectrum.get()[k][1] = shifted.imag();
  }
  fftw_execute(inverse_plan.get());

  std::vector<double> result(signal.size());
  const double normalisation = 1.0 / static_cast<double>(length);
  for (std::size_t i = 0; i < result.size(); ++i) result[i] = samples.get()[i] * normalisation;
  return result;
}

std::vector<double>
PochhammerChreeDispersion::propagate_record(const std::vector<double> &record,
                                            double sample_interval, double distance,
                                            PropagationDirection direction) const
{
  check_propagation_arguments(sample_interval, distance);
  if (record.empty() || distance == 0.0) return record;

  // hold the last value, then a raised-cosine taper to 0, each over the largest shift
  const std::size_t span =
      static_cast<std::size_t>(std::ceil(max_dispersive_shift(distance) / sample_interval)) + 16;
  const double last = record.back();
  std::vector<double> continued(record);
  continued.reserve(record.size() + 2 * span);
  continued.insert(continued.end(), span, last);
  for (std::size_t i = 1; i <= span; ++i)
    continued.push_back(last * 0.5 * (1.0 + std::cos(pi * static_cast<double>(i) / (span + 1))));
  std::vector<double> result = propagate(continued, sample_interval, distance, direction);
  result.resize(record.size());
  return result;
}

double PochhammerChreeDispersion::continuation_reach(double sample_interval, double distance,
                                                     PropagationDirection direction,
                                                     double tolerance) const
{
  if (!std::isfinite(tolerance) || tolerance <= 0.0)
    throw std::invalid_argument("shpb dispersion: tolerance must be positive");
  check_propagation_arguments(sample_interval, distance);
  if (distance == 0.0) return 0.0;
  // A unit step at sample `span`, held (the record ends well after the step's influence);
  // nothing moves by more than the largest shift, so the precursor fits ahead of it.
  const std::size_t span =
      static_cast<std::size_t>(std::ceil(max_dispersive_shift(distance) / sample_interval)) + 64;
  std::vector<double> step(2 * span, 0.0);
  std::fill(step.begin() + static_cast<std::ptrdiff_t>(span), step.end(), 1.0);
  const std::vector<double> response = propagate_record(step, sample_interval, distance, direction);
  std::size_t first = span;
  for (std::size_t i = 0; i < span; ++i)
    if (std::fabs(response[i]) > tolerance) {
      first = i;
      break;
    }
  return static_cast<double>(span - first) * sample_interval;
}

}    // namespace PeriShpb
