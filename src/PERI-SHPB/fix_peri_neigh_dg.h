/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   LAMMPS's own `compute damage/atom` with pair_style peri/pmb/rate. That compute requires
   a fix of style PERI_NEIGH (LAMMPS's FixPeriNeigh, which its own peri pair styles create)
   and reads from it, per owned atom, the partner count, the partner tags (0 = broken) and
   vinter, the summed volume of the initial family: damage = 1 - sum(intact V_j) / vinter.
   The bond family of peri/pmb/rate lives in fix peri/dg instead, so:

   * fix PERI_NEIGH/DG (FixPeriNeighDG) is a FixPeriNeigh (its style matches the compute's
     check, and it is one, so the compute's cast holds) whose partner lists are fix
     peri/dg's, copied after every force evaluation, and whose vinter is the volume of the
     family when it was first mirrored; atom migration and restart files are FixPeriNeigh's
     own code;
   * pair_style peri/pmb/rate (and peri/pmb/rate/compat) adds "fix PERI_NEIGH_DG all
     PERI_NEIGH/DG" at init when a compute damage/atom is defined and no PERI_NEIGH fix
     exists (as peri/pmb adds its PERI_NEIGH). Without compute damage/atom nothing changes.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_PERI_NEIGH_DG_H
#define LMP_FIX_PERI_NEIGH_DG_H

#include "fix_peri_neigh.h"

namespace LAMMPS_NS {

class FixPeriNeighDG : public FixPeriNeigh {
 public:
  FixPeriNeighDG(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void post_force(int) override;
  void min_post_force(int) override;

 private:
  class FixPeriDG *fix_dg;
  void build();
  void mirror();
};

}    // namespace LAMMPS_NS

#endif
