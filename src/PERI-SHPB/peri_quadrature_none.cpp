/* ----------------------------------------------------------------------
   PERI-SHPB: quadrature `none`: the plain family, every partner within the horizon with
   weight 1 (the one-point rule of a cell: all in or out)
------------------------------------------------------------------------- */

#include "peri_quadrature.h"

namespace PeriShpb {

namespace {
  class NoQuadrature : public QuadratureRule {
   public:
    bool partial_cells() const override { return false; }
    double weight(const double *, double, double, double, double) const override { return 1.0; }
  };
}    // namespace

std::unique_ptr<QuadratureRule> make_quadrature_none(const std::vector<double> &, int)
{
  return std::make_unique<NoQuadrature>();
}

}    // namespace PeriShpb
