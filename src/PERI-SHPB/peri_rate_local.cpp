/* ----------------------------------------------------------------------
   PERI-SHPB: rate source `rate local TAU`: each point's own strain rate, the largest
   stretch rate of its intact bonds smoothed by a first-order low-pass of time constant TAU
   (0: unsmoothed); G_c of a bond is the mean of its two ends' G_c
------------------------------------------------------------------------- */

#include "peri_rate_source.h"

#include "error.h"
#include "fmt/format.h"
#include "utils.h"

namespace LAMMPS_NS {

namespace {
  class RateLocal : public PeriRateSource {
   public:
    RateLocal(LAMMPS *lmp, double tau) : PeriRateSource(lmp), tau_(tau) {}
    std::string name() const override { return "local"; }
    std::vector<std::string> arguments() const override { return {fmt::format("{:.17g}", tau_)}; }
    std::string describe() const override { return fmt::format("rate local {:.8g}", tau_); }
    bool local() const override { return true; }
    double smoothing_time() const override { return tau_; }

   private:
    double tau_;
  };
}    // namespace

std::unique_ptr<PeriRateSource> make_rate_local(LAMMPS *lmp, const std::vector<std::string> &args)
{
  const double tau = utils::numeric(FLERR, args[0], false, lmp);
  if (tau < 0.0)
    lmp->error->all(FLERR, "Pair style peri/pmb/rate: rate local smoothing time must be >= 0");
  return std::make_unique<RateLocal>(lmp, tau);
}

}    // namespace LAMMPS_NS
