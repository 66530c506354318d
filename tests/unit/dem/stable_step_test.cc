// The stable step of two bonded disks and of a disk on a wall.
#include <kolsky/dem/stable_step.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace kolsky::dem;

TEST(DemStableStep, TwoBondedDisksAndTheLimiter)
{
  const double R = 1e-4, t = 2e-4;
  Particles p;
  p.add(0, 0, R, 2650, t);
  p.add(2 * R, 0, R, 2650, t);
  Contacts c;
  c.resize(1);
  c.make_fresh(0, 0, 1, 1);
  c.state[0] = contact_bonded;
  const std::vector<ClassCoefficients> coef{{1e9, 1, 0.5, 1e9, 1, 0.5}, {3e9, 0.5, 0.5, 5e9, 0.25, 0.5}};
  Walls walls;
  const StepLimitInput in{p, c, coef.data(), 2, walls, t, 1.0};
  const StepLimit l = stable_step_limit(in);
  const BondProperties b = bond_properties(c, p, coef[1], 0, t, 1.0);
  const double kn = pfc_normal_stiffness(3e9, R, R, t), ks = 0.5 * kn;
  const double dt_t = std::sqrt(p.mass[0] / (kn + ks + b.kn + b.ks));
  const double dt_r = std::sqrt(p.inertia[0] / ((ks + b.ks) * R * R + b.krot));
  EXPECT_DOUBLE_EQ(l.dt, std::min(dt_t, dt_r));
  EXPECT_EQ(l.rotational, dt_r < dt_t);
  EXPECT_EQ(l.limiting_class, 1);
  const std::string s = describe_step_limit(l, in, {"IG", "quartz"});
  EXPECT_NE(s.find("TG (quartz) contacts"), std::string::npos) << s;
}

TEST(DemStableStep, WallContactsCountAndNoContactGivesNoLimit)
{
  const double R = 1e-4, t = 2e-4;
  Particles p;
  p.add(0, R, R, 2650, t);
  Contacts c;
  Walls walls;
  const std::vector<ClassCoefficients> coef{{1e9, 1, 0.5, 1e9, 1, 0.5}};
  StepLimitInput in{p, c, coef.data(), 1, walls, t, 1.0};
  EXPECT_FALSE(std::isfinite(stable_step_limit(in).dt));
  EXPECT_EQ(describe_step_limit(stable_step_limit(in), in, {"IG"}), "no particle has a contact");
  WallSpec spec;
  spec.a = {-1e-3, 0}, spec.b = {1e-3, 0}, spec.modulus = 4e9, spec.name = "platen";
  walls.add(spec);
  walls.find_candidates(p, 0.2 * R);
  const StepLimit l = stable_step_limit(in);
  const double kn   = pfc_normal_stiffness(4e9, R, 0.0, t);
  EXPECT_DOUBLE_EQ(l.dt, std::min(std::sqrt(p.mass[0] / (2 * kn)), std::sqrt(p.inertia[0] / (kn * R * R))));
  EXPECT_EQ(l.limiting_class, -1);
  EXPECT_NE(describe_step_limit(l, in, {"IG"}).find("wall 'platen'"), std::string::npos);
}
