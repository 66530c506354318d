// Walls: candidates within reach, the contact force of the PFC rule, and
// the work a moving wall does.
#include <kolsky/dem/contact_law.h>
#include <kolsky/dem/walls.h>

#include <gtest/gtest.h>

#include <cmath>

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

namespace
{
  /// A flexible wall along y = 0 from x = -1 mm to 1 mm whose points move
  /// along +y, with stations at x = -0.5 mm and 0.5 mm.
  std::size_t flexible_floor(Walls &walls, double modulus)
  {
    WallSpec spec;
    spec.a = {-1e-3, 0}, spec.b = {1e-3, 0}, spec.modulus = modulus, spec.drive = WallDrive::external;
    const std::size_t w = walls.add(spec);
    walls.set_profile(w, {0.5e-3, 1.5e-3}, {0.0, 1.0});
    return w;
  }
} // namespace

TEST(DemWalls, AFlexibleWallMeetsEachParticleWhereItsProfilePutsIt)
{
  const double R = 1e-4, t = 2e-4, E = 10e9, overlap = 1e-7;
  Particles p;
  p.add(0.0, R - overlap, R, 2650, t);    // midway between the stations
  p.add(0.8e-3, R - overlap, R, 2650, t); // past the last station: the flat end
  Walls walls;
  const std::size_t w = flexible_floor(walls, E);
  const double u0 = 2e-8, u1 = 6e-8;
  walls.set_profile_state(w, {u0, u1}, {0.0, 0.0});
  EXPECT_NEAR(walls.max_travel(), u1, 1e-20);
  walls.find_candidates(p, 0.2 * R);
  ASSERT_EQ(walls.candidate_count(), 2u);
  double slip = 0, visc = 0;
  walls.compute_forces(p, 0.0, t, 0.0, slip, visc);
  const double kn = pfc_normal_stiffness(E, R, 0.0, t);
  // The wall is the polyline through the stations' displaced points: the
  // first particle touches the tilted piece between them at the foot of its
  // normal, which the tilt (slope 4e-5) moves off x = 0 by R times the slope.
  const double ex = 1e-3, ey = u1 - u0, y0 = R - overlap;
  const double lambda = ((0.0 + 0.5e-3) * ex + (y0 - u0) * ey) / (ex * ex + ey * ey);
  const double foot_x = -0.5e-3 + lambda * ex, foot_y = u0 + lambda * ey;
  const double f0 = kn * (R - std::hypot(0.0 - foot_x, y0 - foot_y)), f1 = kn * (overlap + u1);
  EXPECT_GT(lambda, 0.5); // the foot moved toward the higher station
  EXPECT_NEAR(p.fy[0] * ex - p.fx[0] * ey, f0 * std::hypot(ex, ey), 1e-9 * f0 * ex); // along the piece's normal
  EXPECT_NEAR(std::hypot(p.fx[0], p.fy[0]), f0, 1e-9 * f0);
  EXPECT_NEAR(p.fy[1], f1, 1e-12 * f1);
  // The force on the wall goes to the stations beside each contact with the
  // linear weights that placed it, and all of it to the end station past it.
  const auto &station_force = walls.profile_forces(w);
  const double along0 = -p.fy[0];
  EXPECT_NEAR(station_force[0], (1 - lambda) * along0, 1e-12 * f0);
  EXPECT_NEAR(station_force[1], lambda * along0 - f1, 1e-12 * f1);
  EXPECT_NEAR(station_force[0] + station_force[1], walls.force(w).y, 1e-12 * f1);
  WallPoint point = walls.contact_point(w, {0.0, y0});
  EXPECT_NEAR(point.at.y, foot_y, 1e-12 * u1);
  EXPECT_EQ(point.station[0], 0u);
  EXPECT_EQ(point.station[1], 1u);
}

TEST(DemWalls, AFlexibleWallsWorkIsTheEnergyItsContactsStore)
{
  // Two fixed particles and a wall that bends under them: every joule the
  // wall's stations do goes into the contact springs (no slip, no damping),
  // and the trapezoid of a force linear in the stations' motion is exact.
  const double R = 1e-4, t = 2e-4;
  Particles p;
  p.add(-0.2e-3, R + 1e-8, R, 2650, t); // not yet touching
  p.add(0.9e-3, R - 2e-8, R, 2650, t);  // on the flat end
  p.fixity[0] = p.fixity[1] = fix_all;
  Walls walls;
  const std::size_t w = flexible_floor(walls, 10e9);
  walls.find_candidates(p, 0.5 * R);
  double slip = 0, visc = 0;
  walls.compute_forces(p, 0.0, t, 0.0, slip, visc);
  double strain0 = 0;
  walls.add_strain_energy(p, t, strain0);
  for (int n = 1; n <= 200; ++n)
    {
      // the stations move at different rates, and the first contact closes
      const double s = n / 200.0;
      walls.set_profile_state(w, {1e-7 * s, 3e-8 * s}, {0.0, 0.0});
      p.fx[0] = p.fy[0] = p.moment[0] = p.fx[1] = p.fy[1] = p.moment[1] = 0;
      walls.compute_forces(p, 1e-9, t, 0.0, slip, visc);
    }
  double strain = 0;
  walls.add_strain_energy(p, t, strain);
  ASSERT_GT(strain, 2 * strain0);
  ASSERT_EQ(walls.contact_count(w), 2u);
  // the contact that closes mid-way adds an O(step^2) share of its force jump
  EXPECT_NEAR(walls.work(0), strain - strain0, 2e-4 * strain);
  EXPECT_EQ(slip, 0.0);
}

TEST(DemWalls, AFlexibleWallRefusesStationsOutsideIt)
{
  Walls walls;
  WallSpec spec;
  spec.a = {0, 0}, spec.b = {1e-3, 0}, spec.drive = WallDrive::external;
  const std::size_t w = walls.add(spec);
  EXPECT_THROW(walls.set_profile(w, {0.5e-3}, {0, 1}), std::invalid_argument);
  EXPECT_THROW(walls.set_profile(w, {0.5e-3, 2e-3}, {0, 1}), std::invalid_argument);
  EXPECT_THROW(walls.set_profile(w, {0.6e-3, 0.5e-3}, {0, 1}), std::invalid_argument);
  EXPECT_THROW(walls.set_profile(w, {0, 1e-3}, {0, 0}), std::invalid_argument);
  walls.set_profile(w, {0, 1e-3}, {0, 1});
  EXPECT_THROW(walls.set_profile_state(w, {0.0}, {0.0}), std::invalid_argument);
  WallSpec platen = spec;
  platen.drive = WallDrive::prescribed;
  EXPECT_THROW(walls.set_profile(walls.add(platen), {0, 1e-3}, {0, 1}), std::logic_error);
}
