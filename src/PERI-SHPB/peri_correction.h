/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   The surface corrections of fix peri/dg as sub-models chosen by name (fix peri/dg
   correction NAME): once the family is built, a correction sets each bond's micro-modulus
   factor G_ij (and each point's axis factors g_x g_y g_z, reported by the fix) through
   FixPeriDG::correction_access(). Adding one: one file with its class and factory
   (peri_correction_<name>.cpp), one line in peri_corrections.def.
------------------------------------------------------------------------- */

#ifndef LMP_PERI_CORRECTION_H
#define LMP_PERI_CORRECTION_H

#include "pointers.h"

#include <memory>
#include <string>

namespace LAMMPS_NS {

class FixPeriDG;

class PeriSurfaceCorrection : protected Pointers {
 public:
  explicit PeriSurfaceCorrection(LAMMPS *lmp) : Pointers(lmp) {}
  ~PeriSurfaceCorrection() override = default;
  virtual std::string name() const = 0;
  // the owned atoms are ilist[0..inum); every factor is 1 when this is called
  virtual void apply(FixPeriDG &fix, const int *ilist, int inum) = 0;

  // the registry; nullptr for an unknown name
  static std::unique_ptr<PeriSurfaceCorrection> create(LAMMPS *lmp, const std::string &name);
  static std::string known_names();    // "none, energy, isotropic"
};

}    // namespace LAMMPS_NS

#endif
