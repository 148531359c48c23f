/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: fragment statistics of a broken peridynamic body (no LAMMPS dependency)

   compute peri/fragments labels every particle with its fragment (the smallest particle
   ID of its connected set of intact bonds) and sums mass and particle count per label on
   each MPI rank. These functions turn such partial sums into the fragment statistics.
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_PERI_FRAGMENTS_H
#define PERI_SHPB_PERI_FRAGMENTS_H

#include <cstdint>
#include <vector>

namespace PeriShpb {

// one fragment, or part of one: pieces with the same label belong to the same fragment
struct FragmentPiece {
  int64_t label = 0;    // fragment ID
  double mass = 0.0;
  int64_t count = 0;    // particles
};

struct FragmentStats {
  int64_t nfragments = 0;
  int64_t nlarge = 0;       // fragments with mass share > the large threshold
  int64_t nisolated = 0;    // single-particle fragments
  double total_mass = 0.0;
  double largest_share = 0.0;    // mass share of the largest fragment
  double second_share = 0.0;     // mass share of the second largest (0 if fewer than two)
  double large_share = 0.0;      // mass share of all large fragments together
};

// Merges pieces of equal label into whole fragments, ordered by mass (largest first; equal
// masses by label). Throws std::invalid_argument for a negative mass or count.
std::vector<FragmentPiece> merge_fragments(std::vector<FragmentPiece> pieces);

// Statistics of whole fragments (as merge_fragments returns them, in any order). A fragment
// is large if its share of the total mass is strictly more than large_threshold, which must
// lie in [0, 1) (std::invalid_argument otherwise). Zero total mass gives zero shares and no
// large fragment.
FragmentStats fragment_statistics(const std::vector<FragmentPiece> &fragments,
                                  double large_threshold);

}    // namespace PeriShpb

#endif
