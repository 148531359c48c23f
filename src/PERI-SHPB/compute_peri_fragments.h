/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(peri/fragments,ComputePeriFragments);
// clang-format on
#else

#ifndef LMP_COMPUTE_PERI_FRAGMENTS_H
#define LMP_COMPUTE_PERI_FRAGMENTS_H

#include "compute.h"

#include <string>

namespace LAMMPS_NS {

// Fragments of a peridynamic body: the connected sets of particles of the group joined by
// intact bonds of the fix peri/dg family. Per-atom vector = fragment ID (smallest atom ID of
// the fragment, 0 outside the group); global vector = fragment counts and mass shares; local
// array (rank 0) = one row per fragment: ID, particles, mass, mass share.
class ComputePeriFragments : public Compute {
 public:
  ComputePeriFragments(class LAMMPS *, int, char **);
  ~ComputePeriFragments() override;
  void init() override;
  void compute_vector() override;
  void compute_peratom() override;
  void compute_local() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

 protected:
  std::string fix_id;    // empty: the first fix peri/dg
  class FixPeriDG *fix_dg;
  double large;        // mass share above which a fragment is large
  int nmax;            // length of the per-atom arrays
  tagint *label;       // fragment label of owned and ghost atoms, 0 outside the group
  int *root;           // union-find parent over owned and ghost atoms
  double *fragment;    // per-atom output
  int changed;         // set by unpack_reverse_comm when an owned label went down
  int nlocal_rows;     // rows of array_local (rank 0 only)
  double **rows;
  bigint label_step;    // timestep of the last labelling, -1 if none
  bigint stats_step;    // timestep of the last statistics, -1 if none

  void label_fragments();
  void fragment_statistics();
  int find_root(int);
};

}    // namespace LAMMPS_NS

#endif
#endif
