/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   The critical energy release rate as a function of strain rate, G_c(rate), as sub-models
   chosen by name (pair_coeff ... gc NAME COEFFS, and the gc keyword of material files).
   Nothing here depends on LAMMPS (tests/unit/test_peri_pmb_kernels.cpp).

   A law is a GcLawModel: one file with its class and factory (peri_gc_law_<name>.cpp) and
   one line in peri_gc_laws.def. GcLaw is the value the pair style holds: the law's name, its
   coefficients as given (what restart files record) and the model that evaluates it.
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_PERI_GC_LAW_H
#define PERI_SHPB_PERI_GC_LAW_H

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace PeriShpb {

class GcLawModel {
 public:
  virtual ~GcLawModel() = default;
  // G_c at a strain rate >= 0
  virtual double at(double rate) const = 0;
  // the law with its numbers, e.g. "G_c = 27.13 * rate + 43.8"
  virtual std::string equation() const = 0;
};

class GcLaw {
 public:
  GcLaw() = default;    // no law yet: evaluates to 0

  // The law takes the magnitude of the rate it is given (a negative constant or variable rate
  // counts as its absolute value).
  double operator()(double rate) const { return model_ ? model_->at(std::fabs(rate)) : 0.0; }

  bool defined() const { return (bool) model_; }
  const std::string &name() const { return name_; }
  const std::vector<double> &coefficients() const { return coefficients_; }
  std::string describe() const { return model_ ? model_->equation() : "no G_c law"; }

  // The registry (peri_gc_laws.def). Each throws std::invalid_argument with a message meant
  // for the user when the law or its numbers are not acceptable.
  static GcLaw create(const std::string &name, const std::vector<double> &coefficients);
  // words = {name, numbers...}, e.g. {"linear", "27.13", "43.80"}
  static GcLaw parse(const std::vector<std::string> &words);
  // words a law takes including its name; -1 for an unknown name
  static int nwords(const std::string &name);
  static std::vector<std::string> names();
  static std::string usage(const std::string &name);

 private:
  std::string name_;
  std::vector<double> coefficients_;
  std::shared_ptr<const GcLawModel> model_;
};

}    // namespace PeriShpb

#endif
