/* ----------------------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   pair_style peri/pmb/rate: bond-based PMB peridynamics whose critical stretch
   follows from a strain-rate-dependent critical energy release rate (Eqs 3.2-3.7,
   3.5, 4.1 of He et al.).
------------------------------------------------------------------------- */

#include "pair_peri_pmb_rate.h"

#include "fix_peri_dg.h"
#include "peri_material.h"
#include "peri_rate_source.h"
#include "peri_restart_record.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "potential_file_reader.h"
#include "tokenizer.h"
#include "update.h"

#include <cfloat>
#include <cmath>
#include <cstring>
#include <stdexcept>

using namespace LAMMPS_NS;
using PeriShpb::BondTable;
using PeriShpb::RestartRecord;

namespace {
// the EMU short-range force acts inside 1.35 lattice spacings at most
constexpr double DEFAULT_CONTACT_FACTOR = 1.35;
}    // namespace

/* ---------------------------------------------------------------------- */

PairPeriPMBRate::PairPeriPMBRate(LAMMPS *_lmp) :
    Pair(_lmp), thickness(0.0), contact_factor(DEFAULT_CONTACT_FACTOR), spacing_user(0.0),
    spacing(0.0), spacing_restart(0.0), contact_symmetric(false), compat_flag(0),
    micro_modulus(nullptr), horizon(nullptr), cut_contact(nullptr), s0_sq_per_gc(nullptr),
    fix_dg(nullptr), table_fix(nullptr), table_version(-1), table_nlocal(-1), nbroken_step(0),
    rates_ready(false), ev_in_loop(false), points_rate(0.0), points_nlocal(-1)
{
  single_enable = 0;
  restartinfo = 1;
  one_coeff = 0;
  // bonds to ghost atoms are evaluated by both owners, so f.r over owned+ghost atoms is not
  // the virial: tally it bond by bond instead
  no_virial_fdotr_compute = 1;
  nextra = 1;
  pvector = new double[nextra];
  pvector[0] = 0.0;
}

/* ---------------------------------------------------------------------- */

PairPeriPMBRate::~PairPeriPMBRate()
{
  delete[] pvector;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(micro_modulus);
    memory->destroy(horizon);
    memory->destroy(cut_contact);
    memory->destroy(s0_sq_per_gc);
  }
}

/* ---------------------------------------------------------------------- */

void PairPeriPMBRate::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(micro_modulus, n, n, "pair:micro_modulus");
  memory->create(horizon, n, n, "pair:horizon");
  memory->create(cut_contact, n, n, "pair:cut_contact");
  memory->create(s0_sq_per_gc, n, n, "pair:s0_sq_per_gc");
  gc_law.assign((size_t) n * n, PeriShpb::GcLaw());
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      setflag[i][j] = 0;
      micro_modulus[i][j] = horizon[i][j] = cut_contact[i][j] = s0_sq_per_gc[i][j] = 0.0;
    }
}

const PeriShpb::GcLaw &PairPeriPMBRate::law(int i, int j) const
{
  return gc_law[i * (atom->ntypes + 1) + j];
}

int PairPeriPMBRate::pairtype(int itype, int jtype) const
{
  return (itype - 1) * atom->ntypes + (jtype - 1);
}

/* ----------------------------------------------------------------------
   pair_style peri/pmb/rate [rate constant R | rate v_name | rate local TAU]
                            [thickness H] [contact F] [spacing S]
------------------------------------------------------------------------- */

