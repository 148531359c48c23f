/* ----------------------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   fix peri/dg: the bond family of a peridynamic body and its per-point state.
------------------------------------------------------------------------- */

#include "fix_peri_dg.h"

#include "peri_pmb_kernels.h"
#include "peri_quadrature.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "lattice.h"
#include "memory.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

// per-atom restart/exchange record: npartner, then (tag, r0, weight, modulus factor) per
// partner, then family_volume, intact_volume, nintact, strain_rate, gc, g_x, g_y, g_z
static constexpr int PER_PARTNER = 4;
static constexpr int PER_ATOM = 8;
static constexpr int NOUTPUT = 8;

// the sheet thickness of a 2d model as the pair style knows it (1 when it has none)
static double sheet_thickness(Pair *pair)
{
  int dim;
  auto thickness = (double *) pair->extract("thickness", dim);
  return (thickness && *thickness > 0.0) ? *thickness : 1.0;
}

/* ---------------------------------------------------------------------- */

FixPeriDG::FixPeriDG(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), quadrature_mode(QUAD_AUTO), gauss_points(0), correction(0), first(1), version(0), maxpartner(1),
    npartner(nullptr), partner(nullptr), r0(nullptr), weight(nullptr), modulus_factor(nullptr),
    point_factor(nullptr), family_volume(nullptr),
    intact_volume(nullptr), nintact(nullptr), strain_rate(nullptr), gc(nullptr), output(nullptr),
    list(nullptr)
{
  if (!atom->peri_flag)
    error->all(FLERR, "Fix peri/dg requires atom_style peri (it needs per-atom volumes)");

  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "quadrature") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix peri/dg quadrature", error);
      if (strcmp(arg[iarg + 1], "auto") == 0)
        quadrature_mode = QUAD_AUTO;
      else if (strcmp(arg[iarg + 1], "none") == 0)
        quadrature_mode = QUAD_NONE;
      else if (strcmp(arg[iarg + 1], "lammps") == 0)
        quadrature_mode = QUAD_LAMMPS;
      else if (strcmp(arg[iarg + 1], "reference") == 0)
        quadrature_mode = QUAD_REFERENCE;
      else if (strcmp(arg[iarg + 1], "gauss") == 0) {
        if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "fix peri/dg quadrature gauss N", error);
        quadrature_mode = QUAD_GAUSS;
        gauss_points = utils::inumeric(FLERR, arg[iarg + 2], false, lmp);
        if (gauss_points < 1 || gauss_points > 16)
          error->all(FLERR, "Fix peri/dg quadrature gauss takes 1 to 16 points per axis");
        iarg++;
      } else
        error->all(FLERR,
                   "Unknown fix peri/dg quadrature '{}': use auto, none, lammps, gauss N or "
                   "reference",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "correction") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix peri/dg correction", error);
      if (strcmp(arg[iarg + 1], "none") == 0) correction = 0;
      else if (strcmp(arg[iarg + 1], "energy") == 0) correction = 1;
      else if (strcmp(arg[iarg + 1], "isotropic") == 0)
        correction = 2;
      else
        error->all(FLERR, "Unknown fix peri/dg correction '{}': use none, energy or isotropic",
                   arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown fix peri/dg keyword '{}' (known: quadrature, correction)",
                 arg[iarg]);
    }
  }

  restart_global = 1;
  restart_peratom = 1;
  peratom_flag = 1;
  size_peratom_cols = NOUTPUT;
  peratom_freq = 1;
  vector_flag = 1;
  size_vector = 3;
  extvector = 0;
  nevery = 1;

  create_attribute = 1;
  maxexchange_dynamic = 1;
  maxexchange = 1 + PER_PARTNER * maxpartner + PER_ATOM;

  fit_tensor = nullptr;    // only set while the isotropic fit runs
  comm_forward = PeriShpb::QUARTIC_COMPONENTS;    // point factors (3) or a fit tensor (15)
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) {
    npartner[i] = 0;
    family_volume[i] = intact_volume[i] = nintact[i] = 0.0;
    strain_rate[i] = gc[i] = 0.0;
  }
  array_atom = output;
}

/* ---------------------------------------------------------------------- */

