/* ----------------------------------------------------------------------
   PERI-SHPB: pure kernels of the rate-dependent PMB model (no LAMMPS dependency)
------------------------------------------------------------------------- */

#include "peri_pmb_kernels.h"

#include <stdexcept>
#include <string>

namespace PeriShpb {

namespace {
  void require_positive(double value, const char *what)
  {
    if (!(value > 0.0) || !std::isfinite(value))
      throw std::invalid_argument(std::string(what) + " must be a positive number");
  }

}    // namespace

double micro_modulus_3d(double youngs, double horizon)
{
  require_positive(youngs, "Young's modulus");
  require_positive(horizon, "horizon");
  const double bulk = youngs / (3.0 * (1.0 - 2.0 * 0.25));
  return 18.0 * bulk / (PI * std::pow(horizon, 4));
}

double micro_modulus_2d(double youngs, double horizon, double thickness)
{
  require_positive(youngs, "Young's modulus");
  require_positive(horizon, "horizon");
  require_positive(thickness, "thickness");
  return 9.0 * youngs / (PI * thickness * std::pow(horizon, 3));
}

double youngs_modulus_of_micro_modulus(double micro_modulus, double horizon, int dimension,
                                       double thickness)
{
  if (dimension == 3) return micro_modulus * PI * std::pow(horizon, 4) / 12.0;
  return micro_modulus * PI * thickness * std::pow(horizon, 3) / 9.0;
}

double critical_stretch_3d(double gc, double micro_modulus, double horizon)
{
  return std::sqrt(critical_stretch_sq_per_gc(3, micro_modulus, horizon, 1.0) * gc);
}

double critical_stretch_2d(double gc, double micro_modulus, double horizon, double thickness)
{
  return std::sqrt(critical_stretch_sq_per_gc(2, micro_modulus, horizon, thickness) * gc);
}

double critical_stretch_sq_per_gc(int dimension, double micro_modulus, double horizon,
                                  double thickness)
{
  require_positive(micro_modulus, "micro-modulus");
  require_positive(horizon, "horizon");
  if (dimension == 3) return 10.0 / (PI * micro_modulus * std::pow(horizon, 5));
  require_positive(thickness, "thickness");
  return 4.0 / (micro_modulus * thickness * std::pow(horizon, 4));
}

double gc_from_fracture_toughness(double kic, double youngs, double poisson, bool plane_strain)
{
  require_positive(kic, "fracture toughness");
  require_positive(youngs, "Young's modulus");
  const double factor = plane_strain ? (1.0 - poisson * poisson) : 1.0;
  return kic * kic * factor / youngs;
}

}    // namespace PeriShpb