void PairPeriPMBRate::settings(int narg, char **arg)
{
  thickness = 0.0;
  contact_factor = DEFAULT_CONTACT_FACTOR;
  spacing_user = 0.0;
  rate_source.reset();

  int iarg = 0;
  if (narg > 0 && strcmp(arg[0], "compat") == 0)
    error->all(FLERR,
               "Pair style peri/pmb/rate compat is now its own style: use 'pair_style "
               "peri/pmb/rate/compat' (no arguments; pair_coeff I J c delta s00 alpha as in "
               "peri/pmb)");
  while (iarg < narg) {
    if (strcmp(arg[iarg], "rate") == 0) {
      std::vector<std::string> words(arg + iarg + 1, arg + narg);
      int used = 0;
      rate_source = PeriRateSource::create(lmp, words, used);
      iarg += 1 + used;
    } else if (strcmp(arg[iarg], "thickness") == 0) {
      if (iarg + 2 > narg)
        utils::missing_cmd_args(FLERR, "pair_style peri/pmb/rate thickness", error);
      thickness = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (thickness <= 0.0) error->all(FLERR, "Pair style peri/pmb/rate: thickness must be > 0");
      iarg += 2;
    } else if (strcmp(arg[iarg], "contact") == 0) {
      if (iarg + 2 > narg)
        utils::missing_cmd_args(FLERR, "pair_style peri/pmb/rate contact", error);
      contact_factor = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (contact_factor < 0.0)
        error->all(FLERR, "Pair style peri/pmb/rate: contact factor must be >= 0 (0 = off)");
      iarg += 2;
    } else if (strcmp(arg[iarg], "spacing") == 0) {
      if (iarg + 2 > narg)
        utils::missing_cmd_args(FLERR, "pair_style peri/pmb/rate spacing", error);
      spacing_user = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (spacing_user <= 0.0) error->all(FLERR, "Pair style peri/pmb/rate: spacing must be > 0");
      iarg += 2;
    } else {
      error->all(FLERR,
                 "Unknown pair_style peri/pmb/rate keyword '{}' (known: rate, thickness, "
                 "contact, spacing)",
                 arg[iarg]);
    }
  }
  if (!rate_source) {
    std::vector<std::string> words = {"constant", "0"};
    int used = 0;
    rate_source = PeriRateSource::create(lmp, words, used);
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I J [material FILE NAME] [youngs E | c C] horizon DELTA [gc LAW COEFFS]
------------------------------------------------------------------------- */

void PairPeriPMBRate::coeff(int narg, char **arg)
{
  if (narg < 2) utils::missing_cmd_args(FLERR, "pair_coeff", error);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  double c_one = 0.0, youngs = 0.0, delta = 0.0;
  PeriShpb::GcLaw law;

  int iarg = 2;
  if (iarg >= narg)
    error->all(FLERR,
               "Pair_coeff peri/pmb/rate needs keywords: [material FILE NAME] "
               "[youngs E | c C] horizon DELTA [gc LAW ...]");
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "material") {
      if (iarg + 3 > narg)
        utils::missing_cmd_args(FLERR, "pair_coeff peri/pmb/rate material FILE NAME", error);
      const std::string file = arg[iarg + 1], name = arg[iarg + 2];
      std::string law_name;
      std::vector<double> numbers;    // youngs, then the law's coefficients
      if (comm->me == 0) {
        PotentialFileReader reader(lmp, file, "peri/pmb/rate material");
        char *line;
        while ((line = reader.next_line())) {
          std::vector<std::string> words = Tokenizer(line).as_vector();
          if (words.empty() || words[0] != name) continue;
          try {
            const PeriShpb::PeriMaterial mat = PeriShpb::parse_material(words);
            law_name = mat.gc_law.name();
            numbers.push_back(mat.youngs);
            for (double v : mat.gc_law.coefficients()) numbers.push_back(v);
          } catch (std::invalid_argument &e) {
            error->one(FLERR, "Material file {}: {}", file, e.what());
          }
          break;
        }
      }
      // every rank holds the material, not only the one that read the file
      int len = (int) law_name.size(), count = (int) numbers.size();
      MPI_Bcast(&len, 1, MPI_INT, 0, world);
      if (len == 0) error->all(FLERR, "Material '{}' not found in file {}", name, file);
      MPI_Bcast(&count, 1, MPI_INT, 0, world);
      law_name.resize(len);
      numbers.resize(count);
      MPI_Bcast(&law_name[0], len, MPI_CHAR, 0, world);
      MPI_Bcast(numbers.data(), count, MPI_DOUBLE, 0, world);
      youngs = numbers[0];
      try {
        law = PeriShpb::GcLaw::create(law_name,
                                      std::vector<double>(numbers.begin() + 1, numbers.end()));
      } catch (std::invalid_argument &e) {
        error->all(FLERR, "Material file {}: {}", file, e.what());
      }
      c_one = 0.0;
      iarg += 3;
    } else if (key == "youngs" || key == "c" || key == "horizon") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_coeff peri/pmb/rate " + key, error);
      const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (value <= 0.0)
        error->all(FLERR, "Pair_coeff peri/pmb/rate: {} must be > 0, got {}", key, value);
      if (key == "youngs") youngs = value, c_one = 0.0;
      if (key == "c") c_one = value, youngs = 0.0;
      if (key == "horizon") delta = value;
      iarg += 2;
    } else if (key == "gc") {
      if (iarg + 2 > narg)
        utils::missing_cmd_args(FLERR, "pair_coeff peri/pmb/rate gc LAW ...", error);
      const int nwords = PeriShpb::GcLaw::nwords(arg[iarg + 1]);
      const int last = (nwords < 0) ? iarg + 2 : MIN(narg, iarg + 1 + nwords);
      std::vector<std::string> words(arg + iarg + 1, arg + last);
      try {
        law = PeriShpb::GcLaw::parse(words);
      } catch (std::invalid_argument &e) {
        error->all(FLERR, "Pair_coeff peri/pmb/rate: {}", e.what());
      }
      iarg = last;
    } else {
      error->all(FLERR,
                 "Unknown pair_coeff peri/pmb/rate keyword '{}' (known: material, youngs, c, "
                 "horizon, gc)",
                 key);
    }
  }
  if (delta <= 0.0) error->all(FLERR, "Pair_coeff peri/pmb/rate needs 'horizon DELTA' (> 0)");
  if (youngs <= 0.0 && c_one <= 0.0)
    error->all(FLERR, "Pair_coeff peri/pmb/rate needs 'youngs E', 'c C' or a material file");
  if (!law.defined())
    error->all(FLERR, "Pair_coeff peri/pmb/rate needs a G_c law ('gc ...' or a material file)");
  if (youngs > 0.0) {
    if (domain->dimension == 3)
      c_one = PeriShpb::micro_modulus_3d(youngs, delta);
    else {
      if (thickness <= 0.0)
        error->all(FLERR,
                   "Pair style peri/pmb/rate in 2d needs 'thickness H' in pair_style (and "
                   "volumes set as area*H)");
      c_one = PeriShpb::micro_modulus_2d(youngs, delta, thickness);
    }
  }

  if (!std::isfinite(c_one))
    error->all(FLERR,
               "Pair_coeff peri/pmb/rate: the micro-modulus c = {} is not a finite number (from "
               "youngs or c, and the horizon); check their units",
               c_one);

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      micro_modulus[i][j] = c_one;
      horizon[i][j] = delta;
      gc_law[i * (atom->ntypes + 1) + j] = law;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect type range for pair_coeff peri/pmb/rate");
}

/* ----------------------------------------------------------------------
   set-up shared with peri/pmb/rate/compat
------------------------------------------------------------------------- */

void PairPeriPMBRate::init_common(const char *quadrature)
{
  const std::string style = force->pair_style;
  if (!atom->peri_flag)
    error->all(FLERR, "Pair style {} requires atom_style peri (per-atom volume and density)",
               style);
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR, "Pair style {} requires an atom map: add 'atom_modify map array'", style);

  // a zero or negative volume or density would make forces or accelerations meaningless
  int bad = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->vfrac[i] <= 0.0 || atom->rmass[i] <= 0.0) bad = 1;
  int anybad;
  MPI_Allreduce(&bad, &anybad, 1, MPI_INT, MPI_MAX, world);
  if (anybad)
    error->all(FLERR,
               "Pair style {}: some particles have no volume or density; use "
               "'set group all volume V' and 'set group all density RHO'",
               style);

  // atom_style peri gives every particle a volume of 1 until 'set volume' says otherwise; a
  // particle bigger than the horizon means the volumes were never set for this length unit
  double vsum = 0.0, vall = 0.0;
  for (int i = 0; i < atom->nlocal; i++) vsum += atom->vfrac[i];
  MPI_Allreduce(&vsum, &vall, 1, MPI_DOUBLE, MPI_SUM, world);
  const double vmean = atom->natoms ? vall / atom->natoms : 0.0;
  double delta_min = DBL_MAX, delta_max = 0.0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (setflag[i][j]) {
        delta_min = MIN(delta_min, horizon[i][j]);
        delta_max = MAX(delta_max, horizon[i][j]);
      }
  const double size_from_volume =
      (domain->dimension == 3) ? cbrt(vmean) : sqrt(vmean / (thickness > 0.0 ? thickness : 1.0));
  if (size_from_volume > delta_min)
    error->all(FLERR,
               "Pair style {}: particle volumes (mean {:.4g}, size {:.4g}) are larger than the "
               "horizon {:.4g}; set them with 'set group all volume V'",
               style, vmean, size_from_volume, delta_min);
  if (spacing <= 0.0) spacing = size_from_volume;

  // the bond family lives in fix peri/dg: use the user's, or make one
  auto fixes = modify->get_fix_by_style("^peri/dg$");
  if (fixes.size() > 1) error->all(FLERR, "Only one fix peri/dg may be defined");
  if (fixes.empty()) {
    fix_dg = dynamic_cast<FixPeriDG *>(
        modify->add_fix(std::string("PERI_DG all peri/dg quadrature ") + quadrature));
  } else {
    fix_dg = dynamic_cast<FixPeriDG *>(fixes.front());
    fix_dg->resolve_quadrature(quadrature);
  }
  if (fix_dg->igroup != 0) error->all(FLERR, "Fix peri/dg must be defined for group all");
  check_family_unchanged();

  // LAMMPS's compute damage/atom reads a PERI_NEIGH fix, which LAMMPS's peri styles create:
  // add one that mirrors fix peri/dg's family (fix_peri_neigh_dg.h), only when it is needed
  if (!modify->get_compute_by_style("^damage/atom$").empty() &&
      modify->get_fix_by_style("PERI_NEIGH").empty())
    modify->add_fix("PERI_NEIGH_DG all PERI_NEIGH/DG");

  neighbor->add_request(this);

  // the contact list is short, but bond partners up to the horizon must exist as ghosts
  comm->cutghostuser = MAX(comm->cutghostuser, delta_max + neighbor->skin);
  // coefficients may have changed since the table was built (its layout has not)
  if (table_fix == fix_dg && !table.classes().empty()) set_class_coefficients();
}