FixPeriDG::~FixPeriDG()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(npartner);
  memory->destroy(partner);
  memory->destroy(r0);
  memory->destroy(weight);
  memory->destroy(modulus_factor);
  memory->destroy(point_factor);
  memory->destroy(family_volume);
  memory->destroy(intact_volume);
  memory->destroy(nintact);
  memory->destroy(strain_rate);
  memory->destroy(gc);
  memory->destroy(output);
}

/* ---------------------------------------------------------------------- */

int FixPeriDG::setmask()
{
  // MIN_POST_NEIGHBOR: Modify::setup_post_neighbor() calls only the fixes that ask for it
  // under minimize; without it a minimize as the first run had no bonds at all
  return POST_NEIGHBOR | MIN_POST_NEIGHBOR | END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

void FixPeriDG::init()
{
  if (!force->pair || !force->pair_match("^peri/pmb/rate", 0))
    error->all(FLERR, "Fix peri/dg requires pair_style peri/pmb/rate");
  if (quadrature_mode == QUAD_AUTO)
    error->all(FLERR, "Fix peri/dg quadrature auto was not resolved by the pair style");
  // the lattice sets the weights when the family is built; a restored family has them already
  if (quadrature_mode == QUAD_LAMMPS && first) {
    if (!domain->lattice || domain->lattice->style == Lattice::NONE ||
        domain->lattice->xlattice != domain->lattice->ylattice ||
        domain->lattice->xlattice != domain->lattice->zlattice)
      error->all(FLERR, "Fix peri/dg quadrature lammps needs a cubic lattice (lattice command)");
  }
  if (correction && force->pair_match("^peri/pmb/rate", 0)) {
    int dim;
    auto compat = (int *) force->pair->extract("compat", dim);
    if (compat && *compat)
      error->all(FLERR,
                 "Fix peri/dg correction {} is not available with pair_style "
                 "peri/pmb/rate compat (compat mode reproduces peri/pmb)",
                 correction == 2 ? "isotropic" : "energy");
  }
  if (first) {
    neighbor->add_request(this, NeighConst::REQ_FULL | NeighConst::REQ_OCCASIONAL)
        ->set_cutoff(family_radius());
    // partners of partial cells lie beyond the horizon: they must exist as ghosts
    comm->cutghostuser = MAX(comm->cutghostuser, family_radius() + neighbor->skin);
  }
}

/* ----------------------------------------------------------------------
   farthest partner: the horizon, or with partial volumes the farthest cell centre whose
   cell still reaches into the horizon
------------------------------------------------------------------------- */

double FixPeriDG::family_radius() const
{
  int dim;
  auto horizon = (double **) force->pair->extract("horizon", dim);
  if (!horizon || dim != 2) error->all(FLERR, "Fix peri/dg could not get the horizon");
  double delta_max = 0.0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = 1; j <= atom->ntypes; j++) delta_max = MAX(delta_max, horizon[i][j]);
  if (quadrature_mode != QUAD_GAUSS && quadrature_mode != QUAD_REFERENCE) return delta_max;
  double vmax = 0.0, vall;
  for (int i = 0; i < atom->nlocal; i++) vmax = MAX(vmax, atom->vfrac[i]);
  MPI_Allreduce(&vmax, &vall, 1, MPI_DOUBLE, MPI_MAX, world);
  const double half_diagonal = 0.5 * sqrt((double) domain->dimension) * cell_size(vall);
  return delta_max + half_diagonal;
}

// side of a particle's cubic (square in 2d) cell, from its volume
double FixPeriDG::cell_size(double volume) const
{
  if (domain->dimension == 3) return cbrt(volume);
  return sqrt(volume / sheet_thickness(force->pair));
}

/* ---------------------------------------------------------------------- */

void FixPeriDG::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

/* ----------------------------------------------------------------------
   build the family before the first force evaluation, so that step 0 already
   carries the bond forces and energies
------------------------------------------------------------------------- */

void FixPeriDG::setup_post_neighbor()
{
  if (first) build_family();
}

/* ---------------------------------------------------------------------- */

