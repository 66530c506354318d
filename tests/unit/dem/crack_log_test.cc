// The crack log: orientation of the crack line, and a logged break.
#include <kolsky/dem/crack_log.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace kolsky::dem;

TEST(DemCrackLog, CrackLineIsPerpendicularToTheBondAxis)
{
  // a bond along x cracks along y: 90 deg from the x axis, 0 from the y axis
  EXPECT_NEAR(crack_angle(1, 0, 0.0), 90.0, 1e-12);
  EXPECT_NEAR(crack_angle(-1, 0, 0.0), 90.0, 1e-12);
  EXPECT_NEAR(crack_angle(1, 0, M_PI / 2), 0.0, 1e-12);
  EXPECT_NEAR(crack_angle(0, 1, 0.0), 0.0, 1e-12);
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(crack_angle(s, s, 0.0), 135.0, 1e-12);
  for (double a = 0; a < 7; a += 0.1)
    {
      const double v = crack_angle(std::cos(a), std::sin(a), 0.3);
      EXPECT_GE(v, 0.0);
      EXPECT_LT(v, 180.0);
    }
}

TEST(DemCrackLog, LogsAndClearsTheBreaksOfTheStep)
{
  const double R = 1e-4, t = 2e-4;
  Particles p;
  p.add(0, 0, R, 2650, t);
  p.add(2 * R + 1e-8, 0, R, 2650, t); // stretched 1e-8 m from its bonded gap
  Contacts c;
  c.resize(1);
  c.make_fresh(0, 0, 1, 1);
  c.state[0] = contact_was_bonded | contact_broke_now | contact_broke_shear;
  c.fs_bond[0] = 0.5;
  const std::vector<ClassCoefficients> coef{{1e9, 1, 0.5, 1e9, 1, 0.5}, {2e9, 1, 0.5, 2e9, 0.5, 0.5}};
  CrackLog log;
  double broken = 0.25;
  log.log_breaks(c, p, {1.0}, coef.data(), t, 1.0, 3e-6, 0.0, broken);
  ASSERT_EQ(log.records().size(), 1u);
  const CrackRecord &r = log.records()[0];
  const BondProperties b = bond_properties(c, p, coef[1], 0, t, 1.0);
  EXPECT_EQ(r.time, 3e-6);
  EXPECT_TRUE(r.transgranular);
  EXPECT_TRUE(r.shear);
  EXPECT_NEAR(r.x, R + 0.5e-8, 1e-15);
  EXPECT_NEAR(r.angle, 90.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.energy, bond_energy(b, b.kn * 1e-8, 0.5, 0.0));
  EXPECT_DOUBLE_EQ(broken, 0.25 + r.energy);
  EXPECT_EQ(c.state[0], contact_was_bonded);
  EXPECT_EQ(c.fs_bond[0], 0.0);
  // blocks without breaks are skipped, marks already cleared are not logged twice
  log.log_breaks(c, p, {1.0}, coef.data(), t, 1.0, 4e-6, 0.0, broken);
  EXPECT_EQ(log.records().size(), 1u);
}
