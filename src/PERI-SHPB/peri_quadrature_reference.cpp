/* ----------------------------------------------------------------------
   PERI-SHPB: quadrature `reference`: the share of the partner's cell inside the horizon to
   about 1e-12 (partial_volume_fraction_reference); slow, for tests and deck design
------------------------------------------------------------------------- */

#include "peri_quadrature.h"

namespace PeriShpb {

namespace {
  class ReferenceQuadrature : public QuadratureRule {
   public:
    explicit ReferenceQuadrature(int dimension) : dimension_(dimension) {}
    bool partial_cells() const override { return true; }
    double weight(const double *xi, double, double delta, double cell, double) const override
    {
      return partial_volume_fraction_reference(xi, delta, cell, dimension_);
    }

   private:
    int dimension_;
  };
}    // namespace

std::unique_ptr<QuadratureRule> make_quadrature_reference(const std::vector<double> &,
                                                          int dimension)
{
  return std::make_unique<ReferenceQuadrature>(dimension);
}

}    // namespace PeriShpb