void FixPeriDG::build_family()
{
  neighbor->build_one(list);

  int dim;
  auto horizon = (double **) force->pair->extract("horizon", dim);
  double **x = atom->x;
  double *vfrac = atom->vfrac;
  int *type = atom->type;
  tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const double lattice = domain->lattice ? domain->lattice->xlattice : 0.0;

  const bool partial = quadrature_mode == QUAD_GAUSS || quadrature_mode == QUAD_REFERENCE;
  const int dimension = domain->dimension;
  const PeriShpb::PartialVolumeQuadrature gauss(MAX(gauss_points, 1), dimension);
  const double reach = family_radius();
  // quadrature weight of partner j seen from i: the share of j's cell inside i's horizon
  auto partner_weight = [&](int i, int j, double rsq) -> double {
    const double delta = horizon[type[i]][type[j]];
    if (!partial) {
      if (rsq > delta * delta) return 0.0;
      return (quadrature_mode == QUAD_LAMMPS)
          ? PeriShpb::lammps_horizon_volume_scale(sqrt(rsq), delta, lattice)
          : 1.0;
    }
    if (rsq > reach * reach) return 0.0;
    const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
    const double h = cell_size(vfrac[j]);
    if (quadrature_mode == QUAD_REFERENCE)
      return PeriShpb::partial_volume_fraction_reference(xi, delta, h, dimension);
    return gauss.weight(xi, delta, h);
  };

  // count first so that the 2d arrays get their final width once
  for (int i = 0; i < nlocal; i++) npartner[i] = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = firstneigh[i][jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      if (partner_weight(i, j, dx * dx + dy * dy + dz * dz) > 0.0) npartner[i]++;
    }
  }
  int mymax = 0;
  for (int i = 0; i < nlocal; i++) mymax = MAX(mymax, npartner[i]);
  MPI_Allreduce(&mymax, &maxpartner, 1, MPI_INT, MPI_MAX, world);
  maxpartner = MAX(maxpartner, 1);
  allocate_partners(atom->nmax);

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    int n = 0;
    family_volume[i] = 0.0;
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = firstneigh[i][jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double w = partner_weight(i, j, rsq);
      if (w <= 0.0) continue;
      partner[i][n] = tag[j];
      r0[i][n] = sqrt(rsq);
      weight[i][n] = w;
      modulus_factor[i][n] = 1.0;
      family_volume[i] += vfrac[j] * w;
      n++;
    }
    // keep partners sorted by tag: break_bond's partner search and restarts stay deterministic
    for (int a = 1; a < n; a++)
      for (int b = a; b > 0 && partner[i][b - 1] > partner[i][b]; b--) {
        std::swap(partner[i][b - 1], partner[i][b]);
        std::swap(r0[i][b - 1], r0[i][b]);
        std::swap(weight[i][b - 1], weight[i][b]);
      }
    npartner[i] = n;
    nintact[i] = n;
    intact_volume[i] = family_volume[i];
    point_factor[i][0] = point_factor[i][1] = point_factor[i][2] = 1.0;
  }
  if (correction == 1) surface_correction(ilist, inum);
  if (correction == 2) isotropic_correction(ilist, inum);

  if (domain->xperiodic || domain->yperiodic || domain->zperiodic) {
    for (int i = 0; i < nlocal; i++)
      for (int jj = 1; jj < npartner[i]; jj++)
        if (partner[i][jj] == partner[i][jj - 1])
          error->one(FLERR,
                     "A particle is its own periodic image's partner: the periodic box must "
                     "be longer than twice the horizon");
  }

  first = 0;
  version++;

  bigint nbond = 0, mine = 0;
  for (int i = 0; i < nlocal; i++) mine += npartner[i];
  MPI_Allreduce(&mine, &nbond, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "fix peri/dg: {} bonds, {:.4g} partners per particle, quadrature {}, "
                   "surface correction {}\n",
                   nbond / 2, atom->natoms ? (double) nbond / atom->natoms : 0.0, quadrature_name(),
                   correction == 2 ? "isotropic" : (correction ? "energy" : "none"));
}

/* ----------------------------------------------------------------------
   energy-equivalence surface correction (Madenci & Oterkus): per-point, per-axis factors
   g_k = W_classical / W_PD,k under uniaxial strain along k, combined per bond by the
   ellipsoidal rule into the bond's micro-modulus factor
------------------------------------------------------------------------- */

