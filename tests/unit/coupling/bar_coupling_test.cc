#include <kolsky/core/input_error.h>
#include <kolsky/coupling/bar_coupling.h>

#include "bonded_block.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace kolsky;

namespace
{
  /// A bonded square block of particles moving at v0 towards a bar face at
  /// x = 0, and a fem1d bar behind the face (free far end, so that nothing
  /// but the interface changes the momentum of bar plus block).
  struct Impact
  {
    fem::BarSettings bar_settings;
    std::unique_ptr<fem::Bar> bar;
    std::unique_ptr<dem::Model> model;
    std::size_t wall = 0;
    double v0 = 2.0;

    explicit Impact(fem::BarModel kind = fem::BarModel::fem1d)
    {
      bar_settings.name = "transmitted";
      bar_settings.model = kind;
      bar_settings.length = 0.1;
      bar_settings.diameter = 0.05;
      bar_settings.element_size = 2.5e-3;
      bar_settings.end_condition[0] = fem::EndCondition::free;
      bar_settings.end_condition[1] = fem::EndCondition::free;
      bar = std::make_unique<fem::Bar>(bar_settings);

      model = test_specimens::bonded_block(v0);
      dem::WallSpec face;
      face.a = {0.0, -0.025};
      face.b = {0.0, 0.025};
      face.drive = dem::WallDrive::external;
      face.modulus = 20e9;
      face.name = "transmitted face";
      wall = model->add_wall(face);
    }
  };

  /// Half the coupled stable step for the bar and the block at rest in
  /// their account, which starts here.
  double start(Impact &s, coupling::BarSpecimenCoupling &c)
  {
    const double dt = 0.5 * c.stable_time_step();
    s.bar->set_time_step(dt);
    s.bar->initialize(0.0);
    s.model->compute_forces();
    s.model->reset_energy_account();
    return dt;
  }

  /// Steps the coupling and returns the largest interface force [N].
  double run(coupling::BarSpecimenCoupling &c, double dt, int steps)
  {
    double largest_force = 0;
    for (int n = 0; n < steps; ++n)
      {
        c.step(dt);
        largest_force = std::max(largest_force, std::abs(c.interfaces()[0].force));
      }
    return largest_force;
  }
} // namespace

TEST(BarCoupling, MomentumIsConservedToRoundOffAndWorkAgrees)
{
  Impact s;
  coupling::BarSpecimenCoupling c(*s.model, {{s.bar.get(), 0, s.wall, "transmitted"}});
  const double dt = start(s, c);
  const double p0 = coupling::BarSpecimenCoupling::dem_momentum(*s.model);
  const double largest_force = run(c, dt, 4000);
  ASSERT_GT(largest_force, 100.0) << "the block never hit the bar";
  const double p_dem = coupling::BarSpecimenCoupling::dem_momentum(*s.model);
  const double p_bar = coupling::BarSpecimenCoupling::bar_momentum(*s.bar);
  EXPECT_NEAR(p_dem + p_bar, p0, 1e-12 * std::abs(p0));
  // Each side's momentum change is the impulse the interface gave it.
  EXPECT_NEAR(p_bar, c.interfaces()[0].impulse_on_bar, 1e-10 * std::abs(p0));
  EXPECT_NEAR(p_dem - p0, c.interfaces()[0].impulse_on_dem, 1e-10 * std::abs(p0));

  // The work through the interface: the bar's own account of its face
  // forces, its energy (kinetic + strain; no dashpots), and the DEM wall's
  // account of the work the particles did on it.
  const auto e = s.bar->energy();
  const double dem_side = -c.interfaces()[0].work_dem_side;
  ASSERT_GT(e.external_work, 0.0);
  EXPECT_NEAR(e.external_work, dem_side, 1e-3 * std::abs(dem_side));
  EXPECT_NEAR(e.total(), dem_side, 1e-3 * std::abs(dem_side));
  EXPECT_NEAR(c.interfaces()[0].work_bar_side, dem_side, 1e-3 * std::abs(dem_side));
}

