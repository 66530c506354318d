#include <kolsky/analysis/equilibrium.h>
#include <kolsky/analysis/fragments.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace kolsky::analysis;

namespace
{
  // Face forces rising to a peak at sample 5, the two faces agreeing except
  // at sample 2 (10 % apart) and sample 7 (after the peak).
  struct Record
  {
    std::vector<double> time{-1, 0, 1, 2, 3, 4, 5, 6, 7};
    std::vector<double> a{1, 2, 4.2, 6, 8, 10, 9, 8, 7};
    std::vector<double> b{1, 2, 3.8, 6, 8, 10, 9, 8, 5};
  };
} // namespace

TEST(Equilibrium, KeepsTheSamplesWhoseFacesAgreeWithinTheLimits)
{
  const Record r;
  EquilibriumLimits limits;
  limits.tolerance = 0.05;
  EXPECT_EQ(equilibrium_samples(r.time, r.a, r.b, limits), (std::vector<std::size_t>{0, 1, 3, 4, 5, 6, 7}));
  limits.from = 0;
  limits.until = 4;
  limits.scale = 0.5; // a load of (a + b) / 2
  limits.low = 2;
  EXPECT_EQ(equilibrium_samples(r.time, r.a, r.b, limits), (std::vector<std::size_t>{1, 3, 4, 5}));
  limits.high = 7;
  EXPECT_EQ(equilibrium_samples(r.time, r.a, r.b, limits), (std::vector<std::size_t>{1, 3}));
}

TEST(Equilibrium, AZeroForceSumIsNeverInEquilibrium)
{
  EXPECT_TRUE(equilibrium_samples({0.0}, {0.0}, {0.0}, EquilibriumLimits{}).empty());
}

TEST(Equilibrium, PeakForceSumIsTheFirstLargestUpToTheTimeGiven)
{
  const Record r;
  const ForcePeak all = peak_force_sum(r.time, r.a, r.b, INFINITY);
  EXPECT_TRUE(all.found);
  EXPECT_EQ(all.index, 5u);
  EXPECT_EQ(all.force_sum, 20.0);
  const ForcePeak early = peak_force_sum(r.time, r.a, r.b, 2.5);
  EXPECT_EQ(early.index, 3u);
  EXPECT_FALSE(peak_force_sum(r.time, r.a, r.b, -2).found);
}

TEST(Fragments, OfPlainModelArraysJoinTheBondedContactsOnly)
{
  // Three particles: 0-1 bonded, 1-2 a contact without a bond.
  const std::vector<double> radius{1, 1, 2};
  const std::vector<std::uint32_t> i{0, 1}, j{1, 2};
  const std::vector<std::uint8_t> state{0x3, 0x1};
  const Fragments f = find_fragments(radius, 0.5, i, j, state, 0x2);
  ASSERT_EQ(f.size.size(), 2u);
  EXPECT_DOUBLE_EQ(f.size[0], M_PI * 4 * 0.5);
  EXPECT_DOUBLE_EQ(f.size[1], M_PI * 2 * 0.5);
  EXPECT_EQ(f.fragment_of[0], f.fragment_of[1]);
  EXPECT_NE(f.fragment_of[0], f.fragment_of[2]);
}
