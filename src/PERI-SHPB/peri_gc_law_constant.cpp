/* ----------------------------------------------------------------------
   PERI-SHPB: G_c law `constant G`: a rate-independent critical energy release rate
------------------------------------------------------------------------- */

#include "peri_gc_law.h"

#include <sstream>
#include <stdexcept>

namespace PeriShpb {

namespace {
  class ConstantGcLaw : public GcLawModel {
   public:
    explicit ConstantGcLaw(double gc) : gc_(gc) {}
    double at(double) const override { return gc_; }
    std::string equation() const override
    {
      std::ostringstream out;
      out << "G_c = " << gc_;
      return out.str();
    }

   private:
    double gc_;
  };
}    // namespace

std::unique_ptr<GcLawModel> make_gc_constant(const std::vector<double> &c)
{
  if (!(c[0] > 0.0))
    throw std::invalid_argument("critical energy release rate G_c must be positive");
  return std::make_unique<ConstantGcLaw>(c[0]);
}

}    // namespace PeriShpb
