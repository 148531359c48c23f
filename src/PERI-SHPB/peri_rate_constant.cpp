/* ----------------------------------------------------------------------
   PERI-SHPB: rate source `rate constant R`: one strain rate for the whole run
------------------------------------------------------------------------- */

#include "peri_rate_source.h"

#include "fmt/format.h"
#include "utils.h"

namespace LAMMPS_NS {

namespace {
  class RateConstant : public PeriRateSource {
   public:
    RateConstant(LAMMPS *lmp, double rate) : PeriRateSource(lmp), rate_(rate) {}
    std::string name() const override { return "constant"; }
    std::vector<std::string> arguments() const override { return {fmt::format("{:.17g}", rate_)}; }
    std::string describe() const override { return fmt::format("rate constant {:.8g}", rate_); }
    double rate() override { return rate_; }
    double initial_rate() const override { return rate_; }

   private:
    double rate_;
  };
}    // namespace

std::unique_ptr<PeriRateSource> make_rate_constant(LAMMPS *lmp,
                                                   const std::vector<std::string> &args)
{
  return std::make_unique<RateConstant>(lmp, utils::numeric(FLERR, args[0], false, lmp));
}

}    // namespace LAMMPS_NS