/* ----------------------------------------------------------------------
   The bond family is built once, from the positions and horizons of the first run, and
   every later run continues it. Two changes would silently start another body: a new fix
   peri/dg after the first run (its family would come from the deformed positions, every
   broken bond healed), and a new horizon (c follows the horizon, the family keeps the old
   one). Both are refused.
------------------------------------------------------------------------- */

void PairPeriPMBRate::check_family_unchanged()
{
  const int n = atom->ntypes + 1;
  if (!fix_dg->family_built()) {
    if (!restart_family_fix.empty())
      error->all(FLERR,
                 "Pair style {}: the restart file holds the bond family of fix {}, but no fix "
                 "peri/dg of that ID restored it; a new family would be built from the "
                 "deformed positions with every broken bond healed. Define 'fix {} all "
                 "peri/dg ...' (as before the restart) after read_restart",
                 force->pair_style, restart_family_fix, restart_family_fix);
    if (family_seen)
      error->all(FLERR,
                 "Pair style {}: the bond family of the earlier runs is gone (fix peri/dg was "
                 "deleted with unfix); a new one would be built from the deformed positions "
                 "with every broken bond healed. Keep fix {} for the whole simulation, or "
                 "start again from a data file",
                 force->pair_style, fix_dg->id);
    remember_family_horizon();
  } else if ((int) family_horizon.size() == n * n) {
    for (int i = 1; i < n; i++)
      for (int j = i; j < n; j++)
        if (setflag[i][j] && family_horizon[i * n + j] > 0.0 &&
            horizon[i][j] != family_horizon[i * n + j])
          error->all(FLERR,
                     "Pair style {}: the horizon of types {} {} is now {:.8g}, but the bond "
                     "family was built with {:.8g}; the family cannot follow a new horizon. "
                     "Keep the horizon of the first run, or start again from a data file",
                     force->pair_style, i, j, horizon[i][j], family_horizon[i * n + j]);
  }
  family_seen = true;
  restart_family_fix.clear();
}

/* ---------------------------------------------------------------------- */

void PairPeriPMBRate::init_style()
{
  if (domain->dimension == 2 && thickness <= 0.0)
    error->all(FLERR, "Pair style peri/pmb/rate in 2d needs 'thickness H' in pair_style");
  spacing = spacing_user;    // 0: init_common takes it from the volumes
  init_common("none");
  rate_source->init();
  comm_forward = rate_source->local() ? 3 : 0;
  rates_ready = false;
  points_rate = std::nan("");    // the laws may have changed: set every point again
}

/* ---------------------------------------------------------------------- */

double PairPeriPMBRate::init_one(int i, int j)
{
  if (setflag[i][j] == 0)
    error->all(FLERR, "Pair_coeff peri/pmb/rate is not set for atom types {} {}", i, j);

  micro_modulus[j][i] = micro_modulus[i][j];
  horizon[j][i] = horizon[i][j];
  gc_law[j * (atom->ntypes + 1) + i] = law(i, j);
  s0_sq_per_gc[i][j] = s0_sq_per_gc[j][i] = PeriShpb::critical_stretch_sq_per_gc(
      domain->dimension, micro_modulus[i][j], horizon[i][j], thickness);
  cut_contact[i][j] = cut_contact[j][i] = contact_factor * spacing;

  if (comm->me == 0) {
    const double rate = rate_source->initial_rate();
    const double gc = law(i, j)(rate);
    utils::logmesg(lmp,
                   "peri/pmb/rate types {} {}: c = {:.8g} delta = {:.8g} {} -> at rate {:.8g}: "
                   "G_c = {:.8g} s0 = {:.8g}; contact distance <= {:.8g}\n",
                   i, j, micro_modulus[i][j], horizon[i][j], law(i, j).describe(), rate, gc,
                   sqrt(s0_sq_per_gc[i][j] * gc), cut_contact[i][j]);
  }
  return cut_contact[i][j];
}

/* ----------------------------------------------------------------------
   the bond table: rebuilt after a neighbor list build unless the local atoms are the same
   ones in the same order (then only the positions moved, and the table still holds)
------------------------------------------------------------------------- */

void PairPeriPMBRate::update_table()
{
  const int nall = atom->nlocal + atom->nghost;
  bool rebuild = table_fix != fix_dg || table_version != fix_dg->family_version() ||
      table_nlocal != atom->nlocal || (int) table_tags.size() != nall;
  if (!rebuild && neighbor->ago == 0) {
    // a periodic ghost could be another image of the same atom: always rebuild then
    if (domain->xperiodic || domain->yperiodic || domain->zperiodic) rebuild = true;
    const tagint *tag = atom->tag;
    for (int i = 0; i < nall && !rebuild; i++)
      if (tag[i] != table_tags[i]) rebuild = true;
  }
  if (rebuild) build_table();
}

