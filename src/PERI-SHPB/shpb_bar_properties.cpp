/* ----------------------------------------------------------------------
   PERI-SHPB: properties of an elastic Hopkinson bar
------------------------------------------------------------------------- */

#include "shpb_bar_properties.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace PeriShpb {

double BarProperties::area() const
{
  return 0.25 * 3.14159265358979323846 * diameter * diameter;
}

double BarProperties::wave_speed() const
{
  return std::sqrt(youngs / density);
}

void BarProperties::validate() const
{
  const struct {
    const char *what;
    double value;
  } checks[] = {{"length", length},
                {"diameter", diameter},
                {"density", density},
                {"Young's modulus (youngs)", youngs}};
  for (const auto &c : checks)
    if (!(c.value > 0.0) || !std::isfinite(c.value))
      throw std::invalid_argument(std::string("bar ") + c.what + " must be a positive number");
  if (!(poisson >= 0.0 && poisson < 0.5))
    throw std::invalid_argument("bar Poisson's ratio must lie in [0, 0.5)");
}

bool set_bar_property(BarProperties &bar, const std::string &key, double value)
{
  if (key == "length")
    bar.length = value;
  else if (key == "diameter")
    bar.diameter = value;
  else if (key == "density")
    bar.density = value;
  else if (key == "youngs")
    bar.youngs = value;
  else if (key == "poisson")
    bar.poisson = value;
  else
    return false;
  return true;
}

BarProperties parse_bar_properties(const std::vector<std::string> &words, const BarProperties &base)
{
  if (words.empty()) throw std::invalid_argument("empty bar line");
  BarProperties bar = base;
  bar.name = words[0];
  for (size_t i = 1; i < words.size(); i += 2) {
    if (i + 1 >= words.size())
      throw std::invalid_argument("bar keyword '" + words[i] + "' needs a value");
    char *end = nullptr;
    const double value = std::strtod(words[i + 1].c_str(), &end);
    if (end == words[i + 1].c_str() || *end != '\0')
      throw std::invalid_argument("bar keyword '" + words[i] + "' needs a number, got '" +
                                  words[i + 1] + "'");
    if (!set_bar_property(bar, words[i], value))
      throw std::invalid_argument("unknown bar keyword '" + words[i] +
                                  "' (known: length diameter density youngs poisson)");
  }
  bar.validate();
  return bar;
}

}    // namespace PeriShpb