void FixPeriDG::surface_correction(int *ilist, int inum)
{
  int dim;
  auto cmod = (double **) force->pair->extract("micro_modulus", dim);
  auto horizon = (double **) force->pair->extract("horizon", dim);
  double **x = atom->x;
  double *vfrac = atom->vfrac;
  int *type = atom->type;
  const int dimension = domain->dimension;
  const double sheet = sheet_thickness(force->pair);
  std::vector<double> vec, vol, w;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    vec.clear();
    vol.clear();
    w.clear();
    for (int jj = 0; jj < npartner[i]; jj++) {
      const int j = domain->closest_image(i, atom->map(partner[i][jj]));
      if (j < 0) error->one(FLERR, "Fix peri/dg: a partner is missing while building the family");
      for (int k = 0; k < 3; k++) vec.push_back(x[j][k] - x[i][k]);
      vol.push_back(vfrac[j]);
      w.push_back(weight[i][jj]);
    }
    const double c = cmod[type[i]][type[i]];
    const double youngs =
        PeriShpb::youngs_modulus_of_micro_modulus(c, horizon[type[i]][type[i]], dimension, sheet);
    PeriShpb::surface_correction_factors(npartner[i], vec.data(), vol.data(), w.data(), c, youngs,
                                         dimension, point_factor[i]);
  }
  // partners' factors: ghosts need them too
  comm->forward_comm(this);
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    for (int jj = 0; jj < npartner[i]; jj++) {
      const int j = domain->closest_image(i, atom->map(partner[i][jj]));
      const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
      modulus_factor[i][jj] = PeriShpb::bond_modulus_factor(xi, point_factor[i], point_factor[j]);
    }
  }
}

/* ----------------------------------------------------------------------
   isotropic surface correction: per-bond factors f_ij >= ISO_MIN_FACTOR fitted so that each
   point's bond-based stiffness tensor is the isotropic one (least squares over all points,
   Tikhonov term towards 1), by ISO_SWEEPS projected-gradient sweeps with Nesterov momentum.
   Every sweep is a Jacobi sweep (all bonds from the residuals of the previous iterate), and the
   residual tensors of ghost partners are communicated before it: the result does not depend on
   the number of ranks, and both ends of a bond compute the same factor.
------------------------------------------------------------------------- */

static constexpr int ISO_SWEEPS = 200;
static constexpr double ISO_MIN_FACTOR = 0.05;
static constexpr double ISO_ALPHA = 1e-3;

