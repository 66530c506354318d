// Walls: candidates within reach, the contact force of the PFC rule, and
// the work a moving wall does.
#include <kolsky/dem/contact_law.h>
#include <kolsky/dem/walls.h>

#include <gtest/gtest.h>

using namespace kolsky::dem;

TEST(DemWalls, PressedParticleFeelsThePfcStiffness)
{
  const double R = 1e-4, t = 2e-4, E = 10e9, overlap = 1e-7;
  Particles p;
  p.add(0.0, R - overlap, R, 2650, t); // on the wall y = 0, overlapping it
  p.add(0.0, 1e-2, R, 2650, t);        // far away
  Walls walls;
  WallSpec spec;
  spec.a = {-1e-3, 0}, spec.b = {1e-3, 0}, spec.modulus = E;
  const std::size_t w = walls.add(spec);
  walls.find_candidates(p, 0.2 * R);
  ASSERT_EQ(walls.candidate_count(), 1u);
  EXPECT_EQ(walls.candidate_particle(0), 0u);
  double slip = 0, visc = 0;
  walls.compute_forces(p, 0.0, t, 0.0, slip, visc);
  const double kn = pfc_normal_stiffness(E, R, 0.0, t);
  EXPECT_NEAR(kn, pfc_wall_stiffness(E, t), 1e-12 * kn);
  EXPECT_NEAR(p.fy[0], kn * overlap, 1e-9 * kn * overlap);
  EXPECT_NEAR(walls.force(w).y, -kn * overlap, 1e-9 * kn * overlap);
  EXPECT_EQ(walls.contact_count(w), 1u);
  double strain = 0;
  walls.add_strain_energy(p, t, strain);
  EXPECT_NEAR(strain, 0.5 * kn * overlap * overlap, 1e-9 * strain);
  EXPECT_EQ(slip, 0.0);
}

TEST(DemWalls, WorkIsForceTimesDisplacement)
{
  const double R = 1e-4, t = 2e-4;
  Particles p;
  p.add(0.0, R - 1e-7, R, 2650, t);
  p.fixity[0] = fix_all; // the particle stays where it is
  Walls walls;
  WallSpec spec;
  spec.a = {-1e-3, 0}, spec.b = {1e-3, 0};
  walls.add(spec);
  walls.find_candidates(p, 0.2 * R);
  double slip = 0, visc = 0;
  walls.compute_forces(p, 0.0, t, 0.0, slip, visc);
  const double f0 = -walls.force(0).y;
  walls.set_velocity(0, {0.0, 1e-3});
  walls.advance_prescribed(1e-5); // 1e-8 m closer
  EXPECT_NEAR(walls.max_travel(), 1e-8, 1e-20);
  p.fx[0] = p.fy[0] = p.moment[0] = 0;
  walls.compute_forces(p, 1e-5, t, 0.0, slip, visc);
  const double f1 = -walls.force(0).y;
  EXPECT_GT(f1, f0);
  EXPECT_NEAR(walls.work(0), 0.5 * (f0 + f1) * 1e-8, 1e-9 * f1 * 1e-8);
  walls.reset_work();
  EXPECT_EQ(walls.work(0), 0.0);
}
