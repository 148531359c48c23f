/* ----------------------------------------------------------------------
   PERI-SHPB: contact law `foundation K`, an elastic (Winkler) foundation on the specimen's
   true surface: pressure p = K g. On a cylinder of radius R it loads a half-width
   a = sqrt(2 R g0) for an approach g0 and carries P/B = 2 K a^3 / (3 R) per unit length,
   so it matches Hertz's half-width at one load only (K = 3 pi E* / (8 a)): its width grows
   as P^(1/3), Hertz's as P^(1/2).
------------------------------------------------------------------------- */

#include "shpb_contact_law.h"

#include <stdexcept>

namespace PeriShpb {

std::unique_ptr<ContactLaw> make_foundation_contact(const std::vector<double> &args,
                                                    const ContactSetting &)
{
  if (!(args[0] > 0.0)) throw std::invalid_argument("contact foundation K: K must be > 0 (Pa/m)");
  return std::make_unique<LinearContactLaw>("foundation", ContactSupport::TrueSurface, args[0],
                                            "pressure K g on the true surface, K (Pa/m) = ");
}

}    // namespace PeriShpb