void FixPeriDG::isotropic_correction(int *ilist, int inum)
{
  constexpr int NQ = PeriShpb::QUARTIC_COMPONENTS;
  int dim;
  auto cmod = (double **) force->pair->extract("micro_modulus", dim);
  auto horizon = (double **) force->pair->extract("horizon", dim);
  double **x = atom->x;
  double *vfrac = atom->vfrac;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;

  // partner index of every slot (closest image), and the bond weights a = c |xi| V w / 2
  std::vector<int> first_slot(nlocal + 1, 0);
  for (int ii = 0; ii < inum; ii++) first_slot[ilist[ii] + 1] = npartner[ilist[ii]];
  for (int i = 0; i < nlocal; i++) first_slot[i + 1] += first_slot[i];
  const int nslot = first_slot[nlocal];
  std::vector<int> other(nslot);
  std::vector<double> bond_weight(nslot), iterate(nslot, 1.0), previous(nslot, 1.0);
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    for (int jj = 0; jj < npartner[i]; jj++) {
      const int j = domain->closest_image(i, atom->map(partner[i][jj]));
      if (j < 0) error->one(FLERR, "Fix peri/dg: a partner is missing while building the family");
      const int s = first_slot[i] + jj;
      other[s] = j;
      bond_weight[s] = 0.5 * cmod[type[i]][type[j]] * r0[i][jj] * vfrac[j] * weight[i][jj];
    }
  }
  // the isotropic stiffness of point i, from the Young's modulus its micro-modulus stands for
  // (the inverse of micro_modulus_3d / micro_modulus_2d)
  const int dimension = domain->dimension;
  const double sheet = sheet_thickness(force->pair);
  auto stiffness = [&](int i, double *out) {
    const double youngs = PeriShpb::youngs_modulus_of_micro_modulus(
        cmod[type[i]][type[i]], horizon[type[i]][type[i]], dimension, sheet);
    PeriShpb::isotropic_bond_stiffness(youngs, out, dimension);
  };
  auto monomials = [&](int i, int j, double *t) {
    const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
    PeriShpb::quartic_monomials(xi, t);
  };
  // point tensors sum_j a_ij f_ij T_ij (minus C if subtract) of the owned points, into fit_tensor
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

  memory->create(fit_tensor, MAX(nall, 1), NQ, "peri/dg:fit_tensor");
  double **curvature = nullptr;
  memory->create(curvature, MAX(nall, 1), NQ, "peri/dg:curvature");
  point_tensors(iterate, false);
  comm->forward_comm(this);
  for (int i = 0; i < nall; i++)
    for (int d = 0; d < NQ; d++) curvature[i][d] = fit_tensor[i][d];

  // residuals of the start (every factor 1); each sweep then updates all bonds from them and
  // accumulates the tensors of the new iterate in the same pass (one monomial evaluation per
  // bond and sweep), and forwards the new residuals to the ghosts
  std::vector<double> accum((size_t) nlocal * NQ);
  point_tensors(iterate, true);
  comm->forward_comm(this);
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
            bond_weight[s], t, fit_tensor[i], fit_tensor[j], curvature[i], curvature[j], iterate[s],
            ISO_ALPHA, ISO_MIN_FACTOR);
        iterate[s] = next + beta * (next - previous[s]);
        previous[s] = next;
        for (int d = 0; d < NQ; d++) sum[d] += bond_weight[s] * iterate[s] * t[d];
      }
    }
    for (int i = 0; i < nlocal; i++) {
      stiffness(i, target.data());
      for (int d = 0; d < NQ; d++) fit_tensor[i][d] = accum[(size_t) i * NQ + d] - target[d];
    }
    comm->forward_comm(this);
  }
  memory->destroy(curvature);
  memory->destroy(fit_tensor);
  fit_tensor = nullptr;

  // per-point output: the mean factor of the point's bonds, weighted as a uniform stretch
  // weights their energy (|xi| V w), the same in the three columns
  double mymin = 1.0, mymax = 1.0, allmin, allmax;
  for (int i = 0; i < nlocal; i++) {
    double stiffened = 0.0, plain = 0.0;
    for (int s = first_slot[i]; s < first_slot[i + 1]; s++) {
      modulus_factor[i][s - first_slot[i]] = previous[s];
      mymin = MIN(mymin, previous[s]);
      mymax = MAX(mymax, previous[s]);
      stiffened += previous[s] * bond_weight[s];
      plain += bond_weight[s];
    }
    const double mean = plain > 0.0 ? stiffened / plain : 1.0;
    point_factor[i][0] = point_factor[i][1] = point_factor[i][2] = mean;
  }
  MPI_Allreduce(&mymin, &allmin, 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(&mymax, &allmax, 1, MPI_DOUBLE, MPI_MAX, world);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "fix peri/dg: isotropic correction, {} sweeps, bond factors {:.4g} to {:.4g}\n",
                   ISO_SWEEPS, allmin, allmax);
}

int FixPeriDG::pack_forward_comm(int n, int *list_, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  if (fit_tensor) {
    for (int k = 0; k < n; k++)
      for (int d = 0; d < PeriShpb::QUARTIC_COMPONENTS; d++) buf[m++] = fit_tensor[list_[k]][d];
    return m;
  }
  for (int k = 0; k < n; k++)
    for (int d = 0; d < 3; d++) buf[m++] = point_factor[list_[k]][d];
  return m;
}

void FixPeriDG::unpack_forward_comm(int n, int first_, double *buf)
{
  int m = 0;
  if (fit_tensor) {
    for (int i = first_; i < first_ + n; i++)
      for (int d = 0; d < PeriShpb::QUARTIC_COMPONENTS; d++) fit_tensor[i][d] = buf[m++];
    return;
  }
  for (int i = first_; i < first_ + n; i++)
    for (int d = 0; d < 3; d++) point_factor[i][d] = buf[m++];
}