void PairPeriPMBRate::build_table()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const tagint *tag = atom->tag;
  const int *type = atom->type;
  const double *vfrac = atom->vfrac;
  const FixPeriDG::FamilyView fam = fix_dg->family();

  // the intact bonds of the family, partners resolved to local indices
  if (fix_dg->max_partners() > 0xFFFF)
    error->all(FLERR, "Pair style {} supports at most 65535 partners per particle",
               force->pair_style);
  fix_dg->check_atom_ids();
  size_t total = 0;
  for (int i = 0; i < nlocal; i++) total += fam.npartner[i];
  std::vector<int> start(nlocal + 1), partner(total);
  std::vector<std::uint16_t> slot(total);
  bool any_factor = false;
  size_t n = 0;
  for (int i = 0; i < nlocal; i++) {
    start[i] = (int) n;
    const tagint *ptag = fam.partner[i];
    for (int jj = 0; jj < fam.npartner[i]; jj++) {
      if (ptag[jj] == 0) continue;
      int j = fix_dg->local_partner(ptag[jj]);
      if (j < 0) {
        // partner no longer within the ghost cutoff without having broken: break it now
        fix_dg->break_bond(i, jj, vfrac[i]);
        continue;
      }
      partner[n] = domain->closest_image(i, j);
      slot[n] = (std::uint16_t) jj;
      if (fam.modulus_factor[i][jj] != 1.0) any_factor = true;
      n++;
    }
  }
  start[nlocal] = (int) n;

  PeriShpb::BondTableInput in;
  in.nown = nlocal;
  in.nall = nall;
  in.x = atom->x[0];
  in.spacing = spacing;
  in.start = start.data();
  in.partner = partner.data();
  in.slot = slot.data();
  in.r0 = fam.r0;
  in.weight = fam.weight;
  in.factor = any_factor ? fam.modulus_factor : nullptr;
  in.type = type;
  in.ntypes = atom->ntypes;
  try {
    table.build(in);
  } catch (std::invalid_argument &e) {
    error->one(FLERR, "Pair style {}: {}", force->pair_style, e.what());
  }

  const size_t nslot = (size_t) table.nslot() + BondTable::WIDTH;
  for (auto *v : {&slot_x, &slot_y, &slot_z, &slot_vol, &slot_fx, &slot_fy, &slot_fz})
    v->assign(nslot, 0.0);
  const std::vector<int> &atom_of = table.slot_atom();
  for (int p = 0; p < table.nslot(); p++) slot_vol[p] = vfrac[atom_of[p]];
  set_class_coefficients();

  table_tags.assign(tag, tag + nall);
  table_nlocal = nlocal;
  table_version = fix_dg->family_version();
  table_fix = fix_dg;

  // the layout of the table, once per run (summed over the ranks)
  if (update->setupflag) {
    double mine[4] = {(double) table.nbonds(), table.bytes(), (double) table.columns().size(),
                      table.contiguous_share() * table.columns().size()};
    double all[4];
    MPI_Allreduce(mine, all, 4, MPI_DOUBLE, MPI_SUM, world);
    if (comm->me == 0 && all[0] > 0)
      utils::logmesg(lmp,
                     "{}: bond table of {:.0f} bonds ({}): {:.1f} bytes per bond, lanes "
                     "{:.0f}% full, {:.0f}% of columns with consecutive partners\n",
                     force->pair_style, all[0], PeriShpb::simd::name(), all[1] / all[0],
                     100.0 * all[0] / (all[2] * BondTable::WIDTH), 100.0 * all[3] / all[2]);
  }
}

// c w of each weight class
void PairPeriPMBRate::set_class_coefficients()
{
  const int ntypes = atom->ntypes;
  const auto &classes = table.classes();
  class_cw.resize(classes.size());
  class_s0.resize(classes.size());
  class_half_k.resize(classes.size());
  for (size_t k = 0; k < classes.size(); k++) {
    const int it = classes[k].pairtype / ntypes + 1, jt = classes[k].pairtype % ntypes + 1;
    class_cw[k] = micro_modulus[it][jt] * classes[k].weight;
    class_half_k[k] = 0.5 * s0_sq_per_gc[it][jt];
  }
}

void PairPeriPMBRate::fill_slots()
{
  const auto *x = (const double(*)[3]) atom->x[0];
  const std::vector<int> &atom_of = table.slot_atom();
  const int n = table.nslot();
  for (int p = 0; p < n; p++) {
    const int i = atom_of[p];
    slot_x[p] = x[i][0];
    slot_y[p] = x[i][1];
    slot_z[p] = x[i][2];
  }
  std::fill(slot_fx.begin(), slot_fx.end(), 0.0);
  std::fill(slot_fy.begin(), slot_fy.end(), 0.0);
  std::fill(slot_fz.begin(), slot_fz.end(), 0.0);
}

void PairPeriPMBRate::add_bond_forces()
{
  auto *f = (double(*)[3]) atom->f[0];
  const std::vector<int> &atom_of = table.slot_atom();
  for (int p = 0; p < table.nown(); p++) {
    const int i = atom_of[p];
    f[i][0] += slot_fx[p];
    f[i][1] += slot_fy[p];
    f[i][2] += slot_fz[p];
  }
}

/* ---------------------------------------------------------------------- */

void PairPeriPMBRate::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  nbroken_step = 0;

  if (evflag) {
    if (contact_symmetric)
      compute_contact<1, 1>();
    else
      compute_contact<1, 0>();
  } else {
    if (contact_symmetric)
      compute_contact<0, 1>();
    else
      compute_contact<0, 0>();
  }

  if (fix_dg->family_built()) {
    // the set-up of a run that continues the last one: the same positions at the same step
    // again; its forces are those of that step, bonds that broke there included
    recompute = continue_runs && update->setupflag && fix_dg->broken_step() == update->ntimestep &&
        fix_dg->same_positions();
    fix_dg->start_broken_forces(update->ntimestep, recompute);
    update_table();
    fill_slots();
    broken.clear();
    ev_in_loop = evflag && !eflag_atom && !vflag_atom;
    loop_ev = PeriShpb::BondEnergy();
    bond_pass();
    if (ev_in_loop) {
      if (eflag_global) eng_vdwl += loop_ev.energy;
      if (vflag_global)
        for (int k = 0; k < 6; k++) virial[k] += loop_ev.virial[k];
    } else if (evflag) {
      bond_energies();
    }
    break_bonds();
    add_bond_forces();
    if (recompute) add_broken_forces();
    if (update->setupflag) check_time_step();
  }
  check_finite_forces();
  pvector[0] = (double) nbroken_step;
}

