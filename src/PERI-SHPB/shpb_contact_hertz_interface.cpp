/* ----------------------------------------------------------------------
   PERI-SHPB: contact law `hertz/interface K`: Hertz's line contact in series with a compliant
   interface of normal stiffness K (Pa/m, stress per opening), on the specimen's true surface.

   A point's penetration g is shared by the interface, p / K, and the Hertz approach of the
   profiles, A p^2 with A = 2R / E*^2 (the inverse of p = E* sqrt(g / 2R)):
     g = p / K + A p^2,   so   p(g) = 2 g / (1/K + sqrt(1/K^2 + 4 A g)),
   the root written without cancellation. Its stiffness dp/dg = 1 / (1/K + 2 A p) is K at
   first contact, so no ramp is needed, and the energy is p^2 / (2K) + 2 A p^3 / 3. As K grows
   the law becomes `hertz`; as K falls, an elastic foundation of stiffness K. This is the
   compliant interface (a soft layer, a lubricant, surface roughness) that `diagnose` fits
   on top of the Hertz contact, so that its baseline is the limit K -> infinity.
------------------------------------------------------------------------- */

#include "shpb_contact_law.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace PeriShpb {

namespace {

  class HertzInterfaceContact : public ContactLaw {
   public:
    HertzInterfaceContact(double stiffness, double modulus, double radius) :
        k_(stiffness), modulus_(modulus), radius_(radius), a_(2.0 * radius / (modulus * modulus))
    {
    }
    std::string name() const override { return "hertz/interface"; }
    ContactSupport support() const override { return ContactSupport::TrueSurface; }
    double traction(double g) const override
    {
      if (g <= 0.0) return 0.0;
      const double c = 1.0 / k_;
      return 2.0 * g / (c + std::sqrt(c * c + 4.0 * a_ * g));
    }
    double stiffness(double g) const override
    {
      if (g <= 0.0) return 0.0;
      return 1.0 / (1.0 / k_ + 2.0 * a_ * traction(g));
    }
    double energy(double g) const override
    {
      if (g <= 0.0) return 0.0;
      const double p = traction(g);
      return 0.5 * p * p / k_ + (2.0 / 3.0) * a_ * p * p * p;
    }
    std::vector<double> coefficients() const override { return {k_, modulus_, radius_}; }
    std::string summary() const override
    {
      return "hertz/interface: g = p / K + 2R p^2 / E*^2 on the true surface, K = " +
          std::to_string(k_) + " Pa/m, E* = " + std::to_string(modulus_ * 1e-9) +
          " GPa, R = " + std::to_string(radius_) + " m";
    }

   private:
    double k_, modulus_, radius_, a_;
  };

}    // namespace

std::unique_ptr<ContactLaw> make_hertz_interface_contact(const std::vector<double> &args,
                                                         const ContactSetting &s)
{
  if (args.size() != 1 || !(args[0] > 0.0) || !std::isfinite(args[0]))
    throw std::invalid_argument("contact hertz/interface K: the interface stiffness K must be a "
                                "finite number > 0 (Pa/m)");
  return std::make_unique<HertzInterfaceContact>(
      args[0], hertz_contact_modulus(s, "hertz/interface"), s.surface_radius);
}

}    // namespace PeriShpb
