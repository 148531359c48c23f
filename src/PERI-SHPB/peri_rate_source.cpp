/* ----------------------------------------------------------------------
   PERI-SHPB: the registry of strain-rate sources (see peri_rate_source.h)
------------------------------------------------------------------------- */

#include "peri_rate_source.h"

#include "error.h"
#include "utils.h"

using namespace LAMMPS_NS;

namespace LAMMPS_NS {
#define RATE_SOURCE(name, factory, nargs, usage) \
  std::unique_ptr<PeriRateSource> factory(LAMMPS *lmp, const std::vector<std::string> &args);
#include "peri_rate_sources.def"
#undef RATE_SOURCE
}    // namespace LAMMPS_NS

namespace {

struct Entry {
  const char *name;
  std::unique_ptr<PeriRateSource> (*factory)(LAMMPS *, const std::vector<std::string> &);
  int nargs;
  const char *usage;
};

const std::vector<Entry> &registry()
{
  static const std::vector<Entry> entries = {
#define RATE_SOURCE(name, factory, nargs, usage) {name, &factory, nargs, usage},
#include "peri_rate_sources.def"
#undef RATE_SOURCE
  };
  return entries;
}

const Entry *lookup(const std::string &name)
{
  for (const auto &e : registry())
    if (name == e.name) return &e;
  return nullptr;
}

std::string known_usages()
{
  std::string out;
  const auto &r = registry();
  for (size_t k = 0; k < r.size(); k++)
    out += std::string(k == 0 ? "" : (k + 1 == r.size() ? " or " : ", ")) + "'" + r[k].usage + "'";
  return out;
}

}    // namespace

std::unique_ptr<PeriRateSource>
PeriRateSource::create(LAMMPS *lmp, const std::vector<std::string> &words, int &used)
{
  if (words.empty()) utils::missing_cmd_args(FLERR, "pair_style peri/pmb/rate rate", lmp->error);
  std::string name = words[0];
  std::vector<std::string> args;
  if (utils::strmatch(name, "^v_")) {
    args.push_back(name.substr(2));
    name = "variable";
    used = 1;
  } else {
    const Entry *e = lookup(name);
    if (!e || name == "variable")
      lmp->error->all(FLERR, "Pair style peri/pmb/rate: unknown rate '{}': use {}", name,
                      known_usages());
    if ((int) words.size() < 1 + e->nargs)
      utils::missing_cmd_args(FLERR, std::string("pair_style peri/pmb/rate ") + e->usage,
                              lmp->error);
    args.assign(words.begin() + 1, words.begin() + 1 + e->nargs);
    used = 1 + e->nargs;
  }
  return lookup(name)->factory(lmp, args);
}

std::unique_ptr<PeriRateSource> PeriRateSource::restore(LAMMPS *lmp, const std::string &name,
                                                        const std::vector<std::string> &args)
{
  const Entry *e = lookup(name);
  if (!e)
    lmp->error->all(FLERR,
                    "Pair style peri/pmb/rate: the restart file names a rate source '{}' this "
                    "build does not have (known: {})",
                    name, known_usages());
  if ((int) args.size() != e->nargs)
    lmp->error->all(FLERR,
                    "Pair style peri/pmb/rate: the restart file gives rate source '{}' {} "
                    "argument(s), it takes {}",
                    name, args.size(), e->nargs);
  return e->factory(lmp, args);
}
