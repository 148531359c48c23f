/* ----------------------------------------------------------------------
   PERI-SHPB: fragment statistics of a broken peridynamic body (no LAMMPS dependency)
------------------------------------------------------------------------- */

#include "peri_fragments.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace PeriShpb {

std::vector<FragmentPiece> merge_fragments(std::vector<FragmentPiece> pieces)
{
  for (const auto &p : pieces)
    if (!(p.mass >= 0.0) || p.count < 0)
      throw std::invalid_argument("fragment " + std::to_string(p.label) +
                                  " has a negative (or NaN) mass or particle count");
  std::sort(pieces.begin(), pieces.end(), [](const FragmentPiece &a, const FragmentPiece &b) {
    return a.label < b.label;
  });
  std::vector<FragmentPiece> out;
  for (const auto &p : pieces) {
    if (!out.empty() && out.back().label == p.label) {
      out.back().mass += p.mass;
      out.back().count += p.count;
    } else {
      out.push_back(p);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const FragmentPiece &a, const FragmentPiece &b) {
    return a.mass > b.mass;
  });
  return out;
}

FragmentStats fragment_statistics(const std::vector<FragmentPiece> &fragments,
                                  double large_threshold)
{
  if (!(large_threshold >= 0.0 && large_threshold < 1.0))
    throw std::invalid_argument("the large-fragment threshold must lie in [0, 1), got " +
                                std::to_string(large_threshold));
  FragmentStats s;
  s.nfragments = (int64_t) fragments.size();
  double first = 0.0, second = 0.0;
  for (const auto &f : fragments) {
    s.total_mass += f.mass;
    if (f.count == 1) s.nisolated++;
    if (f.mass > first) {
      second = first;
      first = f.mass;
    } else if (f.mass > second) {
      second = f.mass;
    }
  }
  if (fragments.size() < 2) second = 0.0;
  if (s.total_mass <= 0.0) return s;
  s.largest_share = first / s.total_mass;
  s.second_share = second / s.total_mass;
  double large_mass = 0.0;
  for (const auto &f : fragments) {
    if (f.mass / s.total_mass > large_threshold) {
      s.nlarge++;
      large_mass += f.mass;
    }
  }
  s.large_share = large_mass / s.total_mass;
  return s;
}

}    // namespace PeriShpb