/* ----------------------------------------------------------------------
   At every run's set-up: the stable time step of the bonds (Silling & Askari 2005), logged,
   and a warning when the run's time step exceeds it (the run would blow up: every bond
   breaks within tens of steps and the box grows without bound)
------------------------------------------------------------------------- */

void PairPeriPMBRate::check_time_step()
{
  std::vector<double> sum(table.nown());
  PeriShpb::bond_stiffness_sums(table, slot_vol.data(), class_cw.data(), sum.data());
  const double *density = atom->rmass;
  const std::vector<int> &atom_of = table.slot_atom();
  double mine = HUGE_VAL;
  for (int p = 0; p < table.nown(); p++)
    mine = MIN(mine, PeriShpb::pmb_stable_time_step(density[atom_of[p]], sum[p]));
  MPI_Allreduce(&mine, &stable_dt, 1, MPI_DOUBLE, MPI_MIN, world);
  if (comm->me != 0 || !std::isfinite(stable_dt)) return;
  const double ratio = update->dt / stable_dt;
  utils::logmesg(lmp,
                 "{}: stable time step of the bonds {:.6g} (Silling-Askari); timestep {:.6g} "
                 "is {:.3g} of it\n",
                 force->pair_style, stable_dt, update->dt, ratio);
  if (ratio > 1.0)
    error->warning(FLERR,
                   "Pair style {}: timestep {:.6g} exceeds the stable time step of the bonds "
                   "{:.6g} ({:.3g} times): the run will blow up; use a timestep of at most "
                   "{:.6g} (0.2-0.5 of the limit is usual)",
                   force->pair_style, update->dt, stable_dt, ratio, stable_dt);
}

// a non-finite force (an unstable or corrupted run) stops the run instead of being integrated
void PairPeriPMBRate::check_finite_forces()
{
  const double *const *f = atom->f;
  double sum = 0.0;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) sum += f[i][0] + f[i][1] + f[i][2];
  if (std::isfinite(sum)) return;
  int bad = 0;
  while (bad < nlocal && std::isfinite(f[bad][0] + f[bad][1] + f[bad][2])) bad++;
  const std::string limit = std::isfinite(stable_dt)
      ? fmt::format("{:.6g} (the stable time step of the bonds {:.6g})", update->dt, stable_dt)
      : fmt::format("{:.6g}", update->dt);
  error->one(FLERR,
             "Pair style {}: the force on atom {} is not finite at step {}; check the timestep "
             "{}, the positions and the velocities",
             force->pair_style, bad < nlocal ? atom->tag[bad] : 0, update->ntimestep, limit);
}

/* ----------------------------------------------------------------------
   the bond pass of the rate modes: forces, and the bonds whose stretch exceeds the critical
   stretch of G_c at the global rate, or at the local rates of their two ends
------------------------------------------------------------------------- */

void PairPeriPMBRate::bond_pass()
{
  if (!rate_source->local()) {
    update_global_criterion();
    PeriShpb::GlobalCriterion crit;
    crit.s0 = class_s0.data();
    run_bond_loop(crit);
    return;
  }

  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  if (!rates_ready) {
    // G_c of the stored rates (0 at the start, restored ones after read_restart)
    for (int i = 0; i < nlocal; i++)
      fix_dg->set_point(i, fix_dg->point_rate()[i], law(type[i], type[i])(fix_dg->point_rate()[i]));
    rates_ready = true;
  }
  // ghost velocities (stretch rates) and ghost G_c (bond criterion) of this step
  comm->forward_comm(this);
  fix_dg->forward_point_gc();
  const auto *v = (const double(*)[3]) atom->v[0];
  const double *gc = fix_dg->point_gc();
  const size_t n = slot_x.size();
  for (auto *a : {&slot_vx, &slot_vy, &slot_vz, &slot_gc, &slot_rate}) a->assign(n, 0.0);
  const std::vector<int> &atom_of = table.slot_atom();
  for (int p = 0; p < table.nslot(); p++) {
    const int i = atom_of[p];
    slot_vx[p] = v[i][0];
    slot_vy[p] = v[i][1];
    slot_vz[p] = v[i][2];
    slot_gc[p] = gc[i];
  }
  PeriShpb::LocalRateCriterion crit;
  crit.vx = slot_vx.data();
  crit.vy = slot_vy.data();
  crit.vz = slot_vz.data();
  crit.gc = slot_gc.data();
  crit.rate = slot_rate.data();    // 0 to start: a point's rate is >= 0
  crit.half_k = class_half_k.data();
  run_bond_loop(crit);
  if (!recompute) update_local_rates();
}

// critical stretch of the global-rate modes, re-evaluated every step
void PairPeriPMBRate::update_global_criterion()
{
  const double rate = rate_source->rate();
  // a rate that is NaN or infinite would give a G_c that no stretch exceeds
  if (!std::isfinite(rate))
    error->all(FLERR,
               "Pair style {}: {} is {} at step {}; the rate must be a finite number "
               "(in 1/s)",
               force->pair_style, rate_source->describe(), rate, update->ntimestep);
  const int ntypes = atom->ntypes;
  const auto &classes = table.classes();
  for (size_t k = 0; k < classes.size(); k++) {
    const int it = classes[k].pairtype / ntypes + 1, jt = classes[k].pairtype % ntypes + 1;
    const double gc = law(it, jt)(rate);
    if (!(gc > 0.0) || !std::isfinite(gc))
      error->all(FLERR,
                 "Pair style {}: G_c of types {} {} is {} at the rate {} ({}, step {}); the "
                 "law must give a positive, finite G_c at every rate the run reaches",
                 force->pair_style, it, jt, gc, rate, law(it, jt).describe(), update->ntimestep);
    class_s0[k] = sqrt(s0_sq_per_gc[it][jt] * gc);
  }
  // G_c of each particle: the law of its type at this rate, evaluated once per type; set only
  // when the rate changed (particles that change ranks carry theirs along)
  if (rate == points_rate && atom->nlocal == points_nlocal) return;
  std::vector<double> gc_of_type(ntypes + 1);
  for (int t = 1; t <= ntypes; t++) gc_of_type[t] = law(t, t)(rate);
  const int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++) fix_dg->set_point(i, rate, gc_of_type[type[i]]);
  points_rate = rate;
  points_nlocal = atom->nlocal;
}

