/* ----------------------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   fix peri/dg: the bond family of a peridynamic body and its per-point state.
------------------------------------------------------------------------- */

#include "fix_peri_dg.h"

#include "peri_correction.h"
#include "peri_pmb_kernels.h"
#include "peri_quadrature.h"
#include "peri_restart_record.h"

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
#include <cstdint>
#include <cstring>
#include <stdexcept>

using namespace LAMMPS_NS;
using namespace FixConst;

// per-atom restart/exchange record: npartner, then (tag, r0, weight, modulus factor) per
// partner, then family_volume, intact_volume, nintact, strain_rate, gc, g_x, g_y, g_z
static constexpr int PER_PARTNER = 4;
static constexpr int PER_ATOM = 13;
// per-atom restart records of files written before own_tag and broken_force_ were kept
static constexpr int PER_ATOM_OLD = 8;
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
    Fix(lmp, narg, arg), first(1), version(0), maxpartner(1), npartner(nullptr), partner(nullptr),
    r0(nullptr), weight(nullptr), modulus_factor(nullptr), point_factor(nullptr),
    family_volume(nullptr), intact_volume(nullptr), nintact(nullptr), strain_rate(nullptr),
    gc(nullptr), own_tag(nullptr), broken_force_(nullptr),
    broken_step_(-1), position_sum_{0.0, 0.0}, restored_sum_{0.0, 0.0}, positions_restored_(false),
    any_broken_(false), output(nullptr), list(nullptr), forward_array(nullptr), forward_ncol(0),
    forward_gc(false)
{
  if (!atom->peri_flag)
    error->all(FLERR, "Fix peri/dg requires atom_style peri (it needs per-atom volumes)");

  quadrature.name = "auto";
  set_correction("none");
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "quadrature") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix peri/dg quadrature", error);
      const std::string name = arg[iarg + 1];
      const int nargs = PeriShpb::Quadrature::argument_count(name);
      if (name != "auto" && nargs < 0) {
        std::string known = "auto";
        for (const auto &q : PeriShpb::Quadrature::names()) known += ", " + q;
        error->all(FLERR, "Unknown fix peri/dg quadrature '{}': use {}", name, known);
      }
      if (iarg + 2 + MAX(nargs, 0) > narg)
        utils::missing_cmd_args(
            FLERR, "fix peri/dg quadrature " + PeriShpb::Quadrature::usage(name), error);
      std::vector<double> args;
      for (int k = 0; k < nargs; k++)
        args.push_back(utils::inumeric(FLERR, arg[iarg + 2 + k], false, lmp));
      if (name == "auto")
        quadrature = PeriShpb::Quadrature{"auto", {}, nullptr};
      else
        set_quadrature(name, args);
      iarg += 2 + MAX(nargs, 0);
    } else if (strcmp(arg[iarg], "correction") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix peri/dg correction", error);
      set_correction(arg[iarg + 1]);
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

  comm_forward = MAX_FORWARD_COLUMNS;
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

void FixPeriDG::set_quadrature(const std::string &name, const std::vector<double> &args)
{
  try {
    quadrature = PeriShpb::Quadrature::create(name, args, domain->dimension);
  } catch (std::invalid_argument &e) {
    error->all(FLERR, "Fix peri/dg: {}", e.what());
  }
}

void FixPeriDG::set_correction(const std::string &name)
{
  correction = PeriSurfaceCorrection::create(lmp, name);
  if (!correction)
    error->all(FLERR, "Unknown fix peri/dg correction '{}': use {}", name,
               PeriSurfaceCorrection::known_names());
  correction_name_ = name;
}

void FixPeriDG::resolve_quadrature(const std::string &name)
{
  if (quadrature.name == "auto") set_quadrature(name, {});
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
  memory->destroy(own_tag);
  memory->destroy(broken_force_);
  memory->destroy(output);
}

/* ---------------------------------------------------------------------- */

int FixPeriDG::setmask()
{
  // MIN_POST_NEIGHBOR: Modify::setup_post_neighbor() calls only the fixes that ask for it
  // under minimize; without it a minimize as the first run had no bonds at all
  return POST_NEIGHBOR | MIN_POST_NEIGHBOR;
}

/* ---------------------------------------------------------------------- */

void FixPeriDG::init()
{
  if (!force->pair || !force->pair_match("^peri/pmb/rate", 0))
    error->all(FLERR, "Fix peri/dg requires pair_style peri/pmb/rate or peri/pmb/rate/compat");
  if (quadrature.name == "auto")
    error->all(FLERR, "Fix peri/dg quadrature auto was not resolved by the pair style");
  if (!first) {
    // every rank learns of a renumbering, so that the message reaches the log
    bigint mine = 0, all = 0;
    for (int i = 0; i < atom->nlocal; i++)
      if (own_tag[i] != atom->tag[i]) mine++;
    MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    if (all > 0)
      error->all(FLERR,
                 "Fix peri/dg: atom IDs changed after the bond family was built ({} atoms "
                 "have new IDs): the family names its partners by ID. Use 'delete_atoms ... "
                 "compress no' and do not reset atom IDs after the first run",
                 all);
  }
  // the lattice sets the weights when the family is built; a restored family has them already
  if (quadrature.name == "lammps" && first) {
    if (!domain->lattice || domain->lattice->style == Lattice::NONE ||
        domain->lattice->xlattice != domain->lattice->ylattice ||
        domain->lattice->xlattice != domain->lattice->zlattice)
      error->all(FLERR, "Fix peri/dg quadrature lammps needs a cubic lattice (lattice command)");
  }
  if (correction_name_ != "none") {
    int dim;
    auto compat = (int *) force->pair->extract("compat", dim);
    if (compat && *compat)
      error->all(FLERR,
                 "Fix peri/dg correction {} is not available with pair_style "
                 "peri/pmb/rate/compat (compat mode reproduces peri/pmb)",
                 correction_name_);
  }
  if (first) {
    // an occasional list keeps pairs up to its cutoff exactly (no skin): a little beyond
    // the family's reach, so that partners at the horizon to round-off are in it
    neighbor->add_request(this, NeighConst::REQ_FULL | NeighConst::REQ_OCCASIONAL)
        ->set_cutoff(family_radius() * (1.0 + 1e3 * PeriShpb::FAMILY_CUTOFF_TOLERANCE));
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
  if (!quadrature.rule->partial_cells()) return delta_max;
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

  const PeriShpb::QuadratureRule &rule = *quadrature.rule;
  const bool partial = rule.partial_cells();
  const double reach = family_radius();
  // LAMMPS's own cutoff test for its rule (peri/pmb/rate/compat), else partners at the
  // horizon to round-off belong to the family (PeriShpb::family_cutoff_sq)
  const bool exact_cutoff = quadrature.name == "lammps";
  // quadrature weight of partner j seen from i
  auto partner_weight = [&](int i, int j, double rsq) -> double {
    const double delta = horizon[type[i]][type[j]];
    if (rsq > PeriShpb::family_cutoff_sq(partial ? reach : delta, exact_cutoff)) return 0.0;
    const double xi[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
    return rule.weight(xi, sqrt(rsq), delta, cell_size(vfrac[j]), lattice);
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
    own_tag[i] = tag[i];
    nintact[i] = n;
    intact_volume[i] = family_volume[i];
    point_factor[i][0] = point_factor[i][1] = point_factor[i][2] = 1.0;
  }
  correction->apply(*this, ilist, inum);
  fill_output();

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
                   nbond / 2, atom->natoms ? (double) nbond / atom->natoms : 0.0, quadrature.name,
                   correction_name_);
}

/* ----------------------------------------------------------------------
   forward communication: a per-atom array of a surface correction, or the points' G_c
------------------------------------------------------------------------- */

void FixPeriDG::forward_columns(double **array, int ncolumns)
{
  if (ncolumns < 1 || ncolumns > MAX_FORWARD_COLUMNS)
    error->all(FLERR, "Fix peri/dg: cannot forward {} columns", ncolumns);
  forward_array = array;
  forward_ncol = ncolumns;
  comm->forward_comm(this, ncolumns);
  forward_array = nullptr;
}

void FixPeriDG::forward_point_gc()
{
  forward_gc = true;
  comm->forward_comm(this, 1);
  forward_gc = false;
}

int FixPeriDG::pack_forward_comm(int n, int *list_, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  if (forward_gc) {
    for (int k = 0; k < n; k++) buf[m++] = gc[list_[k]];
    return m;
  }
  for (int k = 0; k < n; k++)
    for (int d = 0; d < forward_ncol; d++) buf[m++] = forward_array[list_[k]][d];
  return m;
}

void FixPeriDG::unpack_forward_comm(int n, int first_, double *buf)
{
  int m = 0;
  if (forward_gc) {
    for (int i = first_; i < first_ + n; i++) gc[i] = buf[m++];
    return;
  }
  for (int i = first_; i < first_ + n; i++)
    for (int d = 0; d < forward_ncol; d++) forward_array[i][d] = buf[m++];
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

// damage (Eq 3.8), rate, G_c and intact bonds of every owned particle, for dumps and computes
void FixPeriDG::fill_output()
{
  for (int i = 0; i < atom->nlocal; i++) fill_row(i);
}

void FixPeriDG::fill_row(int i)
{
  output[i][0] = damage(i);
  output[i][1] = strain_rate[i];
  output[i][2] = gc[i];
  output[i][3] = nintact[i];
  output[i][4] = family_volume[i];
  output[i][5] = point_factor[i][0];
  output[i][6] = point_factor[i][1];
  output[i][7] = point_factor[i][2];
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
  memory->grow(own_tag, nmax, "peri/dg:own_tag");
  memory->grow(broken_force_, nmax, 4, "peri/dg:broken_force");
}

// particles created after the family was built have no bonds
void FixPeriDG::set_arrays(int i)
{
  npartner[i] = 0;
  family_volume[i] = intact_volume[i] = nintact[i] = 0.0;
  strain_rate[i] = gc[i] = 0.0;
  point_factor[i][0] = point_factor[i][1] = point_factor[i][2] = 1.0;
  for (int d = 0; d < 4; d++) broken_force_[i][d] = 0.0;
  own_tag[i] = atom->tag[i];
  fill_row(i);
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
  for (int d = 0; d < NOUTPUT; d++) output[j][d] = output[i][d];
  family_volume[j] = family_volume[i];
  intact_volume[j] = intact_volume[i];
  nintact[j] = nintact[i];
  strain_rate[j] = strain_rate[i];
  gc[j] = gc[i];
  for (int d = 0; d < 4; d++) broken_force_[j][d] = broken_force_[i][d];
  own_tag[j] = own_tag[i];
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
  for (int d = 0; d < 4; d++) buf[m++] = broken_force_[i][d];
  buf[m++] = ubuf(own_tag[i]).d;
  return m;
}

int FixPeriDG::unpack_exchange(int nlocal, double *buf)
{
  return unpack_atom(nlocal, buf, true);
}

// with_broken: the record holds broken_force_ (all but restart files of older builds)
int FixPeriDG::unpack_atom(int nlocal, const double *buf, bool with_broken)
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
  for (int d = 0; d < 4; d++) broken_force_[nlocal][d] = with_broken ? buf[m++] : 0.0;
  // older restart records hold no ID: the atom's own, as the file gives it
  own_tag[nlocal] = with_broken ? (tagint) ubuf(buf[m++]).i : atom->tag[nlocal];
  if (with_broken) any_broken_ = true;
  fill_row(nlocal);
  return m;
}

/* ---------------------------------------------------------------------- */

// a named record (peri_restart_record.h): whether the family is built, the widest family,
// the quadrature (name and arguments) and the surface correction
void FixPeriDG::write_restart(FILE *fp)
{
  // every rank calls this: the positions' sums are reduced here, the record is rank 0's
  // (the atoms stand where the last force evaluation saw them)
  double mine[2], global[2];
  position_sums(mine);
  MPI_Allreduce(mine, global, 2, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me != 0) return;
  PeriShpb::RestartRecord rec;
  rec.add("first", (double) first);
  rec.add("maxpartner", (double) maxpartner);
  rec.add("quadrature", quadrature.coefficients, {quadrature.name});
  rec.add("correction", std::vector<double>{}, {correction_name_});
  rec.add("broken_step", (double) broken_step_);
  rec.add("positions", std::vector<double>{global[0], global[1]});
  const std::string bytes = rec.serialise();
  int size = (int) bytes.size();
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(bytes.data(), 1, bytes.size(), fp);
}

void FixPeriDG::restart(char *buf)
{
  std::string stored_quadrature, stored_correction;
  std::vector<double> stored_args;
  if (PeriShpb::RestartRecord::recognise(buf, sizeof(std::int32_t))) {
    try {
      const auto rec = PeriShpb::RestartRecord::parse(buf, PeriShpb::RestartRecord::length(buf));
      first = static_cast<int>(rec.number("first"));
      maxpartner = static_cast<int>(rec.number("maxpartner"));
      const auto &q = rec.get("quadrature");
      const auto &c = rec.get("correction");
      if (q.words.size() != 1 || c.words.size() != 1) throw std::invalid_argument("bad names");
      stored_quadrature = q.words[0];
      stored_args = q.numbers;
      stored_correction = c.words[0];
      // files of older builds have none: their broken-bond forces are not kept
      if (rec.find("broken_step")) broken_step_ = (bigint) rec.number("broken_step");
      if (const auto *f = rec.find("positions"))
        if (f->numbers.size() == 2) {
          restored_sum_[0] = f->numbers[0];
          restored_sum_[1] = f->numbers[1];
          positions_restored_ = true;
        }
    } catch (std::invalid_argument &e) {
      error->all(FLERR, "Fix peri/dg: the restart file's record is unreadable: {}", e.what());
    }
  } else {
    // the positional record of an older PERI-SHPB: first, maxpartner, quadrature (0 none,
    // 1 lammps, 2 gauss, 3 reference), Gauss points, correction (0 none, 1 energy, 2 isotropic)
    auto list = (double *) buf;
    static const char *old_quadrature[4] = {"none", "lammps", "gauss", "reference"};
    static const char *old_correction[3] = {"none", "energy", "isotropic"};
    const int mode = static_cast<int>(list[2]), corr = static_cast<int>(list[4]);
    if (mode < 0 || mode > 3 || corr < 0 || corr > 2)
      error->all(FLERR, "Fix peri/dg: the restart file holds a record this version cannot read");
    first = static_cast<int>(list[0]);
    maxpartner = static_cast<int>(list[1]);
    stored_quadrature = old_quadrature[mode];
    if (mode == 2) stored_args = {list[3]};
    stored_correction = old_correction[corr];
  }
  if (quadrature.name == "auto") set_quadrature(stored_quadrature, stored_args);
  if (stored_correction != correction_name_)
    error->all(FLERR,
               "Fix peri/dg correction {} differs from the one in the restart file ({}); the "
               "family stored there was corrected with that one",
               correction_name_, stored_correction);
  if (stored_quadrature != quadrature.name || stored_args != quadrature.coefficients)
    error->all(FLERR,
               "Fix peri/dg quadrature {} differs from the one in the restart file ({}); the "
               "bond family stored there was built with the other one",
               quadrature.name, stored_quadrature);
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
  const int size = static_cast<int>(extra[nlocal][m]);
  m++;
  const int np = static_cast<int>(extra[nlocal][m]);
  const bool current = size == 2 + PER_PARTNER * np + PER_ATOM;
  if (!current && size != 2 + PER_PARTNER * np + PER_ATOM_OLD)
    error->one(FLERR,
               "Fix peri/dg: a per-atom record of the restart file has {} values, which "
               "no version of this fix writes for {} partners",
               size, np);
  unpack_atom(nlocal, &extra[nlocal][m], current);
}

void FixPeriDG::check_atom_ids() const
{
  const tagint *tag = atom->tag;
  for (int i = 0; i < atom->nlocal; i++)
    if (own_tag[i] != tag[i])
      error->one(FLERR,
                 "Fix peri/dg: atom IDs changed after the bond family was built (atom {} was "
                 "{}): the family names its partners by ID. Use 'delete_atoms ... compress no' "
                 "and do not reset atom IDs after the first run",
                 tag[i], own_tag[i]);
}

/* ----------------------------------------------------------------------
   the broken-bond forces of a new evaluation: the old ones are cleared (they belong to an
   earlier step, or to positions that have changed since), unless the evaluation repeats
   the last one (a new run's set-up at the same step and positions)
------------------------------------------------------------------------- */

void FixPeriDG::position_sums(double sums[2]) const
{
  const double *const *x = atom->x;
  const imageint *image = atom->image;
  const tagint *tag = atom->tag;
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;
  sums[0] = sums[1] = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    double u[3] = {x[i][0], x[i][1], x[i][2]};
    if (periodic) domain->unmap(x[i], image[i], u);    // a wrap between runs is no move
    // a weight in [1, 2) from the ID, so that displacements that sum to zero still show
    const double w =
        1.0 + (double) (((std::uint64_t) tag[i] * 2654435761ULL) % 4294967296ULL) / 4294967296.0;
    sums[0] += w * (u[0] + 1.37 * u[1] + 1.91 * u[2]);
    sums[1] += w * (fabs(u[0]) + 1.37 * fabs(u[1]) + 1.91 * fabs(u[2]));
  }
}

// at the end of a run the atoms stand where its last force evaluation saw them
void FixPeriDG::post_run()
{
  position_sums(position_sum_);
  positions_restored_ = false;
}

bool FixPeriDG::same_positions()
{
  double mine[4], all[4];
  position_sums(mine);
  mine[2] = positions_restored_ ? 0.0 : position_sum_[0];
  mine[3] = positions_restored_ ? 0.0 : position_sum_[1];
  MPI_Allreduce(mine, all, 4, MPI_DOUBLE, MPI_SUM, world);
  if (positions_restored_) all[2] = restored_sum_[0], all[3] = restored_sum_[1];
  // round-off of summing in another order (atoms change ranks at a set-up)
  const double scale = MAX(all[1], all[3]);
  return fabs(all[0] - all[2]) <= 1e-12 * scale && fabs(all[1] - all[3]) <= 1e-12 * scale;
}

void FixPeriDG::start_broken_forces(bigint step, bool repeat)
{
  if (repeat) return;
  if (any_broken_) {
    const int nlocal = atom->nlocal;
    for (int i = 0; i < nlocal; i++)
      for (int d = 0; d < 4; d++) broken_force_[i][d] = 0.0;
  }
  any_broken_ = false;
  broken_step_ = step;
}

int FixPeriDG::size_restart(int nlocal)
{
  return 2 + PER_PARTNER * npartner[nlocal] + PER_ATOM;
}

int FixPeriDG::maxsize_restart()
{
  return 2 + PER_PARTNER * maxpartner + PER_ATOM;
}
