/* ----------------------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   pair_style peri/pmb/rate/compat: LAMMPS's pair_style peri/pmb (Parks et al.) on the
   vectorised bond table of peri/pmb/rate: forces, energy and virial equal peri/pmb's to
   round-off (tests/decks/test_compat_vs_peri_pmb.py).
------------------------------------------------------------------------- */

#include "pair_peri_pmb_rate_compat.h"

#include "fix_peri_dg.h"
#include "peri_restart_record.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "lattice.h"
#include "memory.h"

#include <cfloat>
#include <cstring>

using namespace LAMMPS_NS;
using PeriShpb::BondTable;
using PeriShpb::RestartRecord;

namespace {
// peri/pmb's short-range force acts inside 1.35 lattice spacings
constexpr double COMPAT_CONTACT_FACTOR = 1.35;
}    // namespace

PairPeriPMBRateCompat::PairPeriPMBRateCompat(LAMMPS *_lmp) :
    PairPeriPMBRate(_lmp), s00(nullptr), alpha(nullptr)
{
  contact_symmetric = true;
  compat_flag = 1;
  continue_runs = false;    // peri/pmb evaluates the step again at a run's set-up
  contact_factor = COMPAT_CONTACT_FACTOR;
}

PairPeriPMBRateCompat::~PairPeriPMBRateCompat()
{
  memory->destroy(s00);
  memory->destroy(alpha);
}

void PairPeriPMBRateCompat::allocate_compat()
{
  if (!allocated) allocate();
  if (s00) return;
  const int n = atom->ntypes + 1;
  memory->create(s00, n, n, "pair:s00");
  memory->create(alpha, n, n, "pair:alpha");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) s00[i][j] = alpha[i][j] = 0.0;
}

/* ---------------------------------------------------------------------- */

void PairPeriPMBRateCompat::settings(int narg, char ** /*arg*/)
{
  if (narg > 0)
    error->all(FLERR,
               "Pair style peri/pmb/rate/compat takes no arguments; its parameters go in "
               "pair_coeff as in peri/pmb: c delta s00 alpha");
  contact_factor = COMPAT_CONTACT_FACTOR;
}

// pair_coeff I J c delta s00 alpha
void PairPeriPMBRateCompat::coeff(int narg, char **arg)
{
  if (narg != 6)
    error->all(FLERR,
               "Pair_coeff for peri/pmb/rate/compat takes exactly: I J c delta s00 alpha "
               "(got {} arguments)",
               narg);
  allocate_compat();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double c_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double delta = utils::numeric(FLERR, arg[3], false, lmp);
  const double s00_one = utils::numeric(FLERR, arg[4], false, lmp);
  const double alpha_one = utils::numeric(FLERR, arg[5], false, lmp);
  if (c_one <= 0.0) error->all(FLERR, "Pair_coeff peri/pmb/rate/compat: c must be > 0");
  if (delta <= 0.0) error->all(FLERR, "Pair_coeff peri/pmb/rate/compat: delta must be > 0");
  if (s00_one <= 0.0) error->all(FLERR, "Pair_coeff peri/pmb/rate/compat: s00 must be > 0");
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      micro_modulus[i][j] = c_one;
      horizon[i][j] = delta;
      s00[i][j] = s00_one;
      alpha[i][j] = alpha_one;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect type range for pair_coeff peri/pmb/rate/compat");
}

/* ---------------------------------------------------------------------- */

void PairPeriPMBRateCompat::init_style()
{
  // peri/pmb takes its lattice constant from the lattice command; after read_restart, where
  // no lattice is defined, the one stored in the restart file is used
  const bool no_lattice = !domain->lattice || domain->lattice->style == Lattice::NONE;
  if (no_lattice && spacing_restart > 0.0) {
    spacing = spacing_restart;
  } else {
    if (no_lattice || domain->lattice->xlattice != domain->lattice->ylattice ||
        domain->lattice->xlattice != domain->lattice->zlattice)
      error->all(FLERR,
                 "Pair style peri/pmb/rate/compat requires a cubic lattice (lattice command), "
                 "as peri/pmb does");
    spacing = domain->lattice->xlattice;
  }
  init_common("lammps");
  if (fix_dg->quadrature_name() != "lammps")
    error->all(FLERR,
               "Pair style peri/pmb/rate/compat needs fix peri/dg with 'quadrature lammps' (the "
               "volume scaling of peri/pmb)");
  comm_forward = 0;
}

