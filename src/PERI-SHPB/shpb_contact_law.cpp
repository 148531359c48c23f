/* ----------------------------------------------------------------------
   PERI-SHPB: the registry of contact laws and the implicit contact solve
   (see shpb_contact_law.h).
------------------------------------------------------------------------- */

#include "shpb_contact_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace PeriShpb {

#define CONTACT_LAW(name, factory, nargs, usage)                       \
  std::unique_ptr<ContactLaw> factory(const std::vector<double> &args, \
                                      const ContactSetting &setting);
#include "shpb_contact_laws.def"
#undef CONTACT_LAW

namespace {

  struct Entry {
    const char *name;
    std::unique_ptr<ContactLaw> (*factory)(const std::vector<double> &, const ContactSetting &);
    int nargs;
    const char *usage;
  };

  const std::vector<Entry> &registry()
  {
    static const std::vector<Entry> entries = {
#define CONTACT_LAW(name, factory, nargs, usage) {name, &factory, nargs, usage},
#include "shpb_contact_laws.def"
#undef CONTACT_LAW
    };
    return entries;
  }

  const Entry &find(const std::string &name)
  {
    for (const auto &e : registry())
      if (name == e.name) return e;
    std::string known;
    for (const auto &e : registry()) known += std::string(known.empty() ? "" : ", ") + e.name;
    throw std::invalid_argument("unknown contact law '" + name + "' (known: " + known + ")");
  }

}    // namespace

double contact_modulus(double youngs1, double poisson1, double youngs2, double poisson2)
{
  if (!(youngs1 > 0.0) || !(youngs2 > 0.0) || !(poisson1 > -1.0 && poisson1 < 0.5) ||
      !(poisson2 > -1.0 && poisson2 < 0.5))
    throw std::invalid_argument("contact modulus: Young's moduli must be > 0 and Poisson's "
                                "ratios in (-1, 0.5)");
  return 1.0 / ((1.0 - poisson1 * poisson1) / youngs1 + (1.0 - poisson2 * poisson2) / youngs2);
}

std::vector<std::string> contact_law_names()
{
  std::vector<std::string> names;
  for (const auto &e : registry()) names.emplace_back(e.name);
  return names;
}

int contact_law_argument_count(const std::string &name)
{
  return find(name).nargs;
}

std::string contact_law_usage(const std::string &name)
{
  return find(name).usage;
}

std::unique_ptr<ContactLaw> create_contact_law(const std::string &name,
                                               const std::vector<double> &args,
                                               const ContactSetting &setting)
{
  const Entry &e = find(name);
  if ((int) args.size() != e.nargs)
    throw std::invalid_argument("contact " + name + " takes " + std::to_string(e.nargs) +
                                " argument(s): " + e.usage);
  for (double a : args)
    if (!std::isfinite(a))
      throw std::invalid_argument("contact " + name + ": arguments must be finite (" + e.usage +
                                  ")");
  return e.factory(args, setting);
}

/* ----------------------------------------------------------------------
   h(F) = F - sum measure q(gap - c F) rises monotonically from h(0) <= 0, so the root lies in
   [0, F0] with F0 = sum measure q(gap); Newton steps are kept inside the bracket, which
   shrinks with every evaluation
------------------------------------------------------------------------- */

double solve_contact_force(const ContactLaw &law, const std::vector<double> &measure,
                           const std::vector<double> &gap, double compliance, double guess)
{
  if (measure.size() != gap.size())
    throw std::invalid_argument("contact solve: measure and gap differ in length");
  if (!(compliance >= 0.0)) throw std::invalid_argument("contact solve: compliance must be >= 0");
  auto evaluate = [&](double force, double &slope) {
    double sum = 0.0, dsum = 0.0;
    for (size_t s = 0; s < gap.size(); s++) {
      const double g = gap[s] - compliance * force;
      if (g <= 0.0) continue;
      sum += measure[s] * law.traction(g);
      dsum += measure[s] * law.stiffness(g);
    }
    slope = 1.0 + compliance * dsum;
    return force - sum;
  };
  double slope;
  const double f0 = -evaluate(0.0, slope);
  if (f0 <= 0.0) return 0.0;
  if (compliance == 0.0) return f0;
  double lo = 0.0, hi = f0;
  double force = std::min(std::max(guess, lo), hi);
  if (!(force > 0.0)) force = 0.5 * f0;
  const double tol = 1e-14 * f0;
  for (int iter = 0; iter < 200; iter++) {
    const double h = evaluate(force, slope);
    if (std::fabs(h) <= tol) return force;
    if (h > 0.0)
      hi = force;
    else
      lo = force;
    double next = force - h / slope;
    // a Newton step that leaves the bracket (or stalls) is replaced by bisection
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo <= 4e-16 * hi || next == force) return next;
    force = next;
  }
  return force;
}

}    // namespace PeriShpb
