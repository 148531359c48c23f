/* ----------------------------------------------------------------------
   PERI-SHPB: surface correction `energy`: energy equivalence (Madenci & Oterkus). Per point
   and axis k, g_k = W_classical / W_PD,k under uniaxial strain along k; per bond the
   ellipsoidal combination of its two ends' factors (peri_quadrature.h).
------------------------------------------------------------------------- */

#include "peri_correction.h"

#include "fix_peri_dg.h"
#include "peri_pmb_kernels.h"
#include "peri_quadrature.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "pair.h"

#include <vector>

namespace LAMMPS_NS {

namespace {
  class EnergyCorrection : public PeriSurfaceCorrection {
   public:
    using PeriSurfaceCorrection::PeriSurfaceCorrection;
    std::string name() const override { return "energy"; }
    void apply(FixPeriDG &fix, const int *ilist, int inum) override;
  };

  void EnergyCorrection::apply(FixPeriDG &fix, const int *ilist, int inum)
  {
    int dim;
    auto cmod = (double **) force->pair->extract("micro_modulus", dim);
    auto horizon = (double **) force->pair->extract("horizon", dim);
    auto thickness = (double *) force->pair->extract("thickness", dim);
    const double sheet = (thickness && *thickness > 0.0) ? *thickness : 1.0;
    double **x = atom->x;
    const double *vfrac = atom->vfrac;
    const int *type = atom->type;
    const int dimension = domain->dimension;
    FixPeriDG::CorrectionAccess fam = fix.correction_access();

    std::vector<double> vec, vol, w;
    for (int ii = 0; ii < inum; ii++) {
      const int i = ilist[ii];
      vec.clear();
      vol.clear();
      w.clear();
      for (int jj = 0; jj < fam.npartner[i]; jj++) {
        const int j = domain->closest_image(i, fix.local_partner(fam.partner[i][jj]));
        if (j < 0) error->one(FLERR, "Fix peri/dg: a partner is missing while building the family");
        for (int k = 0; k < 3; k++) vec.push_back(x[j][k] - x[i][k]);
        vol.push_back(vfrac[j]);
        w.push_back(fam.weight[i][jj]);
      }
      const double c = cmod[type[i]][type[i]];
      const double youngs =
          PeriShpb::youngs_modulus_of_micro_modulus(c, horizon[type[i]][type[i]], dimension, sheet);
      PeriShpb::surface_correction_factors(fam.npartner[i], vec.data(), vol.data(), w.data(), c,
                                           youngs, dimension, fam.point_factor[i]);
    }
    // partners' factors: ghosts need them too
    fix.forward_columns(fam.point_factor, 3);
    for (int ii = 0; ii < inum; ii++) {
      const int i = ilist[ii];
      for (int jj = 0; jj < fam.npartner[i]; jj++) {
        const int j = domain->closest_image(i, fix.local_partner(fam.partner[i][jj]));
        const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
        fam.modulus_factor[i][jj] =
            PeriShpb::bond_modulus_factor(xi, fam.point_factor[i], fam.point_factor[j]);
      }
    }
  }
}    // namespace

std::unique_ptr<PeriSurfaceCorrection> make_correction_energy(LAMMPS *lmp)
{
  return std::make_unique<EnergyCorrection>(lmp);
}

}    // namespace LAMMPS_NS
