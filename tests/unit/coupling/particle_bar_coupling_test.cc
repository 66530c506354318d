// A bonded block of DEM particles hits the end column of a particle bar:
// momentum crosses the interface exactly, and the work on both sides plus
// the contacts' own energy closes.
#include <kolsky/core/input_error.h>
#include <kolsky/coupling/particle_bar_coupling.h>

#include "bonded_block.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace kolsky;

namespace
{
  struct ParticleImpact
  {
    std::unique_ptr<dem::ParticleBar> bar;
    std::unique_ptr<dem::Model> model;
    double v0 = 2.0;

    ParticleImpact()
    {
      dem::ParticleBarSettings b;
      b.name = "transmitted";
      b.length = 0.05;
      b.width = 0.01;
      b.thickness = 0.015;
      b.radius = 2.5e-4;
      b.far_end_dashpot = false;
      bar = std::make_unique<dem::ParticleBar>(b);

      // off the bar's rows by 0.1 mm, so that contacts are oblique
      model = test_specimens::bonded_block(v0, 0.1e-3);
    }

    double dem_momentum() const
    {
      double s = 0;
      const auto &p = model->particles();
      for (std::size_t q = 0; q < p.size(); ++q)
        s += p.mass[q] * p.vx[q];
      return s;
    }
    double bar_momentum() const
    {
      double s = 0;
      for (std::size_t q = 0; q < bar->particle_count(); ++q)
        s += bar->particle_mass() * bar->velocity(q)[0];
      return s;
    }
  };
} // namespace

TEST(ParticleBarCoupling, MomentumCrossesExactlyAndTheWorkCloses)
{
  ParticleImpact s;
  coupling::InterfaceContactLaw law;
  law.friction = 0.3; // some slip, so that its account is checked too
  coupling::ParticleBarSpecimenCoupling c(*s.model, {{s.bar.get(), 0, {0.0, 0.0}, "transmitted"}}, law);
  const double dt = 0.9 * c.stable_time_step();
  s.bar->set_time_step(std::min(dt, s.bar->stable_time_step()));
  s.bar->set_time_step_unchecked(dt);
  s.bar->initialize(0.0);
  s.model->compute_forces();
  s.model->reset_energy_account();
  const double p0 = s.dem_momentum();
  double largest_force = 0;
  std::size_t largest_contacts = 0;
  for (int n = 0; n < 3000; ++n)
    {
      c.step(dt);
      largest_force = std::max(largest_force, std::abs(c.interfaces()[0].force));
      largest_contacts = std::max(largest_contacts, c.contact_count(0));
    }
  ASSERT_GT(largest_force, 100.0) << "the block never hit the bar";
  EXPECT_GE(largest_contacts, 8u); // the block's face column against the bar's end disks
  const double p_dem = s.dem_momentum(), p_bar = s.bar_momentum();
  EXPECT_NEAR(p_dem + p_bar, p0, 1e-12 * std::abs(p0));
  EXPECT_GT(p_bar, 0.1 * p0);

  // work on the bar + work on the block + the contacts' strain and slip = 0
  const coupling::InterfaceRecord &r = c.interfaces()[0];
  const coupling::InterfaceEnergy ie = c.interface_energy(0);
  ASSERT_GT(r.work_bar_side, 0.0);
  EXPECT_NEAR(r.work_bar_side + r.work_dem_side + ie.strain + ie.slip, 0.0, 1e-3 * r.work_bar_side);
  EXPECT_GT(ie.slip, 0.0);
  // the bar's own account of its end forces is the same work
  const dem::ParticleBarEnergy e = s.bar->energy();
  EXPECT_NEAR(e.external_work, r.work_bar_side, 1e-9 * r.work_bar_side);
  EXPECT_NEAR(e.total(), e.external_work, 1e-3 * e.external_work);
  // the block's account closes with the coupling's work as its input (to
  // its own O(dt^2) accuracy, as without the coupling)
  const dem::Energies d = s.model->energies();
  EXPECT_NEAR(d.external_work, r.work_dem_side, 1e-12 * std::abs(r.work_dem_side));
  EXPECT_LT(std::abs(d.residual()), 1e-3 * d.initial_energy);
  EXPECT_GT(std::abs(d.residual() - d.external_work), 0.3 * d.initial_energy); // without it, no closure
}

TEST(ParticleBarCoupling, RefusesAStepAboveTheCoupledLimit)
{
  ParticleImpact s;
  coupling::ParticleBarSpecimenCoupling c(*s.model, {{s.bar.get(), 0, {0.0, 0.0}, "transmitted"}}, {});
  const double stable = c.stable_time_step();
  EXPECT_LE(stable, s.bar->stable_time_step());
  EXPECT_LE(stable, s.model->stable_time_step());
  EXPECT_NO_THROW(c.check_time_step(stable));
  EXPECT_THROW(c.check_time_step(1.01 * stable), core::InputError);
}
