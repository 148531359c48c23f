/* ----------------------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   fix PERI_NEIGH/DG and the peri/pmb/rate that adds it: LAMMPS's compute damage/atom on
   the bond family of fix peri/dg (see fix_peri_neigh_dg.h).
------------------------------------------------------------------------- */

#include "fix_peri_neigh_dg.h"

#include "fix_peri_dg.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "modify.h"

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixPeriNeighDG::FixPeriNeighDG(LAMMPS *lmp, int narg, char **arg) :
    FixPeriNeigh(lmp, narg, arg), fix_dg(nullptr)
{
  if (narg != 3) error->all(FLERR, "Illegal fix PERI_NEIGH/DG command: fix ID all PERI_NEIGH/DG");
  if (igroup != 0) error->all(FLERR, "Fix PERI_NEIGH/DG must be defined for group all");
}

int FixPeriNeighDG::setmask()
{
  return POST_FORCE | MIN_POST_FORCE;
}

/* ----------------------------------------------------------------------
   no neighbor list of its own (FixPeriNeigh asks for one): the family is fix peri/dg's
------------------------------------------------------------------------- */

void FixPeriNeighDG::init()
{
  auto fixes = modify->get_fix_by_style("^peri/dg$");
  if (fixes.empty())
    error->all(FLERR, "Fix PERI_NEIGH/DG needs fix peri/dg (pair_style peri/pmb/rate makes one)");
  fix_dg = dynamic_cast<FixPeriDG *>(fixes.front());
}

/* ----------------------------------------------------------------------
   fix peri/dg builds its family in setup_post_neighbor, before any fix's setup()
------------------------------------------------------------------------- */

void FixPeriNeighDG::setup(int)
{
  if (!fix_dg->family_built())
    error->all(FLERR, "Fix PERI_NEIGH/DG: fix peri/dg has no bond family at setup");
  if (first) build();
  mirror();
}

void FixPeriNeighDG::min_setup(int vflag)
{
  setup(vflag);
}

void FixPeriNeighDG::post_force(int)
{
  mirror();
}

void FixPeriNeighDG::min_post_force(int)
{
  mirror();
}

/* ----------------------------------------------------------------------
   first mirror of the family: sizes, partner tags, vinter = sum of the partners' volumes
   (FixPeriNeigh::setup's definition). A bond already broken (a family restored from a
   restart file written without this fix) is missing from vinter: warned about.
------------------------------------------------------------------------- */

void FixPeriNeighDG::build()
{
  const int nlocal = atom->nlocal;
  const int *count = fix_dg->partner_counts();
  const tagint *const *tags = fix_dg->partner_tags();

  int mine = 0;
  for (int i = 0; i < nlocal; i++) mine = MAX(mine, count[i]);
  MPI_Allreduce(&mine, &maxpartner, 1, MPI_INT, MPI_MAX, world);
  maxpartner = MAX(maxpartner, 1);

  // FixPeriNeigh's arrays at the family's width, as its setup() makes them
  memory->destroy(partner);
  memory->destroy(r0);
  memory->destroy(npartner);
  partner = nullptr;
  r0 = nullptr;
  npartner = nullptr;
  grow_arrays(atom->nmax);

  double *vfrac = atom->vfrac;
  bigint broken = 0;
  for (int i = 0; i < nlocal; i++) {
    npartner[i] = count[i];
    vinter[i] = 0.0;
    wvolume[i] = 0.0;
    for (int jj = 0; jj < count[i]; jj++) {
      partner[i][jj] = tags[i][jj];
      r0[i][jj] = 0.0;    // not mirrored: compute damage/atom does not read it
      if (tags[i][jj] == 0) {
        broken++;
        continue;
      }
      int j = fix_dg->local_partner(tags[i][jj]);
      if (j < 0) error->one(FLERR, "Fix PERI_NEIGH/DG: a bond partner is not on this rank");
      vinter[i] += vfrac[j];
    }
  }
  bigint all = 0;
  MPI_Allreduce(&broken, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (all && comm->me == 0)
    error->warning(FLERR,
                   "Fix PERI_NEIGH/DG: {} bonds were already broken when compute damage/atom "
                   "first saw the family; its damage counts from that state",
                   all);
  first = 0;
}

/* ----------------------------------------------------------------------
   the partner tags as fix peri/dg has them now (0 = broken): after every force evaluation,
   where bonds break, so that every later use in the step sees this step's family
------------------------------------------------------------------------- */

void FixPeriNeighDG::mirror()
{
  const int nlocal = atom->nlocal;
  const int *count = fix_dg->partner_counts();
  const tagint *const *tags = fix_dg->partner_tags();
  for (int i = 0; i < nlocal; i++) {
    if (count[i] > maxpartner)
      error->one(FLERR,
                 "Fix PERI_NEIGH/DG: an atom has {} bonds, more than the {} of the "
                 "family it mirrored first",
                 count[i], maxpartner);
    npartner[i] = count[i];
    for (int jj = 0; jj < count[i]; jj++) partner[i][jj] = tags[i][jj];
  }
}
