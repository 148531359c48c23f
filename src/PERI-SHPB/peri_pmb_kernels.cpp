/* ----------------------------------------------------------------------
   PERI-SHPB: pure kernels of the rate-dependent PMB model (no LAMMPS dependency)
------------------------------------------------------------------------- */

#include "peri_pmb_kernels.h"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace PeriShpb {

namespace {
  void require_positive(double value, const char *what)
  {
    if (!(value > 0.0) || !std::isfinite(value))
      throw std::invalid_argument(std::string(what) + " must be a positive number");
  }

  double parse_number(const std::string &word, const char *what)
  {
    char *end = nullptr;
    const double value = std::strtod(word.c_str(), &end);
    if (word.empty() || end == word.c_str() || *end != '\0' || !std::isfinite(value))
      throw std::invalid_argument(std::string("expected a number for ") + what + ", got '" +
                                  word + "'");
    return value;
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

/* ---------------------------------------------------------------------- */

GcLaw GcLaw::constant(double gc)
{
  GcLaw law(Kind::CONSTANT, 0.0, gc, 1.0, 1.0);
  law.validate();
  return law;
}

GcLaw GcLaw::linear(double slope, double intercept)
{
  GcLaw law(Kind::LINEAR, slope, intercept, 1.0, 1.0);
  law.validate();
  return law;
}

GcLaw GcLaw::power(double gc_static, double rate0, double exponent)
{
  GcLaw law(Kind::POWER, 0.0, gc_static, rate0, exponent);
  law.validate();
  return law;
}

void GcLaw::validate() const
{
  if (!(b_ > 0.0) || !std::isfinite(b_))
    throw std::invalid_argument("critical energy release rate G_c must be positive");
  if (kind_ == Kind::LINEAR && (!(a_ >= 0.0) || !std::isfinite(a_)))
    throw std::invalid_argument(
        "the slope of the linear G_c law must be >= 0 (G_c may not fall with strain rate)");
  if (kind_ == Kind::POWER) {
    if (!(rate0_ > 0.0) || !std::isfinite(rate0_))
      throw std::invalid_argument("the reference rate of the power G_c law must be positive");
    if (!(n_ > 0.0) || !std::isfinite(n_))
      throw std::invalid_argument("the exponent of the power G_c law must be positive");
  }
}

int GcLaw::nwords(const std::string &kind)
{
  if (kind == "constant") return 2;
  if (kind == "linear") return 3;
  if (kind == "power") return 4;
  return -1;
}

GcLaw GcLaw::parse(const std::vector<std::string> &words)
{
  if (words.empty()) throw std::invalid_argument("missing G_c law (constant, linear or power)");
  const std::string &kind = words[0];
  const int n = nwords(kind);
  if (n < 0)
    throw std::invalid_argument("unknown G_c law '" + kind +
                                "': use 'constant G', 'linear a b' or 'power b rate0 n'");
  if ((int) words.size() != n)
    throw std::invalid_argument("G_c law '" + kind + "' takes " + std::to_string(n - 1) +
                                " number(s), got " + std::to_string(words.size() - 1));
  if (kind == "constant") return constant(parse_number(words[1], "G_c"));
  if (kind == "linear")
    return linear(parse_number(words[1], "the slope a"), parse_number(words[2], "the intercept b"));
  return power(parse_number(words[1], "G_c at zero rate b"), parse_number(words[2], "rate0"),
               parse_number(words[3], "the exponent n"));
}

std::string GcLaw::describe() const
{
  std::ostringstream out;
  switch (kind_) {
    case Kind::CONSTANT:
      out << "G_c = " << b_;
      break;
    case Kind::LINEAR:
      out << "G_c = " << a_ << " * rate + " << b_;
      break;
    case Kind::POWER:
      out << "G_c = " << b_ << " * (1 + (rate/" << rate0_ << ")^" << n_ << ")";
      break;
  }
  return out.str();
}

std::vector<double> GcLaw::pack() const
{
  return {static_cast<double>(static_cast<int>(kind_)), a_, b_, rate0_, n_};
}

GcLaw GcLaw::unpack(const double *buf)
{
  GcLaw law(static_cast<Kind>(static_cast<int>(buf[0])), buf[1], buf[2], buf[3], buf[4]);
  law.validate();
  return law;
}

}    // namespace PeriShpb
