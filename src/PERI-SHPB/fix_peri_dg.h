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

#include "atom.h"
#include "fix.h"
#include "peri_atom_lookup.h"
#include "peri_quadrature.h"

#include <memory>
#include <string>

namespace LAMMPS_NS {

class PeriSurfaceCorrection;

// Owns the peridynamic bond family of every particle: partner tags, reference lengths,
// per-bond quadrature weights and micro-modulus factors, the damage bookkeeping, and the
// strain rate and G_c of every point. The pair style reads the family through family(),
// breaks bonds through break_bond() and sets the point state through set_point(); the fix
// knows nothing of the pair style beyond what Pair::extract() offers (horizon,
// micro_modulus, thickness, compat).
class FixPeriDG : public Fix {
 public:
  FixPeriDG(class LAMMPS *, int, char **);
  ~FixPeriDG() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup_post_neighbor() override;
  void setup(int) override;
  void post_run() override;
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

  // --- the family, read-only: per owned atom its partners (tag 0 = broken), reference
  // lengths, quadrature weights and micro-modulus factors; the pointers change when the
  // arrays grow, so fetch the view every time
  struct FamilyView {
    const int *npartner;
    const tagint *const *partner;
    const double *const *r0;
    const double *const *weight;
    const double *const *modulus_factor;
  };
  FamilyView family() const { return {npartner, partner, r0, weight, modulus_factor}; }
  const int *partner_counts() const { return npartner; }
  const tagint *const *partner_tags() const { return partner; }
  bool family_built() const { return !first; }
  bigint family_version() const { return version; }    // bumped when (re)built or restored
  int find_slot(int i, tagint partner_tag) const;
  int max_partners() const { return maxpartner; }
  // the share of owned atom i's family still bonded to it (1 - damage)
  double intact_fraction(int i) const { return 1.0 - damage(i); }
  // Break bond slot of local atom i: its damage loses the partner's volume times the bond's
  // quadrature weight.
  void break_bond(int i, int slot, double partner_volume)
  {
    partner[i][slot] = 0;
    intact_volume[i] -= partner_volume * weight[i][slot];
    nintact[i] -= 1.0;
    output[i][0] = damage(i);
    output[i][3] = nintact[i];
  }

  // The local index of the partner with ID partner_tag (owned or ghost), or -1 when no such
  // atom is here (checked_local_index)
  int local_partner(tagint partner_tag) const
  {
    return checked_local_index(atom, partner_tag, atom->nlocal + atom->nghost);
  }
  // Stop if some owned atom's ID is not the one it had when the family was built
  // (delete_atoms ... compress yes, reset_atoms id): every partner ID would name another atom
  void check_atom_ids() const;

  // --- the bonds that broke at the last force evaluation. Their forces were part of that
  // step's forces; the evaluation at the next run's set-up (same positions, same step) no
  // longer sees them, so the pair style adds these back there, and a run split in two
  // continues as one run. Per owned atom: the force density and the energy (its end's
  // share) of its bonds that broke at step broken_step(); they travel with the atom and are
  // kept in restart files.
  bigint broken_step() const { return broken_step_; }
  // The positions at the end of the last run, as a weighted sum over the atoms (each atom's
  // unwrapped coordinates times a weight from its ID), recorded in post_run() and in restart
  // files; a set-up at the same step repeats the last step only if the atoms have not moved
  // since (displace_atoms or set between runs do move them). Collective.
  bool same_positions();
  const double *const *broken_force() const { return broken_force_; }
  void start_broken_forces(bigint step, bool repeat);    // clears them unless repeat
  void add_broken_force(int i, double fx, double fy, double fz, double energy)
  {
    broken_force_[i][0] += fx;
    broken_force_[i][1] += fy;
    broken_force_[i][2] += fz;
    broken_force_[i][3] += energy;
    any_broken_ = true;
  }

  // --- the quadrature and the surface correction, by name
  const std::string &quadrature_name() const { return quadrature.name; }
  // the pair style settles 'auto' before the family is built (peri/pmb/rate/compat: lammps)
  void resolve_quadrature(const std::string &name);
  const std::string &correction_name() const { return correction_name_; }

  // --- the strain rate and G_c of each point, as the pair style's rate source set them
  const double *point_rate() const { return strain_rate; }
  const double *point_gc() const { return gc; }    // ghosts: after forward_point_gc()
  void set_point(int i, double rate, double gc_value)
  {
    output[i][1] = strain_rate[i] = rate;
    output[i][2] = gc[i] = gc_value;
  }
  void forward_point_gc();

  // --- for the surface corrections (peri_correction_*.cpp), while the family is built: the
  // arrays they set (modulus_factor per bond, point_factor g_x g_y g_z per point), and a
  // forward communication of any per-atom array of up to 15 columns to the ghosts
  struct CorrectionAccess {
    const int *npartner;
    const tagint *const *partner;
    const double *const *r0;
    const double *const *weight;
    double **modulus_factor;
    double **point_factor;
  };
  CorrectionAccess correction_access()
  {
    return {npartner, partner, r0, weight, modulus_factor, point_factor};
  }
  void forward_columns(double **array, int ncolumns);
  static constexpr int MAX_FORWARD_COLUMNS = 15;

 protected:
  int unpack_atom(int nlocal, const double *buf, bool with_broken);
  PeriShpb::Quadrature quadrature;    // name "auto" until resolved
  std::string correction_name_;
  std::unique_ptr<PeriSurfaceCorrection> correction;
  int first;    // 1 until the family has been built
  bigint version;
  int maxpartner;
  int *npartner;
  tagint **partner;           // partner tags; 0 marks a broken bond
  double **r0;                // reference bond length
  double **weight;            // quadrature weight of the partner's volume
  double **modulus_factor;    // bond micro-modulus / bulk micro-modulus (surface correction)
  double **point_factor;      // per-point, per-axis energy factors g_x, g_y, g_z
  double *family_volume, *intact_volume;    // sum of V_j w_ij over all / intact bonds
  double *nintact;                          // number of intact bonds
  double *strain_rate, *gc;                 // per-point rate and G_c
  tagint *own_tag;                          // each atom's ID when the family was built
  double **broken_force_;                   // fx fy fz energy of bonds broken at broken_step_
  bigint broken_step_;
  double position_sum_[2];    // this rank's weighted sum and sum of magnitudes, last run's end
  double restored_sum_[2];    // from a restart file: the global ones (valid if restored_)
  bool positions_restored_;
  void position_sums(double sums[2]) const;
  bool any_broken_;    // some owned atom may hold a nonzero broken_force_ row
  // per-atom output: damage, rate, G_c, intact bonds, family volume, g_x g_y g_z; kept up to
  // date as the state changes (no pass over all atoms per step)
  double **output;
  class NeighList *list;
  // what pack_forward_comm sends
  double **forward_array;
  int forward_ncol;
  bool forward_gc;

  void build_family();
  double family_radius() const;
  double cell_size(double) const;
  void fill_output();
  void fill_row(int i);
  double damage(int i) const
  {
    return family_volume[i] > 0.0 ? 1.0 - intact_volume[i] / family_volume[i] : 0.0;
  }
  void allocate_partners(int);
  void set_quadrature(const std::string &name, const std::vector<double> &args);
  void set_correction(const std::string &name);
};

}    // namespace LAMMPS_NS

#endif
#endif
