/* ----------------------------------------------------------------------
   PERI-SHPB: G_c law `power b rate0 n`: G_c = b (1 + (rate/rate0)^n)
------------------------------------------------------------------------- */

#include "peri_gc_law.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace PeriShpb {

namespace {
  class PowerGcLaw : public GcLawModel {
   public:
    PowerGcLaw(double gc_static, double rate0, double exponent) :
        b_(gc_static), rate0_(rate0), n_(exponent)
    {
    }
    double at(double rate) const override { return b_ * (1.0 + std::pow(rate / rate0_, n_)); }
    std::string equation() const override
    {
      std::ostringstream out;
      out << "G_c = " << b_ << " * (1 + (rate/" << rate0_ << ")^" << n_ << ")";
      return out.str();
    }

   private:
    double b_, rate0_, n_;
  };
}    // namespace

std::unique_ptr<GcLawModel> make_gc_power(const std::vector<double> &c)
{
  if (!(c[0] > 0.0))
    throw std::invalid_argument("critical energy release rate G_c must be positive");
  if (!(c[1] > 0.0))
    throw std::invalid_argument("the reference rate of the power G_c law must be positive");
  if (!(c[2] > 0.0))
    throw std::invalid_argument("the exponent of the power G_c law must be positive");
  return std::make_unique<PowerGcLaw>(c[0], c[1], c[2]);
}

}    // namespace PeriShpb