TEST(BarCoupling, TwoDimensionalBarsConserveMomentumToo)
{
  for (const auto kind : {fem::BarModel::fem2d, fem::BarModel::axisymmetric})
    {
      Impact s(kind);
      coupling::BarSpecimenCoupling c(*s.model, {{s.bar.get(), 0, s.wall, "transmitted"}});
      const double dt = 0.5 * c.stable_time_step();
      s.bar->set_time_step(dt);
      s.bar->initialize(0.0);
      s.model->compute_forces();
      const double p0 = coupling::BarSpecimenCoupling::dem_momentum(*s.model);
      for (int n = 0; n < 2000; ++n)
        c.step(dt);
      const double p = coupling::BarSpecimenCoupling::dem_momentum(*s.model) +
                       coupling::BarSpecimenCoupling::bar_momentum(*s.bar);
      EXPECT_NEAR(p, p0, 1e-12 * std::abs(p0)) << fem::to_string(kind);
      const double dem_side = -c.interfaces()[0].work_dem_side;
      EXPECT_NEAR(s.bar->energy().external_work, dem_side, 1e-3 * std::abs(dem_side)) << fem::to_string(kind);
      // The wall moves with the face trace that spreads its force on the bar.
      EXPECT_NEAR(c.interfaces()[0].work_bar_side, s.bar->energy().external_work, 1e-3 * std::abs(dem_side))
        << fem::to_string(kind);
    }
}

TEST(BarCoupling, AStripFaceBendsUnderContactsThatSlideAcrossIt)
{
  // An off-axis block that slides along a frictionless fem2d face while it
  // presses it: its contacts cross the face's nodes, which a wall kept flat
  // at the contacts' centroid follows in jumps. The flexible face meets each
  // contact where the face is, so the work is one product on both sides and
  // the energy of bar plus block is conserved.
  Impact s(fem::BarModel::fem2d);
  const dem::WallSpec face = s.model->wall_spec(s.wall);
  s.model = test_specimens::bonded_block(s.v0, 0.012);
  for (std::size_t p = 0; p < s.model->particles().size(); ++p)
    s.model->particles().vy[p] = -20.0;
  s.wall = s.model->add_wall(face);
  coupling::BarSpecimenCoupling c(*s.model, {{s.bar.get(), 0, s.wall, "transmitted"}});
  const double dt = start(s, c);
  const double e0 = s.model->energies().initial_energy;
  const double px0 = coupling::BarSpecimenCoupling::dem_momentum(*s.model);
  const double largest_force = run(c, dt, 4000);
  ASSERT_GT(largest_force, 100.0) << "the block never hit the bar";
  const auto dem = s.model->energies();
  const double dem_now = dem.kinetic_translational + dem.kinetic_rotational + dem.strain_linear + dem.strain_bond;
  const auto bar = s.bar->energy();
  const double dem_side = -c.interfaces()[0].work_dem_side;
  ASSERT_GT(dem_side, 1e-3 * e0) << "the block gave the bar no energy";
  // The interface's work, seen by the wall, by the coupling and by the bar.
  EXPECT_NEAR(c.interfaces()[0].work_bar_side, dem_side, 1e-12 * e0);
  EXPECT_NEAR(bar.external_work, dem_side, 1e-9 * e0);
  // Energy and momentum of the whole, to the explicit step's O(dt^2).
  EXPECT_NEAR(dem_now + bar.total(), e0, 1e-4 * e0);
  const double px = coupling::BarSpecimenCoupling::dem_momentum(*s.model) +
                    coupling::BarSpecimenCoupling::bar_momentum(*s.bar);
  EXPECT_NEAR(px, px0, 1e-12 * std::abs(px0));
}

TEST(BarCoupling, RefusesAStepAboveTheCoupledLimit)
{
  Impact s;
  coupling::BarSpecimenCoupling c(*s.model, {{s.bar.get(), 0, s.wall, "transmitted"}});
  const double stable = c.stable_time_step();
  EXPECT_NO_THROW(c.check_time_step(stable));
  try
    {
      c.check_time_step(2 * stable);
      FAIL() << "no refusal";
    }
  catch (const core::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("above the stable step"), std::string::npos) << e.what();
    }
  // The interface bound: the face node's mass against the bar and the wall
  // contacts that fit across the face.
  const double m = s.bar->face_node_mass(0, 0);
  const double k = std::ceil(0.05 / (2 * 0.5e-3)) * 2 * 0.015 * 20e9;
  EXPECT_LE(stable, s.bar->settings().safety_factor * 2 / std::sqrt(s.bar->largest_eigenvalue() + k / m) * (1 + 1e-12));
}