const char *FixPeriDG::quadrature_name() const
{
  switch (quadrature_mode) {
    case QUAD_NONE:
      return "none";
    case QUAD_LAMMPS:
      return "lammps";
    case QUAD_GAUSS:
      return "gauss";
    case QUAD_REFERENCE:
      return "reference";
  }
  return "auto";
}

/* ---------------------------------------------------------------------- */

int FixPeriDG::find_slot(int i, tagint partner_tag) const
{
  for (int jj = 0; jj < npartner[i]; jj++)
    if (partner[i][jj] == partner_tag) return jj;
  return -1;
}

/* ---------------------------------------------------------------------- */

void FixPeriDG::setup(int /*vflag*/)
{
  fill_output();
}

void FixPeriDG::end_of_step()
{
  fill_output();
}

// damage (Eq 3.8), rate, G_c and intact bonds of every owned particle, for dumps and computes
void FixPeriDG::fill_output()
{
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    output[i][0] = family_volume[i] > 0.0 ? 1.0 - intact_volume[i] / family_volume[i] : 0.0;
    output[i][1] = strain_rate[i];
    output[i][2] = gc[i];
    output[i][3] = nintact[i];
    output[i][4] = family_volume[i];
    output[i][5] = point_factor[i][0];
    output[i][6] = point_factor[i][1];
    output[i][7] = point_factor[i][2];
  }
}

/* ----------------------------------------------------------------------
   1 = intact bonds, 2 = broken bonds, 3 = bonds in the reference family
------------------------------------------------------------------------- */

