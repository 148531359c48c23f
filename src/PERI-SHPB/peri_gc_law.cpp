/* ----------------------------------------------------------------------
   PERI-SHPB: the registry of G_c laws (see peri_gc_law.h)
------------------------------------------------------------------------- */

#include "peri_gc_law.h"

#include <cstdlib>
#include <stdexcept>

namespace PeriShpb {

#define GC_LAW(name, factory, ncoeff, usage) \
  std::unique_ptr<GcLawModel> factory(const std::vector<double> &coefficients);
#include "peri_gc_laws.def"
#undef GC_LAW

namespace {

  struct Entry {
    const char *name;
    std::unique_ptr<GcLawModel> (*factory)(const std::vector<double> &);
    int ncoeff;
    const char *usage;
  };

  const std::vector<Entry> &registry()
  {
    static const std::vector<Entry> entries = {
#define GC_LAW(name, factory, ncoeff, usage) {name, &factory, ncoeff, usage},
#include "peri_gc_laws.def"
#undef GC_LAW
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
    throw std::invalid_argument("unknown G_c law '" + name + "' (known: " + known + ")");
  }

  double parse_number(const std::string &word, const std::string &law)
  {
    char *end = nullptr;
    const double value = std::strtod(word.c_str(), &end);
    if (word.empty() || end == word.c_str() || *end != '\0' || !std::isfinite(value))
      throw std::invalid_argument("expected a number in G_c law '" + law + "', got '" + word + "'");
    return value;
  }

}    // namespace

GcLaw GcLaw::create(const std::string &name, const std::vector<double> &coefficients)
{
  const Entry &e = find(name);
  if ((int) coefficients.size() != e.ncoeff)
    throw std::invalid_argument("G_c law '" + name + "' takes " + std::to_string(e.ncoeff) +
                                " number(s), got " + std::to_string(coefficients.size()) + " (" +
                                e.usage + ")");
  for (double c : coefficients)
    if (!std::isfinite(c))
      throw std::invalid_argument("G_c law '" + name + "': coefficients must be finite");
  GcLaw law;
  law.name_ = name;
  law.coefficients_ = coefficients;
  law.model_ = e.factory(coefficients);
  return law;
}

GcLaw GcLaw::parse(const std::vector<std::string> &words)
{
  if (words.empty()) throw std::invalid_argument("missing G_c law (constant, linear or power)");
  const Entry &e = find(words[0]);
  if ((int) words.size() != 1 + e.ncoeff)
    throw std::invalid_argument("G_c law '" + words[0] + "' takes " + std::to_string(e.ncoeff) +
                                " number(s), got " + std::to_string(words.size() - 1) + " (" +
                                e.usage + ")");
  std::vector<double> coefficients;
  for (size_t k = 1; k < words.size(); k++)
    coefficients.push_back(parse_number(words[k], words[0]));
  return create(words[0], coefficients);
}

int GcLaw::nwords(const std::string &name)
{
  const Entry *e = lookup(name);
  return e ? 1 + e->ncoeff : -1;
}

std::vector<std::string> GcLaw::names()
{
  std::vector<std::string> out;
  for (const auto &e : registry()) out.emplace_back(e.name);
  return out;
}

std::string GcLaw::usage(const std::string &name)
{
  return find(name).usage;
}

}    // namespace PeriShpb
