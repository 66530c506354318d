// The energy account: held dofs and the work done through them.
#include <kolsky/dem/energy_account.h>

#include <gtest/gtest.h>

using namespace kolsky::dem;

TEST(DemEnergyAccount, HeldDofWorkIsTrapezoidalInTheForce)
{
  Particles p;
  p.add(0, 0, 1e-4, 2650, 1e-4);
  p.add(1e-3, 0, 1e-4, 2650, 1e-4);
  EnergyAccount a;
  p.fixity[1] = fix_x;
  p.vx[1]     = 2.0;
  a.update_held(p, 1, false);
  p.fx[1] = 3.0;
  a.add_held_work(p, 0.5); // the force at the start of the account is 0
  EXPECT_DOUBLE_EQ(a.held_work, -0.5 * (0.0 + 3.0) * 2.0 * 0.5);
  p.fx[1] = 5.0;
  a.add_held_work(p, 0.5);
  EXPECT_DOUBLE_EQ(a.held_work, -0.75 * 2.0 - 0.5 * (3.0 + 5.0) * 2.0 * 0.5);
  // released: no more held work
  p.fixity[1] = free_dofs;
  a.update_held(p, 1, true);
  const double w = a.held_work;
  a.add_held_work(p, 0.5);
  EXPECT_EQ(a.held_work, w);
}

TEST(DemEnergyAccount, RestartZeroesTheCountersAndReports)
{
  EnergyAccount a;
  a.slip = 1, a.local_damping = 2, a.viscous_damping = 3, a.broken = 4, a.held_work = 5;
  a.restart(7.0);
  EXPECT_TRUE(a.started);
  Energies e;
  e.kinetic_translational = 7.0;
  e.wall_work             = {0.5};
  a.report(e);
  EXPECT_EQ(e.slip_work + e.local_damping_work + e.viscous_damping_work + e.broken_bond_energy, 0.0);
  EXPECT_EQ(e.initial_energy, 7.0);
  EXPECT_DOUBLE_EQ(e.input_work(), 7.5);
  EXPECT_DOUBLE_EQ(e.residual(), 0.5);

  Particles p;
  p.add(0, 0, 1e-4, 2650, 1e-4);
  p.vx[0] = 2, p.omega[0] = 3;
  double kt = 0, kr = 0;
  kinetic_energy(p, BlockLoop{}, kt, kr);
  EXPECT_DOUBLE_EQ(kt, 0.5 * p.mass[0] * 4);
  EXPECT_DOUBLE_EQ(kr, 0.5 * p.inertia[0] * 9);
}
