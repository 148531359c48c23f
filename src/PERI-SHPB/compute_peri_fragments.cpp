/* ----------------------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   compute peri/fragments: the fragments a peridynamic body broke into, as connected sets of
   intact bonds of the fix peri/dg family. Labels are the smallest atom ID of each fragment,
   found by a union-find over each rank's owned and ghost atoms, then forward and reverse
   communication of labels until no rank lowers one. Per-fragment masses and particle counts
   are summed per rank, gathered on rank 0 and reduced by PeriShpb::fragment_statistics.
------------------------------------------------------------------------- */

#include "compute_peri_fragments.h"

#include "fix_peri_dg.h"
#include "peri_fragments.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <cstring>
#include <exception>
#include <unordered_map>
#include <vector>

using namespace LAMMPS_NS;

namespace {
constexpr double DEFAULT_LARGE = 0.05;
constexpr int NVECTOR = 6;
constexpr int NCOLS = 4;    // local rows: fragment ID, particles, mass, mass share
}    // namespace

/* ----------------------------------------------------------------------
   compute ID group peri/fragments [fix FIXID] [large F]
------------------------------------------------------------------------- */

ComputePeriFragments::ComputePeriFragments(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), fix_dg(nullptr), large(DEFAULT_LARGE), nmax(0), label(nullptr),
    root(nullptr), fragment(nullptr), changed(0), nlocal_rows(0), rows(nullptr), label_step(-1),
    stats_step(-1)
{
  if (!atom->peri_flag)
    error->all(FLERR,
               "Compute peri/fragments requires atom_style peri (it reads the bond family of "
               "fix peri/dg)");

  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "fix") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute peri/fragments fix", error);
      // looked up at init(): the pair style creates its fix peri/dg (PERI_DG) only then
      fix_id = arg[iarg + 1];
      iarg += 2;
    } else if (strcmp(arg[iarg], "large") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute peri/fragments large", error);
      large = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (large < 0.0 || large >= 1.0)
        error->all(FLERR,
                   "Compute peri/fragments large must be a share of the group's mass in [0, 1) "
                   "(got {}); e.g. 0.05 counts fragments of more than 5% of the mass as large",
                   large);
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown compute peri/fragments keyword '{}' (known: fix, large)",
                 arg[iarg]);
    }
  }

  vector_flag = 1;
  size_vector = NVECTOR;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = 0;
  local_flag = 1;
  size_local_cols = NCOLS;
  comm_forward = 1;
  comm_reverse = 1;
  vector = new double[NVECTOR];
  for (int k = 0; k < NVECTOR; k++) vector[k] = 0.0;
}

/* ---------------------------------------------------------------------- */

ComputePeriFragments::~ComputePeriFragments()
{
  delete[] vector;
  memory->destroy(label);
  memory->destroy(root);
  memory->destroy(fragment);
  memory->destroy(rows);
}

/* ---------------------------------------------------------------------- */

void ComputePeriFragments::init()
{
  Fix *fix = nullptr;
  if (fix_id.empty()) {
    auto fixes = modify->get_fix_by_style("^peri/dg$");
    if (fixes.empty())
      error->all(FLERR,
                 "Compute peri/fragments needs a fix peri/dg (pair_style peri/pmb/rate makes "
                 "one); none is defined");
    fix = fixes.front();
  } else {
    fix = modify->get_fix_by_id(fix_id);
    if (!fix)
      error->all(FLERR,
                 "Compute peri/fragments fix ID '{}' does not exist: give the ID of a fix "
                 "peri/dg, or leave out 'fix' to use the first fix peri/dg",
                 fix_id);
  }
  fix_dg = dynamic_cast<FixPeriDG *>(fix);
  if (!fix_dg || strcmp(fix->style, "peri/dg") != 0)
    error->all(FLERR,
               "Compute peri/fragments fix ID '{}' is a fix {}, not a fix peri/dg: give the ID "
               "of the fix peri/dg that holds the bond family",
               fix->id, fix->style);
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR, "Compute peri/fragments requires an atom map: add 'atom_modify map array'");
  // the bonds may have changed since the last evaluation, even at the same timestep
  label_step = stats_step = -1;
}

