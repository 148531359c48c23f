/* ----------------------------------------------------------------------
   PERI-SHPB: quadrature `gauss N`: the share of the partner's cell inside the horizon by an
   N-point Gauss-Legendre rule per axis (PartialVolumeQuadrature)
------------------------------------------------------------------------- */

#include "peri_quadrature.h"

#include <cmath>
#include <stdexcept>

namespace PeriShpb {

namespace {
  class GaussQuadrature : public QuadratureRule {
   public:
    GaussQuadrature(int points, int dimension) : rule_(points, dimension) {}
    bool partial_cells() const override { return true; }
    double weight(const double *xi, double, double delta, double cell, double) const override
    {
      return rule_.weight(xi, delta, cell);
    }

   private:
    PartialVolumeQuadrature rule_;
  };
}    // namespace

std::unique_ptr<QuadratureRule> make_quadrature_gauss(const std::vector<double> &args,
                                                      int dimension)
{
  const double n = args[0];
  if (!(n >= 1.0 && n <= 16.0) || n != std::floor(n))
    throw std::invalid_argument("quadrature gauss takes 1 to 16 points per axis");
  return std::make_unique<GaussQuadrature>((int) n, dimension);
}

}    // namespace PeriShpb
