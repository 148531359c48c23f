/* ----------------------------------------------------------------------
   PERI-SHPB: contact law `hertz`: the pressure p(g) = E* sqrt(g / (2R)) on the specimen's
   true surface, with E* the contact modulus of bar and specimen and R the surface's radius.

   Why it is Hertz: on a cylinder pressed by a flat, the penetration of the undeformed
   profiles is g(x) = g0 - x^2 / (2R), so p(x) = (E* / 2R) sqrt(a^2 - x^2) with a^2 = 2 R g0:
   Hertz's elliptical pressure of a line contact, and P/B = pi E* a^2 / (4R), Hertz's
   half-width a = sqrt(4 P R / (pi B E*)), at every load. The local compliance of the contact
   zone, which no particle spacing above the Hertz width resolves, is carried by the law;
   the body's deformation outside it by the peridynamic specimen.

   The square root has infinite stiffness at g = 0; below the ramp length g_r it is replaced
   by the quadratic with the same value and slope at g_r (p = p_r (3u - u^2) / 2, u = g/g_r),
   so that surface points enter and leave contact smoothly and the stiffness stays finite.
------------------------------------------------------------------------- */

#include "shpb_contact_law.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace PeriShpb {

namespace {

  class HertzContact : public ContactLaw {
   public:
    HertzContact(double modulus, double radius, double ramp) :
        modulus_(modulus), radius_(radius), ramp_(ramp), c_(modulus / std::sqrt(2.0 * radius)),
        pr_(c_ * std::sqrt(ramp))
    {
    }
    std::string name() const override { return "hertz"; }
    ContactSupport support() const override { return ContactSupport::TrueSurface; }
    double traction(double g) const override
    {
      if (g <= 0.0) return 0.0;
      if (g >= ramp_) return c_ * std::sqrt(g);
      const double u = g / ramp_;
      return pr_ * (1.5 * u - 0.5 * u * u);
    }
    double stiffness(double g) const override
    {
      if (g <= 0.0) return 0.0;
      if (g >= ramp_) return 0.5 * c_ / std::sqrt(g);
      return pr_ * (1.5 - g / ramp_) / ramp_;
    }
    double energy(double g) const override
    {
      if (g <= 0.0) return 0.0;
      const double u = std::fmin(g / ramp_, 1.0);
      double w = pr_ * ramp_ * (0.75 * u * u - u * u * u / 6.0);
      if (g > ramp_) w += (2.0 / 3.0) * c_ * (g * std::sqrt(g) - ramp_ * std::sqrt(ramp_));
      return w;
    }
    std::vector<double> coefficients() const override { return {modulus_, radius_, ramp_}; }
    std::string summary() const override
    {
      return "hertz: pressure E* sqrt(g / 2R) on the true surface, E* = " +
          std::to_string(modulus_ * 1e-9) + " GPa, R = " + std::to_string(radius_) +
          " m, ramp below " + std::to_string(ramp_) + " m";
    }

   private:
    double modulus_, radius_, ramp_, c_, pr_;
  };

}    // namespace

double hertz_contact_modulus(const ContactSetting &s, const std::string &law)
{
  if (!(s.specimen_youngs > 0.0))
    throw std::invalid_argument("contact " + law +
                                " needs the specimen's elastic constants "
                                "(keyword 'specimen YOUNGS POISSON')");
  if (!(s.bar_youngs > 0.0))
    throw std::invalid_argument("contact " + law + " needs the bar's modulus");
  if (!(s.surface_radius > 0.0))
    throw std::invalid_argument("contact " + law +
                                " needs the specimen's surface (keyword "
                                "'surface cylinder ...')");
  return contact_modulus(s.bar_youngs, s.bar_poisson, s.specimen_youngs, s.specimen_poisson);
}

std::unique_ptr<ContactLaw> make_hertz_contact(const std::vector<double> &, const ContactSetting &s)
{
  const double modulus = hertz_contact_modulus(s, "hertz");
  double ramp = s.ramp;
  if (ramp == 0.0) {
    if (!(s.spacing > 0.0))
      throw std::invalid_argument("contact hertz: give a ramp length or the particle spacing");
    ramp = 1e-3 * s.spacing;
  }
  if (!(ramp > 0.0)) throw std::invalid_argument("contact hertz: the ramp length must be > 0");
  return std::make_unique<HertzContact>(modulus, s.surface_radius, ramp);
}

}    // namespace PeriShpb