/* ---------------------------------------------------------------------- */

int ComputePeriFragments::find_root(int i)
{
  while (root[i] != i) {
    root[i] = root[root[i]];    // path halving
    i = root[i];
  }
  return i;
}

/* ----------------------------------------------------------------------
   label[i] = smallest tag of i's fragment for owned and ghost atoms of the group
------------------------------------------------------------------------- */

void ComputePeriFragments::label_fragments()
{
  if (label_step == update->ntimestep) return;
  if (!fix_dg->family_built())
    error->all(FLERR,
               "Compute peri/fragments was evaluated before fix {} built its bond family: use "
               "it in thermo or dump output of a run (the family is built at the first run's "
               "set-up)",
               fix_dg->id);

  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(label);
    memory->destroy(root);
    memory->destroy(fragment);
    memory->create(label, nmax, "peri/fragments:label");
    memory->create(root, nmax, "peri/fragments:root");
    memory->create(fragment, nmax, "peri/fragments:fragment");
    vector_atom = fragment;
  }

  // ghosts learn their owner's label, and so whether it is in the group (their own mask may
  // predate a group command issued since the last reneighbouring)
  tagint *tag = atom->tag;
  int *mask = atom->mask;
  for (int i = 0; i < nlocal; i++) label[i] = (mask[i] & groupbit) ? tag[i] : 0;
  comm->forward_comm(this);

  // each rank joins its owned atoms with their intact partners, owned or ghost; a ghost's
  // own bonds are joined by its owner, and the communication below links the two
  const int *npartner = fix_dg->partner_counts();
  const tagint *const *partner = fix_dg->partner_tags();
  for (int i = 0; i < nall; i++) root[i] = i;
  for (int i = 0; i < nlocal; i++) {
    if (label[i] == 0) continue;
    for (int jj = 0; jj < npartner[i]; jj++) {
      if (partner[i][jj] == 0) continue;    // broken
      const int j = fix_dg->local_partner(partner[i][jj]);
      if (j < 0 || label[j] == 0) continue;    // beyond the ghost cutoff, or outside the group
      const int ri = find_root(i), rj = find_root(j);
      if (ri != rj) root[MAX(ri, rj)] = MIN(ri, rj);
    }
  }
  for (int i = 0; i < nall; i++) root[i] = find_root(i);

  // every label only goes down, to a tag of its fragment: the loop ends when all labels of a
  // fragment are its smallest tag
  while (true) {
    changed = 0;
    for (int i = 0; i < nall; i++)
      if (root[i] != i && label[i] < label[root[i]]) label[root[i]] = label[i];
    for (int i = 0; i < nall; i++)
      if (label[i] != label[root[i]]) {
        label[i] = label[root[i]];
        changed = 1;
      }
    comm->reverse_comm(this);
    int anychange = 0;
    MPI_Allreduce(&changed, &anychange, 1, MPI_INT, MPI_MAX, world);
    if (!anychange) break;
    comm->forward_comm(this);
  }

  for (int i = 0; i < nlocal; i++) fragment[i] = (double) label[i];
  label_step = update->ntimestep;
}

/* ----------------------------------------------------------------------
   global statistics and rank 0's local rows, from per-rank sums per label
------------------------------------------------------------------------- */