double FixPeriDG::compute_vector(int n)
{
  bigint mine[2] = {0, 0}, all[2] = {0, 0};
  for (int i = 0; i < atom->nlocal; i++) {
    mine[1] += npartner[i];
    mine[0] += (bigint) nintact[i];
  }
  MPI_Allreduce(mine, all, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  // every bond is stored at both of its ends
  if (n == 0) return 0.5 * all[0];
  if (n == 1) return 0.5 * (all[1] - all[0]);
  return 0.5 * all[1];
}

/* ---------------------------------------------------------------------- */

double FixPeriDG::memory_usage()
{
  const double nmax = atom->nmax;
  double bytes = nmax * sizeof(int);
  bytes += nmax * maxpartner * (sizeof(tagint) + 3 * sizeof(double));
  bytes += nmax * PER_ATOM * sizeof(double);
  bytes += nmax * NOUTPUT * sizeof(double);
  return bytes;
}

/* ---------------------------------------------------------------------- */

void FixPeriDG::allocate_partners(int nmax)
{
  memory->destroy(partner);
  memory->destroy(r0);
  memory->destroy(weight);
  memory->destroy(modulus_factor);
  partner = nullptr;
  r0 = weight = modulus_factor = nullptr;
  memory->grow(partner, nmax, maxpartner, "peri/dg:partner");
  memory->grow(r0, nmax, maxpartner, "peri/dg:r0");
  memory->grow(weight, nmax, maxpartner, "peri/dg:weight");
  memory->grow(modulus_factor, nmax, maxpartner, "peri/dg:modulus_factor");
  maxexchange = 1 + PER_PARTNER * maxpartner + PER_ATOM;
}

void FixPeriDG::grow_arrays(int nmax)
{
  memory->grow(npartner, nmax, "peri/dg:npartner");
  memory->grow(partner, nmax, maxpartner, "peri/dg:partner");
  memory->grow(r0, nmax, maxpartner, "peri/dg:r0");
  memory->grow(weight, nmax, maxpartner, "peri/dg:weight");
  memory->grow(modulus_factor, nmax, maxpartner, "peri/dg:modulus_factor");
  memory->grow(point_factor, nmax, 3, "peri/dg:point_factor");
  memory->grow(family_volume, nmax, "peri/dg:family_volume");
  memory->grow(intact_volume, nmax, "peri/dg:intact_volume");
  memory->grow(nintact, nmax, "peri/dg:nintact");
  memory->grow(output, nmax, NOUTPUT, "peri/dg:output");
  array_atom = output;
  memory->grow(strain_rate, nmax, "peri/dg:strain_rate");
  memory->grow(gc, nmax, "peri/dg:gc");
}

// particles created after the family was built have no bonds
void FixPeriDG::set_arrays(int i)
{
  npartner[i] = 0;
  family_volume[i] = intact_volume[i] = nintact[i] = 0.0;
  strain_rate[i] = gc[i] = 0.0;
  point_factor[i][0] = point_factor[i][1] = point_factor[i][2] = 1.0;
}

void FixPeriDG::copy_arrays(int i, int j, int /*delflag*/)
{
  npartner[j] = npartner[i];
  for (int m = 0; m < npartner[i]; m++) {
    partner[j][m] = partner[i][m];
    r0[j][m] = r0[i][m];
    weight[j][m] = weight[i][m];
    modulus_factor[j][m] = modulus_factor[i][m];
  }
  for (int d = 0; d < 3; d++) point_factor[j][d] = point_factor[i][d];
  family_volume[j] = family_volume[i];
  intact_volume[j] = intact_volume[i];
  nintact[j] = nintact[i];
  strain_rate[j] = strain_rate[i];
  gc[j] = gc[i];
}

// broken bonds travel too: damage, restarts and the broken-bond count need them
int FixPeriDG::pack_exchange(int i, double *buf)
{
  int m = 0;
  buf[m++] = npartner[i];
  for (int n = 0; n < npartner[i]; n++) {
    buf[m++] = ubuf(partner[i][n]).d;
    buf[m++] = r0[i][n];
    buf[m++] = weight[i][n];
    buf[m++] = modulus_factor[i][n];
  }
  buf[m++] = family_volume[i];
  buf[m++] = intact_volume[i];
  buf[m++] = nintact[i];
  buf[m++] = strain_rate[i];
  buf[m++] = gc[i];
  for (int d = 0; d < 3; d++) buf[m++] = point_factor[i][d];
  return m;
}

int FixPeriDG::unpack_exchange(int nlocal, double *buf)
{
  int m = 0;
  npartner[nlocal] = static_cast<int>(buf[m++]);
  for (int n = 0; n < npartner[nlocal]; n++) {
    partner[nlocal][n] = (tagint) ubuf(buf[m++]).i;
    r0[nlocal][n] = buf[m++];
    weight[nlocal][n] = buf[m++];
    modulus_factor[nlocal][n] = buf[m++];
  }
  family_volume[nlocal] = buf[m++];
  intact_volume[nlocal] = buf[m++];
  nintact[nlocal] = buf[m++];
  strain_rate[nlocal] = buf[m++];
  gc[nlocal] = buf[m++];
  for (int d = 0; d < 3; d++) point_factor[nlocal][d] = buf[m++];
  return m;
}

/* ---------------------------------------------------------------------- */

void FixPeriDG::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    double list[5] = {(double) first, (double) maxpartner, (double) quadrature_mode,
                      (double) gauss_points, (double) correction};
    int size = 5 * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 5, fp);
  }
}

void FixPeriDG::restart(char *buf)
{
  auto list = (double *) buf;
  first = static_cast<int>(list[0]);
  maxpartner = static_cast<int>(list[1]);
  const int stored_mode = static_cast<int>(list[2]);
  if (quadrature_mode == QUAD_AUTO) {
    quadrature_mode = stored_mode;
    gauss_points = static_cast<int>(list[3]);
  }
  if (static_cast<int>(list[4]) != correction)
    error->all(FLERR, "Fix peri/dg correction differs from the one in the restart file");
  if (stored_mode != quadrature_mode)
    error->all(FLERR,
               "Fix peri/dg quadrature differs from the one in the restart file; the bond "
               "family stored there was built with the other one");
  allocate_partners(atom->nmax);
  version++;
}

int FixPeriDG::pack_restart(int i, double *buf)
{
  buf[0] = size_restart(i);
  return 1 + pack_exchange(i, &buf[1]);
}

void FixPeriDG::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  unpack_exchange(nlocal, &extra[nlocal][m]);
}

int FixPeriDG::size_restart(int nlocal)
{
  return 2 + PER_PARTNER * npartner[nlocal] + PER_ATOM;
}

int FixPeriDG::maxsize_restart()
{
  return 2 + PER_PARTNER * maxpartner + PER_ATOM;
}
