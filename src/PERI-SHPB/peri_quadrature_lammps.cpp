/* ----------------------------------------------------------------------
   PERI-SHPB: quadrature `lammps`: LAMMPS's PERI package volume scaling, a linear ramp from
   1 to 0 over the half lattice spacing either side of the horizon (pair_style peri/pmb)
------------------------------------------------------------------------- */

#include "peri_pmb_kernels.h"
#include "peri_quadrature.h"

namespace PeriShpb {

namespace {
  class LammpsQuadrature : public QuadratureRule {
   public:
    bool partial_cells() const override { return false; }
    double weight(const double *, double r, double delta, double, double lattice) const override
    {
      return lammps_horizon_volume_scale(r, delta, lattice);
    }
  };
}    // namespace

std::unique_ptr<QuadratureRule> make_quadrature_lammps(const std::vector<double> &, int)
{
  return std::make_unique<LammpsQuadrature>();
}

}    // namespace PeriShpb
