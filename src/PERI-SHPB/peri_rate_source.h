/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   Where pair_style peri/pmb/rate takes the strain rate its G_c law is evaluated at, as
   sub-models chosen by name (pair_style peri/pmb/rate rate NAME ARGS; `rate v_name` is the
   "variable" source). A source is either global (one rate for all points, asked for every
   step) or local (each point's own rate, measured by the bond loop from its bonds' stretch
   rates and smoothed over a time).

   Adding a source: one file with its class and factory (peri_rate_<name>.cpp), one line in
   peri_rate_sources.def.
------------------------------------------------------------------------- */

#ifndef LMP_PERI_RATE_SOURCE_H
#define LMP_PERI_RATE_SOURCE_H

#include "pointers.h"

#include <memory>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class PeriRateSource : protected Pointers {
 public:
  explicit PeriRateSource(LAMMPS *lmp) : Pointers(lmp) {}
  ~PeriRateSource() override = default;

  virtual std::string name() const = 0;
  // the words after the name, as restart files record them (numbers to 17 digits)
  virtual std::vector<std::string> arguments() const = 0;
  virtual std::string describe() const = 0;
  // local sources: rates per point, from the bond loop, smoothed over smoothing_time()
  virtual bool local() const { return false; }
  virtual double smoothing_time() const { return 0.0; }
  // before a run (e.g. the variable is looked up); errors through error->all
  virtual void init() {}
  // global sources: the rate of this step
  virtual double rate() { return 0.0; }
  // the rate a log line quotes at the start (0 for sources that know it only during a run)
  virtual double initial_rate() const { return 0.0; }

  // The registry. keyword: the word after 'rate' ("constant", "local" or "v_NAME");
  // create() consumes the arguments it needs from words[1..] and returns how many words
  // (keyword included) it took through `used`. Errors through error->all.
  static std::unique_ptr<PeriRateSource> create(LAMMPS *lmp, const std::vector<std::string> &words,
                                                int &used);
  // from a restart record: the source's name and its arguments
  static std::unique_ptr<PeriRateSource> restore(LAMMPS *lmp, const std::string &name,
                                                 const std::vector<std::string> &args);
};

}    // namespace LAMMPS_NS

#endif