double PairPeriPMBRateCompat::init_one(int i, int j)
{
  if (setflag[i][j] == 0)
    error->all(FLERR, "Pair_coeff peri/pmb/rate/compat is not set for atom types {} {}", i, j);
  micro_modulus[j][i] = micro_modulus[i][j];
  horizon[j][i] = horizon[i][j];
  s00[j][i] = s00[i][j];
  alpha[j][i] = alpha[i][j];
  cut_contact[i][j] = cut_contact[j][i] = contact_factor * spacing;
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "peri/pmb/rate/compat types {} {}: c = {:.8g} delta = {:.8g} s00 = {:.8g} "
                   "alpha = {:.8g}\n",
                   i, j, micro_modulus[i][j], horizon[i][j], s00[i][j], alpha[i][j]);
  return cut_contact[i][j];
}

/* ---------------------------------------------------------------------- */

void PairPeriPMBRateCompat::set_class_coefficients()
{
  const int ntypes = atom->ntypes;
  const auto &classes = table.classes();
  class_cw.resize(classes.size());
  class_s00.resize(classes.size());
  class_alpha.resize(classes.size());
  for (size_t k = 0; k < classes.size(); k++) {
    const int it = classes[k].pairtype / ntypes + 1, jt = classes[k].pairtype % ntypes + 1;
    class_cw[k] = micro_modulus[it][jt] * classes[k].weight;
    class_s00[k] = s00[it][jt];
    class_alpha[k] = alpha[it][jt];
  }
}

// peri/pmb's criterion: a bond breaks when its stretch exceeds min(s0_i, s0_j) of the previous
// step; s0 of the next step is the largest s00 - alpha s over each point's intact bonds (the
// bonds that break now included), DBL_MAX for a point with none
void PairPeriPMBRateCompat::bond_pass()
{
  const double *s0 = atom->s0;    // ghosts' are forwarded with the positions (atom_style peri)
  const size_t n = slot_x.size();
  slot_s0.assign(n, 0.0);
  slot_s0_next.assign(n, -DBL_MAX);
  const std::vector<int> &atom_of = table.slot_atom();
  for (int p = 0; p < table.nslot(); p++) slot_s0[p] = s0[atom_of[p]];

  PeriShpb::CompatCriterion crit;
  crit.s0 = slot_s0.data();
  crit.s0_next = slot_s0_next.data();
  crit.s00 = class_s00.data();
  crit.alpha = class_alpha.data();
  run_bond_loop(crit);

  double *s0_out = atom->s0;
  for (int p = 0; p < table.nown(); p++)
    s0_out[atom_of[p]] = (slot_s0_next[p] == -DBL_MAX) ? DBL_MAX : slot_s0_next[p];
}

/* ---------------------------------------------------------------------- */

void PairPeriPMBRateCompat::write_coefficients(RestartRecord &rec) const
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (!setflag[i][j]) continue;
      const std::string pair = fmt::format(" {} {}", i, j);
      rec.add("c" + pair, micro_modulus[i][j]);
      rec.add("horizon" + pair, horizon[i][j]);
      rec.add("s00" + pair, s00[i][j]);
      rec.add("alpha" + pair, alpha[i][j]);
    }
}

void PairPeriPMBRateCompat::read_coefficients(const RestartRecord &rec)
{
  allocate_compat();
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      const std::string pair = fmt::format(" {} {}", i, j);
      setflag[i][j] = rec.find("c" + pair) ? 1 : 0;
      if (!setflag[i][j]) continue;
      micro_modulus[i][j] = rec.number("c" + pair);
      horizon[i][j] = rec.number("horizon" + pair);
      s00[i][j] = rec.number("s00" + pair);
      alpha[i][j] = rec.number("alpha" + pair);
    }
}

void PairPeriPMBRateCompat::read_restart(FILE *fp)
{
  allocate_compat();
  RestartRecord rec;
  int first = 0;
  if (!read_record(fp, rec, first))
    error->all(FLERR, "Pair style peri/pmb/rate/compat: the restart file holds no record of it");
  read_settings_fields(rec);
  read_coefficients(rec);
  remember_family_horizon();
}
