/* ----------------------------------------------------------------------
   PERI-SHPB: contact law `penalty K`, the original contact of fix shpb/bar: a force density
   K g on every particle whose centre is past the bar face. K is a numerical constant:
   0 picks 0.1 rho/dt^2, as stiff as the specimen's time step allows (a particle on the
   spring has omega dt = 0.32). Kept for compatibility: the load goes to whole lattice rows,
   so the result depends on where they fall (doc/fix_shpb_bar.rst).
------------------------------------------------------------------------- */

#include "shpb_contact_law.h"

#include <stdexcept>

namespace PeriShpb {

std::unique_ptr<ContactLaw> make_penalty_contact(const std::vector<double> &args,
                                                 const ContactSetting &setting)
{
  double k = args[0];
  if (k < 0.0) throw std::invalid_argument("contact penalty K: K must be >= 0 (0 = automatic)");
  if (k == 0.0) {
    if (!(setting.density > 0.0 && setting.time_step > 0.0))
      throw std::invalid_argument("contact penalty 0 needs the specimen's density and dt");
    k = 0.1 * setting.density / (setting.time_step * setting.time_step);
  }
  return std::make_unique<LinearContactLaw>("penalty", ContactSupport::ParticleCentres, k,
                                            "force density K g on particle centres, K (N/m^4) = ");
}

}    // namespace PeriShpb
