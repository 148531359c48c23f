/* ----------------------------------------------------------------------
   PERI-SHPB: contact law `foundation K`, an elastic (Winkler) foundation on the specimen's
   true surface: pressure p = K g. On a cylinder of radius R it loads a half-width
   a = sqrt(2 R g0) for an approach g0 and carries P/B = 2 K a^3 / (3 R) per unit length,
   so it matches Hertz's half-width at one load only (K = 3 pi E* / (8 a)): its width grows
   as P^(1/3), Hertz's as P^(1/2).
------------------------------------------------------------------------- */

#include "shpb_contact_law.h"

#include <stdexcept>
#include <string>

namespace PeriShpb {

namespace {

  class FoundationContact : public ContactLaw {
   public:
    explicit FoundationContact(double k) : k_(k) {}
    std::string name() const override { return "foundation"; }
    ContactSupport support() const override { return ContactSupport::TrueSurface; }
    double traction(double g) const override { return g > 0.0 ? k_ * g : 0.0; }
    double stiffness(double g) const override { return g > 0.0 ? k_ : 0.0; }
    double energy(double g) const override { return g > 0.0 ? 0.5 * k_ * g * g : 0.0; }
    std::vector<double> coefficients() const override { return {k_}; }
    std::string summary() const override
    {
      return "foundation: pressure K g on the true surface, K = " + std::to_string(k_) + " Pa/m";
    }

   private:
    double k_;
  };

}    // namespace

std::unique_ptr<ContactLaw> make_foundation_contact(const std::vector<double> &args,
                                                    const ContactSetting &)
{
  if (!(args[0] > 0.0))
    throw std::invalid_argument("contact foundation K: K must be > 0 (Pa/m)");
  return std::make_unique<FoundationContact>(args[0]);
}

}    // namespace PeriShpb
