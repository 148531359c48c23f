/* ----------------------------------------------------------------------
   PERI-SHPB: the registry of fix peri/dg's quadratures (see peri_quadrature.h)
------------------------------------------------------------------------- */

#include "peri_quadrature.h"

#include <cmath>
#include <stdexcept>

namespace PeriShpb {

#define QUADRATURE(name, factory, nargs, usage) \
  std::unique_ptr<QuadratureRule> factory(const std::vector<double> &args, int dimension);
#include "peri_quadratures.def"
#undef QUADRATURE

namespace {

  struct Entry {
    const char *name;
    std::unique_ptr<QuadratureRule> (*factory)(const std::vector<double> &, int);
    int nargs;
    const char *usage;
  };

  const std::vector<Entry> &registry()
  {
    static const std::vector<Entry> entries = {
#define QUADRATURE(name, factory, nargs, usage) {name, &factory, nargs, usage},
#include "peri_quadratures.def"
#undef QUADRATURE
    };
    return entries;
  }

  const Entry *lookup(const std::string &name)
  {
    for (const auto &e : registry())
      if (name == e.name) return &e;
    return nullptr;
  }

  const Entry &find(const std::string &name)
  {
    const Entry *e = lookup(name);
    if (e) return *e;
    std::string known;
    for (const auto &r : registry()) {
      const std::string usage = r.usage;
      known += (known.empty() ? "" : ", ") + usage.substr(0, usage.find(':'));
    }
    throw std::invalid_argument("unknown quadrature '" + name + "' (known: " + known + ")");
  }

}    // namespace

Quadrature Quadrature::create(const std::string &name, const std::vector<double> &coefficients,
                              int dimension)
{
  const Entry &e = find(name);
  if ((int) coefficients.size() != e.nargs)
    throw std::invalid_argument("quadrature " + name + " takes " + std::to_string(e.nargs) +
                                " argument(s) (" + e.usage + ")");
  Quadrature q;
  q.name = name;
  q.coefficients = coefficients;
  q.rule = e.factory(coefficients, dimension);
  return q;
}

int Quadrature::argument_count(const std::string &name)
{
  const Entry *e = lookup(name);
  return e ? e->nargs : -1;
}

std::vector<std::string> Quadrature::names()
{
  std::vector<std::string> out;
  for (const auto &e : registry()) out.emplace_back(e.name);
  return out;
}

std::string Quadrature::usage(const std::string &name)
{
  return find(name).usage;
}

}    // namespace PeriShpb
