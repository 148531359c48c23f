/* ----------------------------------------------------------------------
   PERI-SHPB: rate source `rate v_name`: an equal-style variable, evaluated every step
------------------------------------------------------------------------- */

#include "peri_rate_source.h"

#include "error.h"
#include "input.h"
#include "variable.h"

namespace LAMMPS_NS {

namespace {
  class RateVariable : public PeriRateSource {
   public:
    RateVariable(LAMMPS *lmp, std::string name) : PeriRateSource(lmp), var_(std::move(name)) {}
    std::string name() const override { return "variable"; }
    std::vector<std::string> arguments() const override { return {var_}; }
    std::string describe() const override { return "rate v_" + var_; }
    void init() override
    {
      ivar_ = input->variable->find(var_.c_str());
      if (ivar_ < 0)
        error->all(FLERR, "Variable '{}' for pair_style peri/pmb/rate rate does not exist", var_);
      if (!input->variable->equalstyle(ivar_))
        error->all(FLERR, "Variable '{}' for pair_style peri/pmb/rate rate must be equal-style",
                   var_);
    }
    double rate() override { return input->variable->compute_equal(ivar_); }

   private:
    std::string var_;
    int ivar_ = -1;
  };
}    // namespace

std::unique_ptr<PeriRateSource> make_rate_variable(LAMMPS *lmp,
                                                   const std::vector<std::string> &args)
{
  return std::make_unique<RateVariable>(lmp, args[0]);
}

}    // namespace LAMMPS_NS
