/* ----------------------------------------------------------------------
   PERI-SHPB: surface correction `isotropic`: per-bond factors f_ij >= ISO_MIN_FACTOR fitted so
   that each point's bond-based stiffness tensor is the isotropic one (least squares over all
   points, Tikhonov term towards 1), by ISO_SWEEPS projected-gradient sweeps with Nesterov
   momentum. Every sweep is a Jacobi sweep (all bonds from the residuals of the previous
   iterate), and the residual tensors of ghost partners are communicated before it: the result
   does not depend on the number of ranks, and both ends of a bond compute the same factor.
------------------------------------------------------------------------- */

#include "peri_correction.h"

#include "fix_peri_dg.h"
#include "peri_pmb_kernels.h"
#include "peri_quadrature.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair.h"

#include <vector>

namespace LAMMPS_NS {

namespace {
  constexpr int ISO_SWEEPS = 200;
  constexpr double ISO_MIN_FACTOR = 0.05;
  constexpr double ISO_ALPHA = 1e-3;

  class IsotropicCorrection : public PeriSurfaceCorrection {
   public:
    using PeriSurfaceCorrection::PeriSurfaceCorrection;
    std::string name() const override { return "isotropic"; }
    void apply(FixPeriDG &fix, const int *ilist, int inum) override;
  };

