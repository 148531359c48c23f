/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic split Hopkinson pressure bar package for LAMMPS.
   Pochhammer-Chree dispersion of the first longitudinal mode of a solid elastic cylinder and
   FFT-based dispersive propagation of bar signals (dispersion correction).
   Plain C++17 + FFTW3 (link -lfftw3), no LAMMPS dependency.
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_DISPERSION_H
#define PERI_SHPB_DISPERSION_H

#include <vector>

namespace PeriShpb {

// Nondimensional quantities used throughout: a = bar radius, Lambda = wavelength,
// c = phase velocity, c0 = sqrt(E / rho) the one-dimensional bar speed, nu = Poisson's ratio.
//
// Pochhammer frequency equation for axisymmetric longitudinal modes of a free solid cylinder
// (Pochhammer 1876, Chree 1889; e.g. Graff, Wave Motion in Elastic Solids, sec. 8.2):
//   (2 alpha / a)(beta^2 + k^2) J1(alpha a) J1(beta a) - (beta^2 - k^2)^2 J0(alpha a) J1(beta a)
//     - 4 k^2 alpha beta J1(alpha a) J0(beta a) = 0,
//   alpha^2 = omega^2 / cL^2 - k^2,  beta^2 = omega^2 / cT^2 - k^2,  k = 2 pi / Lambda.
// It is evaluated divided by beta, which makes every term an even function of alpha and beta,
// hence real on both sides of cT and cL (J -> I of |alpha| a when alpha^2 < 0).
//
// Values computed from this equation for nu = 0.30 (c/c0 at a/Lambda):
//   0.1: 0.99054   0.2: 0.95411   0.27: 0.90035   0.3: 0.86964   0.5: 0.68814   1.0: 0.58524
// i.e. c/c0 = 0.9 is reached at a/Lambda ~ 0.27 (0.87 at 0.3). At small a/Lambda Rayleigh's
// approximation 1 - nu^2 pi^2 (a/Lambda)^2 holds with an error ~5.6 (a/Lambda)^4. At large
// a/Lambda the phase velocity dips slightly below the Rayleigh surface-wave speed cR
// (minimum ~0.5729 c0 near a/Lambda ~ 3, cR = 0.57516 c0) and approaches cR from below.
// The roots were cross-checked against Bancroft's (1941) form of the same equation.

// Frequency function above (divided by beta, scaled to a = 1) at a given a/Lambda and c/c0.
double pochhammer_frequency_function(double poisson, double a_over_lambda, double velocity_ratio);

// c/c0 of the first longitudinal mode at a/Lambda, from a bracketing scan of the exact
// equation followed by Illinois root refinement (~1e-14). Cost ~0.5 ms; for many evaluations
// use PochhammerChreeDispersion's table. Supports 0 <= a/Lambda <= 50 (beyond, the unscaled
// modified Bessel functions would overflow; c/c0 is within 3e-4 of cR/c0 there).
double first_mode_velocity_ratio(double poisson, double a_over_lambda);

// Group velocity c_g/c0 = d(f a / c0) / d(a / Lambda) of the first mode, by central differences
// of first_mode_velocity_ratio().
double first_mode_group_velocity_ratio(double poisson, double a_over_lambda);

// Rayleigh surface-wave speed cR / c0 (the large a/Lambda limit of the first mode).
double rayleigh_surface_wave_ratio(double poisson);

// Rayleigh's (1894) small a/Lambda approximation 1 - nu^2 pi^2 (a/Lambda)^2.
double rayleigh_rod_approximation(double poisson, double a_over_lambda);

enum class PropagationDirection {
  Forward,    // add the dispersion of a travel over the distance (e.g. gauge -> specimen for
              // the incident wave, or predicting what a gauge sees of a specimen-end signal)
  Backward    // remove it (undo a travel; e.g. reflected/transmitted wave back to the specimen)
};

// First-mode dispersion of a particular bar (radius, c0, nu), tabulated once.
class PochhammerChreeDispersion {
 public:
  // Tabulates c/c0 on table_intervals + 1 evenly spaced a/Lambda in [0, max_a_over_lambda]
  // (continuation from a/Lambda = 0 where c = c0). At the default end (a/Lambda = 5) the
  // phase and group velocities are within 0.3% of the Rayleigh speed.
  PochhammerChreeDispersion(double poisson, double radius, double bar_wave_speed,
                            double max_a_over_lambda = 5.0, int table_intervals = 2000);

  double poisson() const { return poisson_; }
  double radius() const { return radius_; }
  double bar_wave_speed() const { return bar_wave_speed_; }

