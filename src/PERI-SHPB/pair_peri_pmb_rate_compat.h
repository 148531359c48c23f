/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(peri/pmb/rate/compat,PairPeriPMBRateCompat);
// clang-format on
#else

#ifndef LMP_PAIR_PERI_PMB_RATE_COMPAT_H
#define LMP_PAIR_PERI_PMB_RATE_COMPAT_H

#include "pair_peri_pmb_rate.h"

namespace LAMMPS_NS {

// pair_style peri/pmb/rate/compat: LAMMPS's peri/pmb (its coefficients c delta s00 alpha,
// its adaptive critical stretch s0 = max over intact bonds of s00 - alpha s, its volume
// ramp at the horizon and its contact) on the bond table of peri/pmb/rate.
class PairPeriPMBRateCompat : public PairPeriPMBRate {
 public:
  PairPeriPMBRateCompat(class LAMMPS *);
  ~PairPeriPMBRateCompat() override;

  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void read_restart(FILE *) override;

 protected:
  double **s00, **alpha;
  std::vector<double> slot_s0, slot_s0_next;
  std::vector<double> class_s00, class_alpha;

  void allocate_compat();
  void bond_pass() override;
  void set_class_coefficients() override;
  void write_coefficients(PeriShpb::RestartRecord &) const override;
  void read_coefficients(const PeriShpb::RestartRecord &) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