// local rate mode: smoothed maximum bond stretch rate -> G_c per point
void PairPeriPMBRate::update_local_rates()
{
  const int *type = atom->type;
  const double dt = update->dt, tau = rate_source->smoothing_time();
  const double *previous = fix_dg->point_rate();
  const std::vector<int> &atom_of = table.slot_atom();
  for (int p = 0; p < table.nown(); p++) {
    const int i = atom_of[p];
    const double rate = PeriShpb::smooth_rate(previous[i], slot_rate[p], dt, tau);
    fix_dg->set_point(i, rate, law(type[i], type[i])(rate));
  }
}

/* ----------------------------------------------------------------------
   energies and virials of the bonds (on the steps that tally them), before the bonds
   this step broke leave the table: as in peri/pmb, a bond's last step still counts
------------------------------------------------------------------------- */

void PairPeriPMBRate::bond_energies()
{
  PeriShpb::BondSlots s{slot_x.data(),  slot_y.data(),  slot_z.data(), slot_vol.data(),
                        slot_fx.data(), slot_fy.data(), slot_fz.data()};
  const std::vector<int> &atom_of = table.slot_atom();
  const int nown = table.nown();
  PeriShpb::bond_energy_loop(
      table, s, class_cw.data(),
      [&](int pi, int pj, double ei, double ej, double fpair, const double *del) {
        ev_tally_full(atom_of[pi], ei, 0.0, fpair, del[0], del[1], del[2]);
        if (pj < nown) ev_tally_full(atom_of[pj], ej, 0.0, fpair, del[0], del[1], del[2]);
      });
}

/* ----------------------------------------------------------------------
   the second pass: the bonds that broke leave the table (their lane's mask bit) and the
   family of both their ends (fix peri/dg's damage); a bond to a ghost is broken at its
   owned end here and at the other by the rank that owns the ghost, which sees the same break
------------------------------------------------------------------------- */

void PairPeriPMBRate::break_bonds()
{
  // a recomputed step breaks nothing: its breaks were made, and its criterion evaluated,
  // the first time (the uninterrupted run evaluates it next at the next step)
  if (recompute) broken.clear();
  if (broken.empty()) return;
  if (continue_runs) keep_broken_forces();
  const tagint *tag = atom->tag;
  const double *vfrac = atom->vfrac;
  const std::vector<int> &atom_of = table.slot_atom();
  const int nown = table.nown();
  auto &cols = table.columns();
  for (const PeriShpb::BrokenLanes &b : broken) {
    for (int l = 0; l < BondTable::WIDTH; l++) {
      if (!(b.lanes & (1u << l))) continue;
      const int i = atom_of[b.first + l];
      const int pj = table.partner(b.column, l);
      const int j = atom_of[pj];
      const int islot = fix_dg->find_slot(i, tag[j]);
      if (islot >= 0) fix_dg->break_bond(i, islot, vfrac[j]);
      if (pj < nown) {
        const int jslot = fix_dg->find_slot(j, tag[i]);
        if (jslot >= 0) fix_dg->break_bond(j, jslot, vfrac[i]);
        nbroken_step++;
      } else if (tag[i] < tag[j]) {
        nbroken_step++;    // the other owner sees the same break; count it once
      }
    }
    cols[b.column].mask &= (std::uint16_t) ~b.lanes;
  }
}

/* ----------------------------------------------------------------------
   the forces and energies that the bonds breaking now contributed to this step (the bond
   loop's formulas, at each owned end), kept by fix peri/dg for a set-up at this step
------------------------------------------------------------------------- */

void PairPeriPMBRate::keep_broken_forces()
{
  constexpr int W = BondTable::WIDTH;
  const std::vector<int> &atom_of = table.slot_atom();
  const auto &cols = table.columns();
  const double *factor = table.corrected() ? table.factor().data() : nullptr;
  const int nown = table.nown();
  for (const PeriShpb::BrokenLanes &b : broken)
    for (int l = 0; l < W; l++) {
      if (!(b.lanes & (1u << l))) continue;
      const int pi = b.first + l, pj = table.partner(b.column, l);
      const double dx = slot_x[pi] - slot_x[pj], dy = slot_y[pi] - slot_y[pj],
                   dz = slot_z[pi] - slot_z[pj];
      const double r = sqrt(PeriShpb::squared_length(dx, dy, dz));
      const double r0 = table.r0(b.column, l);
      const double modulus =
          class_cw[cols[b.column].cls] * (factor ? factor[(size_t) b.column * W + l] : 1.0);
      const double s_over_r = 1.0 / r0 - 1.0 / r;
      const double g = modulus * s_over_r;
      const double w = PeriShpb::pmb_bond_energy(modulus, s_over_r * r, r0);
      const double gi = g * slot_vol[pj], gj = g * slot_vol[pi];
      fix_dg->add_broken_force(atom_of[pi], -gi * dx, -gi * dy, -gi * dz, 0.5 * w * slot_vol[pj]);
      if (pj < nown)
        fix_dg->add_broken_force(atom_of[pj], gj * dx, gj * dy, gj * dz, 0.5 * w * slot_vol[pi]);
    }
}

// a recomputed step: the forces and energies of the bonds that broke at it the first time
void PairPeriPMBRate::add_broken_forces()
{
  const double *const *kept = fix_dg->broken_force();
  double **f = atom->f;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    f[i][0] += kept[i][0];
    f[i][1] += kept[i][1];
    f[i][2] += kept[i][2];
    if (eflag_global) eng_vdwl += kept[i][3];
    if (eflag_atom) eatom[i] += kept[i][3];
  }
}

/* ----------------------------------------------------------------------
   short-range contact: repulsion between any two particles closer than
   d = min(0.9 |x0_i - x0_j|, factor * spacing), bonded or not; SYMMETRIC: j is pushed with
   i's force density (peri/pmb), else with its own
------------------------------------------------------------------------- */