  // Table columns: a/Lambda, c/c0 and the normalised frequency f a / c0 = (a/Lambda)(c/c0).
  const std::vector<double> &table_a_over_lambda() const { return a_over_lambda_; }
  const std::vector<double> &table_velocity_ratio() const { return velocity_ratio_; }
  const std::vector<double> &table_normalised_frequency() const { return frequency_; }
  // c_g/c0 at the nodes, from implicit differentiation of the frequency equation.
  const std::vector<double> &table_group_velocity_ratio() const { return group_velocity_ratio_; }

  // Smooth (C1 cubic Hermite) interpolation in the table; beyond it the curve continues
  // along its last tangent, so c tends to the last tabulated group velocity (~cR).
  double velocity_ratio_at_a_over_lambda(double a_over_lambda) const;
  double velocity_ratio_at_normalised_frequency(double frequency_radius_over_c0) const;
  double group_velocity_ratio_at_normalised_frequency(double frequency_radius_over_c0) const;

  // Dimensional versions (frequency in Hz if radius and c0 are SI).
  double phase_velocity(double frequency) const;
  double group_velocity(double frequency) const;

  // Propagates a uniformly sampled signal (strain, stress, ...) over distance >= 0 along the
  // bar with the frequency-dependent phase velocity of the first mode: each Fourier component
  // gets the phase exp(-/+ i omega z (1/c(omega) - 1/c0)) (Forward/Backward). The
  // non-dispersive transit time z/c0 is NOT included: output sample j belongs to time
  // t_j + z/c0 (Forward) or t_j - z/c0 (Backward) at the new position, so pure 1D waves come
  // out unchanged. The signal is zero-padded to an odd (no Nyquist bin), 3-5-7-smooth FFT
  // length long enough that nothing wraps around; the output has the input's length, so
  // Backward undoes Forward to round-off as long as the dispersed signal, including its
  // slowest (Airy-phase, c_g ~ 0.39 c0) part, still fits in the window. The first-mode model
  // smooths a front over ~(3 z nu^2 a^2 / 4 c0^3)^(1/3) (Airy scale), so a little arrives
  // just ahead of t + z/c0; the oscillations trail. Uses the FFTW planner: not thread safe,
  // call from one thread.
  std::vector<double> propagate(const std::vector<double> &signal, double sample_interval,
                                double distance, PropagationDirection direction) const;

  // propagate() for a finite record of a signal that goes on past its last sample (a gauge
  // record cut off at the end of a run). propagate() zero-pads, i.e. takes the signal to drop
  // to 0 after the record: a record that ends away from 0 then ends in a step, and the part of
  // the dispersed step that arrives ahead of its 1D transit corrupts the end of the output
  // (Forward: the output at the last sample is ~2/3 of the final value, the Airy integral).
  // Here the record is continued smoothly instead: its last value is held, then brought to 0
  // by a raised-cosine taper, each over the largest dispersive shift for the distance plus 16
  // samples (the taper's content is then far below the frequencies that disperse), the whole
  // is propagated and cut back to the record's length. The continuation remains a guess: the
  // last continuation_reach() of the output still depends on it.
  std::vector<double> propagate_record(const std::vector<double> &record, double sample_interval,
                                       double distance, PropagationDirection direction) const;

  // How far (time) before the end of a record the output of propagate_record() still
  // depends on what follows the record: the span before its 1D arrival over which the
  // dispersed response to a unit step exceeds `tolerance`. A true continuation that departs
  // from the held last value by at most D changes the output before that span by about
  // tolerance D or less (exactly so when the step's precursor has one sign, as Forward's
  // has). Forward this is the Airy-type smoothing of a front, ~3.4 (3 z nu^2 a^2 / 4 c0^3)^(1/3)
  // for tolerance 1e-3; Backward (the oscillation now leads) up to the largest shift.
  double continuation_reach(double sample_interval, double distance, PropagationDirection direction,
                            double tolerance = 1e-3) const;

 private:
  // a/Lambda at a normalised frequency and f a/c0 at an a/Lambda (C1 cubic Hermite with the
  // nodal group velocities as slopes); optionally the group velocity ratio there.
  double wavenumber_at_frequency(double frequency, double *group_velocity_ratio) const;
  double frequency_at_wavenumber(double a_over_lambda, double *group_velocity_ratio) const;
  // Largest dispersive time shift of any component over the distance (slowest group or
  // phase velocity against c0).
  double max_dispersive_shift(double distance) const;

  double poisson_, radius_, bar_wave_speed_;
  std::vector<double> a_over_lambda_, velocity_ratio_, frequency_, group_velocity_ratio_;
};

}    // namespace PeriShpb

#endif
