/* ----------------------------------------------------------------------
   PERI-SHPB: G_c law `linear a b`: G_c = a rate + b, the form of Eq 4.1 of He et al.
------------------------------------------------------------------------- */

#include "peri_gc_law.h"

#include <sstream>
#include <stdexcept>

namespace PeriShpb {

namespace {
  class LinearGcLaw : public GcLawModel {
   public:
    LinearGcLaw(double slope, double intercept) : a_(slope), b_(intercept) {}
    double at(double rate) const override { return a_ * rate + b_; }
    std::string equation() const override
    {
      std::ostringstream out;
      out << "G_c = " << a_ << " * rate + " << b_;
      return out.str();
    }

   private:
    double a_, b_;
  };
}    // namespace

std::unique_ptr<GcLawModel> make_gc_linear(const std::vector<double> &c)
{
  if (!(c[1] > 0.0))
    throw std::invalid_argument("critical energy release rate G_c must be positive (the "
                                "intercept b of the linear G_c law)");
  if (!(c[0] >= 0.0))
    throw std::invalid_argument(
        "the slope of the linear G_c law must be >= 0 (G_c may not fall with strain rate)");
  return std::make_unique<LinearGcLaw>(c[0], c[1]);
}

}    // namespace PeriShpb