void ComputePeriFragments::fragment_statistics()
{
  if (stats_step == update->ntimestep) return;
  label_fragments();

  const int nlocal = atom->nlocal;
  // atom_style peri stores each particle's density in rmass and its volume in vfrac
  double *rmass = atom->rmass;
  double *vfrac = atom->vfrac;
  std::unordered_map<tagint, int> slot;
  std::vector<double> mine;    // (label, mass, count) triples
  for (int i = 0; i < nlocal; i++) {
    if (label[i] == 0) continue;
    const double m = rmass[i] * vfrac[i];
    auto it = slot.find(label[i]);
    if (it == slot.end()) {
      slot.emplace(label[i], (int) mine.size());
      mine.push_back(ubuf(label[i]).d);
      mine.push_back(m);
      mine.push_back(1.0);
    } else {
      mine[it->second + 1] += m;
      mine[it->second + 2] += 1.0;
    }
  }

  const int nprocs = comm->nprocs, me = comm->me;
  int nmine = (int) mine.size();
  std::vector<int> counts(nprocs), displs(nprocs);
  MPI_Gather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<double> all;
  if (me == 0) {
    bigint total = 0;
    for (int p = 0; p < nprocs; p++) {
      displs[p] = (int) total;
      total += counts[p];
    }
    if (total > MAXSMALLINT)
      error->one(FLERR, "Compute peri/fragments: too many fragments to gather on one rank");
    all.resize(total);
  }
  MPI_Gatherv(mine.data(), nmine, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
              0, world);

  if (me == 0) {
    std::vector<PeriShpb::FragmentPiece> pieces(all.size() / 3);
    for (size_t k = 0; k < pieces.size(); k++) {
      pieces[k].label = (int64_t) ubuf(all[3 * k]).i;
      pieces[k].mass = all[3 * k + 1];
      pieces[k].count = (int64_t) all[3 * k + 2];
    }
    std::vector<PeriShpb::FragmentPiece> fragments;
    PeriShpb::FragmentStats s;
    try {
      fragments = PeriShpb::merge_fragments(std::move(pieces));
      s = PeriShpb::fragment_statistics(fragments, large);
    } catch (std::exception &e) {
      error->one(FLERR, "Compute peri/fragments: {}", e.what());
    }
    vector[0] = (double) s.nfragments;
    vector[1] = (double) s.nlarge;
    vector[2] = s.largest_share;
    vector[3] = s.second_share;
    vector[4] = s.large_share;
    vector[5] = (double) s.nisolated;

    nlocal_rows = (int) fragments.size();
    memory->destroy(rows);
    memory->create(rows, MAX(nlocal_rows, 1), NCOLS, "peri/fragments:rows");
    for (int k = 0; k < nlocal_rows; k++) {
      rows[k][0] = (double) fragments[k].label;
      rows[k][1] = (double) fragments[k].count;
      rows[k][2] = fragments[k].mass;
      rows[k][3] = s.total_mass > 0.0 ? fragments[k].mass / s.total_mass : 0.0;
    }
  } else {
    nlocal_rows = 0;
    if (!rows) memory->create(rows, 1, NCOLS, "peri/fragments:rows");
  }
  MPI_Bcast(vector, NVECTOR, MPI_DOUBLE, 0, world);
  size_local_rows = nlocal_rows;
  array_local = rows;
  stats_step = update->ntimestep;
}

/* ---------------------------------------------------------------------- */

void ComputePeriFragments::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  label_fragments();
}

void ComputePeriFragments::compute_vector()
{
  invoked_vector = update->ntimestep;
  fragment_statistics();
}

void ComputePeriFragments::compute_local()
{
  invoked_local = update->ntimestep;
  fragment_statistics();
}

/* ----------------------------------------------------------------------
   forward: owners' labels overwrite their ghosts'; reverse: an owner takes the smallest label
   any of its ghosts reached
------------------------------------------------------------------------- */

int ComputePeriFragments::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/,
                                            int * /*pbc*/)
{
  for (int k = 0; k < n; k++) buf[k] = ubuf(label[list[k]]).d;
  return n;
}

void ComputePeriFragments::unpack_forward_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) label[first + k] = (tagint) ubuf(buf[k]).i;
}

int ComputePeriFragments::pack_reverse_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) buf[k] = ubuf(label[first + k]).d;
  return n;
}

void ComputePeriFragments::unpack_reverse_comm(int n, int *list, double *buf)
{
  for (int k = 0; k < n; k++) {
    const int i = list[k];
    const auto incoming = (tagint) ubuf(buf[k]).i;
    if (incoming > 0 && incoming < label[i]) {
      label[i] = incoming;
      changed = 1;
    }
  }
}

/* ---------------------------------------------------------------------- */

double ComputePeriFragments::memory_usage()
{
  double bytes = (double) nmax * (sizeof(tagint) + sizeof(int) + sizeof(double));
  bytes += (double) MAX(nlocal_rows, 1) * NCOLS * sizeof(double);
  return bytes;
}
