/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(peri/dg,FixPeriDG);
// clang-format on
#else

#ifndef LMP_FIX_PERI_DG_H
#define LMP_FIX_PERI_DG_H

#include "fix.h"

namespace LAMMPS_NS {

// Owns the peridynamic bond family of every particle: partner tags, reference lengths,
// per-bond quadrature weights, and the per-point state a rate-dependent PMB needs
// (family and intact volume for damage, strain rate, G_c). pair_style peri/pmb/rate
// reads and updates these arrays directly.
class FixPeriDG : public Fix {
  friend class PairPeriPMBRate;

 public:
  enum Quadrature { QUAD_AUTO = -1, QUAD_NONE = 0, QUAD_LAMMPS = 1, QUAD_GAUSS = 2, QUAD_REFERENCE = 3 };

  FixPeriDG(class LAMMPS *, int, char **);
  ~FixPeriDG() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup_post_neighbor() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_vector(int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  int quadrature() const { return quadrature_mode; }
  // the pair style settles 'auto' before the family is built: peri/pmb's scaling in compat mode
  void resolve_quadrature(int mode)
  {
    if (quadrature_mode == QUAD_AUTO) quadrature_mode = mode;
  }
  bigint family_version() const { return version; }
  bool family_built() const { return !first; }
  // Mark bond slot of local atom i broken; partner_volume_weight = V_j * w_ij.
  void break_bond(int i, int slot, double partner_volume_weight)
  {
    partner[i][slot] = 0;
    intact_volume[i] -= partner_volume_weight;
    nintact[i] -= 1.0;
  }
  int find_slot(int i, tagint partner_tag) const;
  // read-only views of the family for computes: partner count and partner tags (0 = broken)
  // of each owned atom; the pointers change when the arrays grow, so fetch them every time
  const int *partner_counts() const { return npartner; }
  const tagint *const *partner_tags() const { return partner; }

 protected:
  int quadrature_mode;
  int gauss_points;    // per axis, for QUAD_GAUSS
  int correction;      // 1: energy-equivalence, 2: isotropic surface correction
  int first;           // 1 until the family has been built
  bigint version;      // incremented whenever the family is (re)built or restored
  int maxpartner;
  int *npartner;
  tagint **partner;    // partner tags; 0 marks a broken bond
  double **r0;         // reference bond length
  double **weight;     // quadrature weight of the partner's volume
  double **modulus_factor;    // bond micro-modulus / bulk micro-modulus (surface correction)
  double **point_factor;      // per-point, per-axis energy factors g_x, g_y, g_z
  double **fit_tensor;        // per-point 4th-order tensors forwarded during the isotropic fit
  double *family_volume, *intact_volume;    // sum of V_j w_ij over all / intact bonds
  double *nintact;                          // number of intact bonds
  double *strain_rate, *gc;                 // per-point rate and G_c the pair style used
  double **output;                          // per-atom output: damage, rate, G_c, intact bonds
  class NeighList *list;

  void build_family();
  void surface_correction(int *, int);
  void isotropic_correction(int *, int);
  double family_radius() const;
  double cell_size(double) const;
  const char *quadrature_name() const;
  void fill_output();
  void allocate_partners(int);
};

}    // namespace LAMMPS_NS

#endif
#endif
