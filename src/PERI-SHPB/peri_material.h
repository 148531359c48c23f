/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: material records of the potentials/ .peri files (no LAMMPS dependency)

   A material file holds one material per line: its name followed by keyword/value
   pairs, e.g.
     ZrB2-SiC  density 4750  youngs 500e9  kic 4.68e6  gc linear 27.13 43.80
   LAMMPS's PotentialFileReader strips comments and checks the UNITS: tag; this
   parser turns the words of one line into a record.
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_PERI_MATERIAL_H
#define PERI_SHPB_PERI_MATERIAL_H

#include "peri_gc_law.h"
#include "peri_pmb_kernels.h"

#include <string>
#include <vector>

namespace PeriShpb {

struct PeriMaterial {
  std::string name;
  double density = 0.0;     // informational: LAMMPS takes it from "set density"
  double youngs = 0.0;      // Young's modulus
  double poisson = 0.25;    // informational: bond-based PMB fixes it at 1/4 in 3D
  double kic = 0.0;         // fracture toughness, informational unless no gc law is given
  bool has_gc_law = false;
  GcLaw gc_law;
};

// words[0] is the name. Throws std::invalid_argument naming the offending keyword.
PeriMaterial parse_material(const std::vector<std::string> &words);

}    // namespace PeriShpb

#endif
