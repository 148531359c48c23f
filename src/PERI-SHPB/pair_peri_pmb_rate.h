/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(peri/pmb/rate,PairPeriPMBRate);
// clang-format on
#else

#ifndef LMP_PAIR_PERI_PMB_RATE_H
#define LMP_PAIR_PERI_PMB_RATE_H

#include "pair.h"
#include "peri_bond_kernel.h"
#include "peri_bond_table.h"
#include "peri_gc_law.h"

#include <memory>
#include <string>
#include <vector>

namespace PeriShpb {
class RestartRecord;
}

namespace LAMMPS_NS {

class PeriRateSource;

// Bond-based PMB peridynamics whose critical stretch follows from a strain-rate-dependent
// G_c (Eqs 3.5-3.7), plus a short-range contact. The bonds live in fix peri/dg (created if
// the input has none); at every neighbor list build the pair lays the intact ones out in a
// vectorised BondTable, and each step runs one pass over it (forces, and the bonds the
// criterion breaks) and a second pass over the bonds that broke (fix peri/dg's damage).
// pair_style peri/pmb/rate/compat (PairPeriPMBRateCompat) is this machinery with peri/pmb's
// coefficients and criterion.
class PairPeriPMBRate : public Pair {
 public:
  PairPeriPMBRate(class LAMMPS *);
  ~PairPeriPMBRate() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;

 protected:
  double thickness;          // 2d sheet thickness
  double contact_factor;     // contact distance <= factor * spacing (0 = no contact)
  double spacing_user;       // particle spacing given in pair_style (0 = from the volumes)
  double spacing;            // particle spacing used by the contact and the bond table
  double spacing_restart;    // the spacing stored in a restart file
  std::unique_ptr<PeriRateSource> rate_source;
  bool contact_symmetric;    // peri/pmb's contact: j is pushed with i's force density
  int compat_flag;           // 1 in pair_style peri/pmb/rate/compat (extract("compat"))

  // per type pair
  double **micro_modulus, **horizon, **cut_contact;
  double **s0_sq_per_gc;                  // s0^2 = s0_sq_per_gc * G_c
  std::vector<PeriShpb::GcLaw> gc_law;    // [i * (ntypes + 1) + j]
  const PeriShpb::GcLaw &law(int i, int j) const;

  class FixPeriDG *fix_dg;

  // the bond table, its per-slot arrays (positions, volumes, forces, criterion state) and its
  // per-class coefficients
  PeriShpb::BondTable table;
  std::vector<double> slot_x, slot_y, slot_z, slot_vol, slot_fx, slot_fy, slot_fz;
  std::vector<double> slot_vx, slot_vy, slot_vz, slot_gc, slot_rate;    // local rate mode
  std::vector<double> class_cw;                                         // c w of each weight class
  std::vector<PeriShpb::BrokenLanes> broken;
  class FixPeriDG *table_fix;    // the fix and family version the table was built from
  bigint table_version;
  std::vector<tagint> table_tags;    // tags of the local atoms it was built for
  int table_nlocal;
  bigint nbroken_step;
  bool rates_ready;    // local mode: G_c of the stored rates has been evaluated
  std::vector<double> inst_rate;

  void allocate();
  int pairtype(int itype, int jtype) const;
  // the shared parts of init_style (volumes, the fix, ghost cutoff); quadrature: the one
  // fix peri/dg's 'auto' resolves to
  void init_common(const char *quadrature);
  void update_table();
  void build_table();
  void fill_slots();
  void add_bond_forces();
  void bond_energies();
  // the loop over the table with a criterion; the energy and virial of this step as well
  // when they are tallied globally only (per-atom tallies take bond_energies() instead)
  template <class Criterion> void run_bond_loop(const Criterion &criterion)
  {
    PeriShpb::BondSlots s{slot_x.data(),  slot_y.data(),  slot_z.data(), slot_vol.data(),
                          slot_fx.data(), slot_fy.data(), slot_fz.data()};
    const double *cw = class_cw.data();
    if (ev_in_loop) {
      if (table.corrected())
        PeriShpb::bond_loop<true, true>(table, s, cw, criterion, broken, &loop_ev);
      else
        PeriShpb::bond_loop<false, true>(table, s, cw, criterion, broken, &loop_ev);
    } else {
      if (table.corrected())
        PeriShpb::bond_loop<true>(table, s, cw, criterion, broken);
      else
        PeriShpb::bond_loop<false>(table, s, cw, criterion, broken);
    }
  }
  bool ev_in_loop;
  PeriShpb::BondEnergy loop_ev;
  void break_bonds();
  bool family_seen = false;              // a run of this pair style has used fix_dg's family
  std::vector<double> family_horizon;    // (ntypes+1)^2: the horizons the family was built with
  void check_family_unchanged();
  void remember_family_horizon();
  std::string restart_family_fix;    // read_restart: the ID of the fix that held the family
  double stable_dt = HUGE_VAL;       // of the bonds, at the last run's set-up
  void check_time_step();
  // a run continues the last one exactly (fix peri/dg keeps the forces of the bonds broken
  // at its last step); peri/pmb/rate/compat does as peri/pmb, which evaluates the step again
  bool continue_runs = true;
  bool recompute = false;    // this evaluation repeats the last step's (a run's set-up)
  void keep_broken_forces();
  void add_broken_forces();
  void check_finite_forces();
  template <int EVFLAG, int SYMMETRIC> void compute_contact();

  // what the two styles do differently: their coefficients, criterion and restart fields
  virtual void bond_pass();
  virtual void set_class_coefficients();
  virtual void write_coefficients(PeriShpb::RestartRecord &) const;
  virtual void read_coefficients(const PeriShpb::RestartRecord &);
  void write_record(FILE *, const PeriShpb::RestartRecord &) const;
  // the record of a restart file; false if the file holds the positional record of an older
  // PERI-SHPB, whose first int is then in `first`
  bool read_record(FILE *, PeriShpb::RestartRecord &, int &first);
  void write_settings_fields(PeriShpb::RestartRecord &) const;
  void read_settings_fields(const PeriShpb::RestartRecord &);

 private:
  std::vector<double> class_s0, class_half_k;    // criterion per weight class, rate modes
  double points_rate;    // global modes: the rate the points' G_c were last set for
  int points_nlocal;
  void update_global_criterion();
  void update_local_rates();
  void read_old_restart(FILE *, int compat);
};

}    // namespace LAMMPS_NS

#endif
#endif