template <int EVFLAG, int SYMMETRIC> void PairPeriPMBRate::compute_contact()
{
  if (contact_factor <= 0.0) return;
  const auto *__restrict x = (const double(*)[3]) atom->x[0];
  const auto *__restrict x0 = (const double(*)[3]) atom->x0[0];
  auto *__restrict f = (double(*)[3]) atom->f[0];
  const double *__restrict vfrac = atom->vfrac;
  const int *__restrict type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;
  const double lc = spacing;
  const double factor = contact_factor;
  const double d_max = factor * lc;
  // a pair farther apart than d_max never touches; the margin keeps the test exact
  const double skip_sq = d_max * d_max * (1.0 + 1e-12);

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xtmp = x[i][0], ytmp = x[i][1], ztmp = x[i][2];
    const int itype = type[i];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xtmp - x[j][0], dely = ytmp - x[j][1], delz = ztmp - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= skip_sq) continue;

      double delx0 = x0[i][0] - x0[j][0], dely0 = x0[i][1] - x0[j][1], delz0 = x0[i][2] - x0[j][2];
      if (periodic) domain->minimum_image(delx0, dely0, delz0);
      const double rsq0 = delx0 * delx0 + dely0 * dely0 + delz0 * delz0;
      // d <= 0.9 r0: a pair at least 0.9 r0 apart (with a margin for round-off) is not in
      // contact, which spares the square roots of nearly every pair
      if (rsq >= 0.81 * rsq0 * (1.0 + 1e-12)) continue;
      const int jtype = type[j];
      const double r = sqrt(rsq);
      const double d_ij = PeriShpb::contact_distance(sqrt(rsq0), factor, lc);
      if (r >= d_ij) continue;

      const double dr = r - d_ij;
      const double kspring = micro_modulus[itype][jtype];
      const double delta = horizon[itype][jtype];
      // force density on i per partner volume, negative: repulsive
      const double rk = PeriShpb::contact_force(kspring, delta, r, d_ij) * vfrac[j];
      const double fpair = (r > 0.0) ? -(rk / r) : 0.0;
      const double fpair_j = SYMMETRIC
          ? fpair
          : ((r > 0.0) ? -(PeriShpb::contact_force(kspring, delta, r, d_ij) * vfrac[i] / r) : 0.0);
      f[i][0] += delx * fpair;
      f[i][1] += dely * fpair;
      f[i][2] += delz * fpair;
      if (newton_pair || j < nlocal) {
        f[j][0] -= delx * fpair_j;
        f[j][1] -= dely * fpair_j;
        f[j][2] -= delz * fpair_j;
      }
      if (EVFLAG) {
        const double evdwl = eflag_either ? 0.5 * rk * dr : 0.0;
        ev_tally(i, j, nlocal, newton_pair, evdwl, 0.0, fpair * vfrac[i], delx, dely, delz);
      }
    }
  }
}

/* ---------------------------------------------------------------------- */

int PairPeriPMBRate::pack_forward_comm(int n, int *list_, double *buf, int /*pbc_flag*/,
                                       int * /*pbc*/)
{
  double **v = atom->v;
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = list_[k];
    buf[m++] = v[j][0];
    buf[m++] = v[j][1];
    buf[m++] = v[j][2];
  }
  return m;
}

void PairPeriPMBRate::unpack_forward_comm(int n, int first, double *buf)
{
  double **v = atom->v;
  int m = 0;
  for (int i = first; i < first + n; i++) {
    v[i][0] = buf[m++];
    v[i][1] = buf[m++];
    v[i][2] = buf[m++];
  }
}

/* ---------------------------------------------------------------------- */

void *PairPeriPMBRate::extract(const char *name, int &dim)
{
  dim = 2;
  if (strcmp(name, "horizon") == 0) return (void *) horizon;
  if (strcmp(name, "micro_modulus") == 0) return (void *) micro_modulus;
  dim = 0;
  if (strcmp(name, "compat") == 0) return (void *) &compat_flag;
  if (strcmp(name, "thickness") == 0) return (void *) &thickness;
  if (strcmp(name, "spacing") == 0) return (void *) &spacing;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double PairPeriPMBRate::memory_usage()
{
  double bytes = table.bytes();
  bytes += 12.0 * slot_x.capacity() * sizeof(double);
  bytes += table_tags.capacity() * sizeof(tagint);
  return bytes;
}

/* ----------------------------------------------------------------------
   restart: one record of named fields (peri_restart_record.h), settings then the
   coefficients of every type pair; a positional record of an older PERI-SHPB is read too
------------------------------------------------------------------------- */

void PairPeriPMBRate::write_settings_fields(RestartRecord &rec) const
{
  rec.add("style", std::vector<double>{}, {force->pair_style});
  rec.add("thickness", thickness);
  rec.add("contact", contact_factor);
  rec.add("spacing_user", spacing_user);
  rec.add("spacing", spacing);
  if (rate_source)
    rec.add("rate", std::vector<double>{}, [&] {
      std::vector<std::string> w = {rate_source->name()};
      for (const auto &a : rate_source->arguments()) w.push_back(a);
      return w;
    }());
  // the fix that holds the bond family, if it has one: the run after read_restart needs it
  if (fix_dg && family_seen && fix_dg->family_built())
    rec.add("family_fix", std::vector<double>{}, {fix_dg->id});
}

void PairPeriPMBRate::read_settings_fields(const RestartRecord &rec)
{
  thickness = rec.number("thickness");
  contact_factor = rec.number("contact");
  spacing_user = rec.number("spacing_user");
  spacing_restart = rec.number("spacing");
  if (const RestartRecord::Field *f = rec.find("family_fix"))
    if (!f->words.empty()) restart_family_fix = f->words[0];
  if (const RestartRecord::Field *f = rec.find("rate")) {
    if (f->words.empty())
      error->all(FLERR, "Pair style {}: empty rate record in the restart file", force->pair_style);
    rate_source = PeriRateSource::restore(
        lmp, f->words[0], std::vector<std::string>(f->words.begin() + 1, f->words.end()));
  }
}

void PairPeriPMBRate::write_coefficients(RestartRecord &rec) const
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (!setflag[i][j]) continue;
      const std::string pair = fmt::format(" {} {}", i, j);
      rec.add("c" + pair, micro_modulus[i][j]);
      rec.add("horizon" + pair, horizon[i][j]);
      rec.add("gc" + pair, law(i, j).coefficients(), {law(i, j).name()});
    }
}

void PairPeriPMBRate::read_coefficients(const RestartRecord &rec)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      const std::string pair = fmt::format(" {} {}", i, j);
      setflag[i][j] = rec.find("c" + pair) ? 1 : 0;
      if (!setflag[i][j]) continue;
      micro_modulus[i][j] = rec.number("c" + pair);
      horizon[i][j] = rec.number("horizon" + pair);
      const RestartRecord::Field &g = rec.get("gc" + pair);
      try {
        gc_law[i * (atom->ntypes + 1) + j] =
            PeriShpb::GcLaw::create(g.words.empty() ? "" : g.words[0], g.numbers);
      } catch (std::invalid_argument &e) {
        error->all(FLERR, "Pair style {}: the restart file's G_c law of types {} {}: {}",
                   force->pair_style, i, j, e.what());
      }
    }
}

