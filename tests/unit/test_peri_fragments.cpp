// Unit tests of the fragment statistics (no LAMMPS): merging per-rank partial sums by label,
// counts of large and isolated fragments, and the mass shares.
#include "peri_fragments.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

using namespace PeriShpb;

namespace {

FragmentPiece piece(int64_t label, double mass, int64_t count)
{
  FragmentPiece p;
  p.label = label;
  p.mass = mass;
  p.count = count;
  return p;
}

}    // namespace

TEST(PeriFragments, MergeSumsPiecesOfOneLabelFromSeveralRanks)
{
  // fragment 1 split over three ranks, fragment 7 over two, fragment 4 on one
  const auto merged = merge_fragments({piece(7, 2.0, 2), piece(1, 3.0, 3), piece(4, 0.5, 1),
                                       piece(1, 4.0, 4), piece(7, 1.0, 1), piece(1, 1.0, 1)});
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_EQ(merged[0].label, 1);
  EXPECT_DOUBLE_EQ(merged[0].mass, 8.0);
  EXPECT_EQ(merged[0].count, 8);
  EXPECT_EQ(merged[1].label, 7);
  EXPECT_DOUBLE_EQ(merged[1].mass, 3.0);
  EXPECT_EQ(merged[1].count, 3);
  EXPECT_EQ(merged[2].label, 4);
  EXPECT_EQ(merged[2].count, 1);
}

TEST(PeriFragments, MergeOrdersEqualMassesByLabel)
{
  const auto merged = merge_fragments({piece(9, 1.0, 1), piece(3, 1.0, 1), piece(5, 2.0, 2)});
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_EQ(merged[0].label, 5);
  EXPECT_EQ(merged[1].label, 3);
  EXPECT_EQ(merged[2].label, 9);
}

TEST(PeriFragments, IntactBodyIsOneLargeFragment)
{
  const auto s = fragment_statistics(merge_fragments({piece(1, 10.0, 100)}), 0.05);
  EXPECT_EQ(s.nfragments, 1);
  EXPECT_EQ(s.nlarge, 1);
  EXPECT_EQ(s.nisolated, 0);
  EXPECT_DOUBLE_EQ(s.total_mass, 10.0);
  EXPECT_DOUBLE_EQ(s.largest_share, 1.0);
  EXPECT_DOUBLE_EQ(s.second_share, 0.0);
  EXPECT_DOUBLE_EQ(s.large_share, 1.0);
}

TEST(PeriFragments, BodyWithLooseParticles)
{
  // a body of 96 particles and 4 loose ones of the same mass
  std::vector<FragmentPiece> pieces = {piece(1, 96.0, 96)};
  for (int k = 0; k < 4; k++) pieces.push_back(piece(200 + k, 1.0, 1));
  const auto s = fragment_statistics(merge_fragments(pieces), 0.05);
  EXPECT_EQ(s.nfragments, 5);
  EXPECT_EQ(s.nlarge, 1);
  EXPECT_EQ(s.nisolated, 4);
  EXPECT_DOUBLE_EQ(s.largest_share, 0.96);
  EXPECT_DOUBLE_EQ(s.second_share, 0.01);
  EXPECT_DOUBLE_EQ(s.large_share, 0.96);
}

TEST(PeriFragments, ThresholdIsStrict)
{
  // shares 0.5, 0.25, 0.25: with threshold 0.25 only the first is large
  const auto f = merge_fragments({piece(1, 2.0, 2), piece(3, 1.0, 2), piece(5, 1.0, 2)});
  auto s = fragment_statistics(f, 0.25);
  EXPECT_EQ(s.nlarge, 1);
  EXPECT_DOUBLE_EQ(s.large_share, 0.5);
  EXPECT_DOUBLE_EQ(s.second_share, 0.25);
  s = fragment_statistics(f, 0.2);
  EXPECT_EQ(s.nlarge, 3);
  EXPECT_DOUBLE_EQ(s.large_share, 1.0);
  s = fragment_statistics(f, 0.0);
  EXPECT_EQ(s.nlarge, 3);
  EXPECT_EQ(s.nisolated, 0);
}

TEST(PeriFragments, TwoEqualHalves)
{
  const auto s =
      fragment_statistics(merge_fragments({piece(1, 5.0, 50), piece(51, 5.0, 50)}), 0.05);
  EXPECT_EQ(s.nfragments, 2);
  EXPECT_EQ(s.nlarge, 2);
  EXPECT_DOUBLE_EQ(s.largest_share, 0.5);
  EXPECT_DOUBLE_EQ(s.second_share, 0.5);
  EXPECT_DOUBLE_EQ(s.large_share, 1.0);
}

TEST(PeriFragments, NoParticlesOrNoMass)
{
  auto s = fragment_statistics({}, 0.05);
  EXPECT_EQ(s.nfragments, 0);
  EXPECT_EQ(s.nlarge, 0);
  EXPECT_DOUBLE_EQ(s.largest_share, 0.0);
  s = fragment_statistics(merge_fragments({piece(1, 0.0, 1), piece(2, 0.0, 1)}), 0.05);
  EXPECT_EQ(s.nfragments, 2);
  EXPECT_EQ(s.nisolated, 2);
  EXPECT_EQ(s.nlarge, 0);
  EXPECT_DOUBLE_EQ(s.large_share, 0.0);
}

TEST(PeriFragments, RejectsBadInput)
{
  EXPECT_THROW(fragment_statistics({}, 1.0), std::invalid_argument);
  EXPECT_THROW(fragment_statistics({}, -0.1), std::invalid_argument);
  EXPECT_THROW(merge_fragments({piece(1, -1.0, 1)}), std::invalid_argument);
  EXPECT_THROW(merge_fragments({piece(1, 1.0, -1)}), std::invalid_argument);
}