  void IsotropicCorrection::apply(FixPeriDG &fix, const int *ilist, int inum)
  {
    constexpr int NQ = PeriShpb::QUARTIC_COMPONENTS;
    static_assert(NQ <= FixPeriDG::MAX_FORWARD_COLUMNS, "fit tensors must fit a forward comm");
    int dim;
    auto cmod = (double **) force->pair->extract("micro_modulus", dim);
    auto horizon = (double **) force->pair->extract("horizon", dim);
    auto thickness = (double *) force->pair->extract("thickness", dim);
    const double sheet = (thickness && *thickness > 0.0) ? *thickness : 1.0;
    double **x = atom->x;
    const double *vfrac = atom->vfrac;
    const int *type = atom->type;
    const int nlocal = atom->nlocal;
    const int nall = nlocal + atom->nghost;
    FixPeriDG::CorrectionAccess fam = fix.correction_access();

    // partner index of every slot (closest image), and the bond weights a = c |xi| V w / 2
    std::vector<int> first_slot(nlocal + 1, 0);
    for (int ii = 0; ii < inum; ii++) first_slot[ilist[ii] + 1] = fam.npartner[ilist[ii]];
    for (int i = 0; i < nlocal; i++) first_slot[i + 1] += first_slot[i];
    const int nslot = first_slot[nlocal];
    std::vector<int> other(nslot);
    std::vector<double> bond_weight(nslot), iterate(nslot, 1.0), previous(nslot, 1.0);
    for (int ii = 0; ii < inum; ii++) {
      const int i = ilist[ii];
      for (int jj = 0; jj < fam.npartner[i]; jj++) {
        const int j = domain->closest_image(i, fix.local_partner(fam.partner[i][jj]));
        if (j < 0) error->one(FLERR, "Fix peri/dg: a partner is missing while building the family");
        const int s = first_slot[i] + jj;
        other[s] = j;
        bond_weight[s] =
            0.5 * cmod[type[i]][type[j]] * fam.r0[i][jj] * vfrac[j] * fam.weight[i][jj];
      }
    }
    // the isotropic stiffness of point i, from the Young's modulus its micro-modulus stands
    // for (the inverse of micro_modulus_3d / micro_modulus_2d)
    const int dimension = domain->dimension;
    auto stiffness = [&](int i, double *out) {
      const double youngs = PeriShpb::youngs_modulus_of_micro_modulus(
          cmod[type[i]][type[i]], horizon[type[i]][type[i]], dimension, sheet);
      PeriShpb::isotropic_bond_stiffness(youngs, out, dimension);
    };
    auto monomials = [&](int i, int j, double *t) {
      const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
      PeriShpb::quartic_monomials(xi, t);
    };
    double **fit_tensor = nullptr, **curvature = nullptr;
    memory->create(fit_tensor, MAX(nall, 1), NQ, "peri/dg:fit_tensor");
    memory->create(curvature, MAX(nall, 1), NQ, "peri/dg:curvature");
    // point tensors sum_j a_ij f_ij T_ij (minus C if subtract) of the owned points
    std::vector<double> target(NQ);
    auto point_tensors = [&](const std::vector<double> &factor, bool subtract) {
      double t[NQ];
      for (int i = 0; i < nlocal; i++) {
        double *out = fit_tensor[i];
        for (int d = 0; d < NQ; d++) out[d] = 0.0;
        for (int s = first_slot[i]; s < first_slot[i + 1]; s++) {
          monomials(i, other[s], t);
          for (int d = 0; d < NQ; d++) out[d] += bond_weight[s] * factor[s] * t[d];
        }
        if (subtract) {
          stiffness(i, target.data());
          for (int d = 0; d < NQ; d++) out[d] -= target[d];
        }
      }
    };

    point_tensors(iterate, false);
    fix.forward_columns(fit_tensor, NQ);
    for (int i = 0; i < nall; i++)
      for (int d = 0; d < NQ; d++) curvature[i][d] = fit_tensor[i][d];

    // residuals of the start (every factor 1); each sweep then updates all bonds from them
    // and accumulates the tensors of the new iterate in the same pass (one monomial
    // evaluation per bond and sweep), and forwards the new residuals to the ghosts
    std::vector<double> accum((size_t) nlocal * NQ);
    point_tensors(iterate, true);
    fix.forward_columns(fit_tensor, NQ);
    double t[NQ];
    for (int sweep = 0; sweep < ISO_SWEEPS; sweep++) {
      const double beta = PeriShpb::isotropic_fit_momentum(sweep);
      for (int i = 0; i < nlocal; i++) {
        double *sum = &accum[(size_t) i * NQ];
        for (int d = 0; d < NQ; d++) sum[d] = 0.0;
        for (int s = first_slot[i]; s < first_slot[i + 1]; s++) {
          const int j = other[s];
          monomials(i, j, t);
          const double next = PeriShpb::isotropic_fit_update(
              bond_weight[s], t, fit_tensor[i], fit_tensor[j], curvature[i], curvature[j],
              iterate[s], ISO_ALPHA, ISO_MIN_FACTOR);
          iterate[s] = next + beta * (next - previous[s]);
          previous[s] = next;
          for (int d = 0; d < NQ; d++) sum[d] += bond_weight[s] * iterate[s] * t[d];
        }
      }
      for (int i = 0; i < nlocal; i++) {
        stiffness(i, target.data());
        for (int d = 0; d < NQ; d++) fit_tensor[i][d] = accum[(size_t) i * NQ + d] - target[d];
      }
      fix.forward_columns(fit_tensor, NQ);
    }
    memory->destroy(curvature);
    memory->destroy(fit_tensor);

    // per-point output: the mean factor of the point's bonds, weighted as a uniform stretch
    // weights their energy (|xi| V w), the same in the three columns
    double mymin = 1.0, mymax = 1.0, allmin, allmax;
    for (int i = 0; i < nlocal; i++) {
      double stiffened = 0.0, plain = 0.0;
      for (int s = first_slot[i]; s < first_slot[i + 1]; s++) {
        fam.modulus_factor[i][s - first_slot[i]] = previous[s];
        mymin = MIN(mymin, previous[s]);
        mymax = MAX(mymax, previous[s]);
        stiffened += previous[s] * bond_weight[s];
        plain += bond_weight[s];
      }
      const double mean = plain > 0.0 ? stiffened / plain : 1.0;
      fam.point_factor[i][0] = fam.point_factor[i][1] = fam.point_factor[i][2] = mean;
    }
    MPI_Allreduce(&mymin, &allmin, 1, MPI_DOUBLE, MPI_MIN, world);
    MPI_Allreduce(&mymax, &allmax, 1, MPI_DOUBLE, MPI_MAX, world);
    if (comm->me == 0)
      utils::logmesg(
          lmp, "fix peri/dg: isotropic correction, {} sweeps, bond factors {:.4g} to {:.4g}\n",
          ISO_SWEEPS, allmin, allmax);
  }
}    // namespace

std::unique_ptr<PeriSurfaceCorrection> make_correction_isotropic(LAMMPS *lmp)
{
  return std::make_unique<IsotropicCorrection>(lmp);
}

}    // namespace LAMMPS_NS