void PairPeriPMBRate::write_record(FILE *fp, const RestartRecord &rec) const
{
  if (comm->me != 0) return;
  const std::string bytes = rec.serialise();
  fwrite(bytes.data(), 1, bytes.size(), fp);
}

bool PairPeriPMBRate::read_record(FILE *fp, RestartRecord &rec, int &first)
{
  std::string bytes;
  long long length = 0;
  if (comm->me == 0) {
    utils::sfread(FLERR, &first, sizeof(int), 1, fp, nullptr, error);
    if (first == RestartRecord::MAGIC) {
      std::int64_t n;
      utils::sfread(FLERR, &n, sizeof(n), 1, fp, nullptr, error);
      length = n;
    }
  }
  MPI_Bcast(&first, 1, MPI_INT, 0, world);
  if (first != RestartRecord::MAGIC) return false;
  MPI_Bcast(&length, 1, MPI_LONG_LONG, 0, world);
  const size_t head = sizeof(std::int32_t) + sizeof(std::int64_t);
  if (length < (long long) head)
    error->all(FLERR, "Pair style {}: corrupt restart record", force->pair_style);
  bytes.resize(length);
  if (comm->me == 0) {
    const std::int32_t magic = RestartRecord::MAGIC;
    const std::int64_t n = length;
    memcpy(&bytes[0], &magic, sizeof(magic));
    memcpy(&bytes[sizeof(magic)], &n, sizeof(n));
    utils::sfread(FLERR, &bytes[head], 1, length - head, fp, nullptr, error);
  }
  MPI_Bcast(&bytes[0], (int) length, MPI_CHAR, 0, world);
  try {
    rec = RestartRecord::parse(bytes.data(), bytes.size());
  } catch (std::invalid_argument &e) {
    error->all(FLERR, "Pair style {}: restart file: {}", force->pair_style, e.what());
  }
  return true;
}

void PairPeriPMBRate::write_restart(FILE *fp)
{
  RestartRecord rec;
  write_settings_fields(rec);
  write_coefficients(rec);
  write_record(fp, rec);
}

void PairPeriPMBRate::read_restart(FILE *fp)
{
  allocate();
  RestartRecord rec;
  int first = 0;
  if (!read_record(fp, rec, first)) {
    read_old_restart(fp, first);
  } else {
    read_settings_fields(rec);
    read_coefficients(rec);
  }
  remember_family_horizon();
}

// the horizons of a restart file are those its family was built with
void PairPeriPMBRate::remember_family_horizon()
{
  const int n = atom->ntypes + 1;
  family_horizon.assign((size_t) n * n, 0.0);
  for (int i = 1; i < n; i++)
    for (int j = i; j < n; j++)
      if (setflag[i][j]) family_horizon[i * n + j] = horizon[i][j];
}

/* ----------------------------------------------------------------------
   the positional record of PERI-SHPB before named records: compat flag, rate mode (0
   constant, 1 variable, 2 local), rate, tau, thickness, contact factor, user spacing,
   spacing, rate variable (length, chars); then per type pair I <= J: setflag, and if set
   c, delta, s00, alpha and the G_c law (kind 0/1/2 = constant/linear/power, a, b, rate0, n)
------------------------------------------------------------------------- */

void PairPeriPMBRate::read_old_restart(FILE *fp, int compat)
{
  MPI_Bcast(&compat, 1, MPI_INT, 0, world);
  if (compat != 0)
    error->all(FLERR,
               "This restart file was written by 'pair_style peri/pmb/rate compat' of an older "
               "PERI-SHPB, which is now pair_style peri/pmb/rate/compat: start from a data "
               "file, or re-create the restart file with this version");
  int mode = 0, len = 0;
  double numbers[7];
  if (comm->me == 0) {
    utils::sfread(FLERR, &mode, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, numbers, sizeof(double), 6, fp, nullptr, error);
    utils::sfread(FLERR, &len, sizeof(int), 1, fp, nullptr, error);
  }
  MPI_Bcast(&mode, 1, MPI_INT, 0, world);
  MPI_Bcast(numbers, 6, MPI_DOUBLE, 0, world);
  MPI_Bcast(&len, 1, MPI_INT, 0, world);
  std::string var(len, '\0');
  if (len) {
    if (comm->me == 0) utils::sfread(FLERR, &var[0], 1, len, fp, nullptr, error);
    MPI_Bcast(&var[0], len, MPI_CHAR, 0, world);
    var.resize(strlen(var.c_str()));
  }
  const double rate = numbers[0], tau = numbers[1];
  thickness = numbers[2];
  contact_factor = numbers[3];
  spacing_user = numbers[4];
  spacing_restart = numbers[5];
  if (mode == 0)
    rate_source = PeriRateSource::restore(lmp, "constant", {fmt::format("{:.17g}", rate)});
  else if (mode == 1)
    rate_source = PeriRateSource::restore(lmp, "variable", {var});
  else if (mode == 2)
    rate_source = PeriRateSource::restore(lmp, "local", {fmt::format("{:.17g}", tau)});
  else
    error->all(FLERR, "Pair style peri/pmb/rate: unknown rate mode {} in an old restart file",
               mode);

  static const char *old_law[3] = {"constant", "linear", "power"};
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (comm->me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (!setflag[i][j]) continue;
      double rec[9];
      if (comm->me == 0) utils::sfread(FLERR, rec, sizeof(double), 9, fp, nullptr, error);
      MPI_Bcast(rec, 9, MPI_DOUBLE, 0, world);
      micro_modulus[i][j] = rec[0];
      horizon[i][j] = rec[1];
      const int kind = (int) rec[4];
      if (kind < 0 || kind > 2)
        error->all(FLERR, "Pair style peri/pmb/rate: unknown G_c law {} in an old restart file",
                   kind);
      std::vector<double> coeff;
      if (kind == 0) coeff = {rec[6]};
      if (kind == 1) coeff = {rec[5], rec[6]};
      if (kind == 2) coeff = {rec[6], rec[7], rec[8]};
      try {
        gc_law[i * (atom->ntypes + 1) + j] = PeriShpb::GcLaw::create(old_law[kind], coeff);
      } catch (std::invalid_argument &e) {
        error->all(FLERR, "Pair style peri/pmb/rate: old restart file, types {} {}: {}", i, j,
                   e.what());
      }
    }
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "  peri/pmb/rate: read the positional restart record of an older PERI-SHPB\n");
}
