/* ----------------------------------------------------------------------
   PERI-SHPB: material records of the potentials/ .peri files
------------------------------------------------------------------------- */

#include "peri_material.h"

#include <cstdlib>
#include <stdexcept>

namespace PeriShpb {

namespace {
  double positive_number(const std::vector<std::string> &words, size_t i, const std::string &key)
  {
    if (i >= words.size())
      throw std::invalid_argument("material keyword '" + key + "' needs a value");
    char *end = nullptr;
    const double value = std::strtod(words[i].c_str(), &end);
    if (end == words[i].c_str() || *end != '\0' || !(value > 0.0))
      throw std::invalid_argument("material keyword '" + key + "' needs a positive number, got '" +
                                  words[i] + "'");
    return value;
  }
}    // namespace

PeriMaterial parse_material(const std::vector<std::string> &words)
{
  if (words.empty()) throw std::invalid_argument("empty material line");
  PeriMaterial mat;
  mat.name = words[0];
  size_t i = 1;
  while (i < words.size()) {
    const std::string &key = words[i];
    if (key == "density") {
      mat.density = positive_number(words, i + 1, key);
      i += 2;
    } else if (key == "youngs") {
      mat.youngs = positive_number(words, i + 1, key);
      i += 2;
    } else if (key == "poisson") {
      mat.poisson = positive_number(words, i + 1, key);
      i += 2;
    } else if (key == "kic") {
      mat.kic = positive_number(words, i + 1, key);
      i += 2;
    } else if (key == "gc") {
      if (i + 1 >= words.size()) throw std::invalid_argument("material keyword 'gc' needs a law");
      const int n = GcLaw::nwords(words[i + 1]);
      if (n < 0 || i + 1 + n > words.size())
        mat.gc_law = GcLaw::parse(std::vector<std::string>(words.begin() + i + 1, words.end()));
      else
        mat.gc_law = GcLaw::parse(
            std::vector<std::string>(words.begin() + i + 1, words.begin() + i + 1 + n));
      mat.has_gc_law = true;
      i += 1 + n;
    } else {
      throw std::invalid_argument("unknown material keyword '" + key +
                                  "' (known: density youngs poisson kic gc)");
    }
  }
  if (mat.youngs <= 0.0)
    throw std::invalid_argument("material '" + mat.name + "' has no Young's modulus (youngs)");
  if (!mat.has_gc_law) {
    if (mat.kic <= 0.0)
      throw std::invalid_argument("material '" + mat.name + "' needs a gc law or a kic value");
    mat.gc_law = GcLaw::create(
        "constant", {gc_from_fracture_toughness(mat.kic, mat.youngs, mat.poisson, false)});
    mat.has_gc_law = true;
  }
  return mat;
}

}    // namespace PeriShpb
