#include <kolsky/core/input_error.h>
#include <kolsky/fem/bar.h>
#include <kolsky/fem/striker.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace kolsky::fem;

namespace
{
  BarSettings rod(double length, double h, unsigned p = 1)
  {
    BarSettings s;
    s.name = "test rod";
    s.model = BarModel::fem1d;
    s.length = length;
    s.element_size = h;
    s.degree = p;
    return s;
  }

  // Relative L2 error of the gauge displacement against d'Alembert,
  // u(x, t) = (c0 / E) ∫σ(s) ds up to t - x/c0, over `steps` steps.
  double dalembert_error(double h, double courant, double x, unsigned steps, double *peak = nullptr)
  {
    Bar bar(rod(1.5, h));
    const auto pulse = std::shared_ptr<const Pulse>(make_smooth_ramp(100e6, 50e-6, 0.0, 50e-6, 10e-6));
    bar.set_pulse(0, pulse);
    const unsigned g = bar.add_gauge("A", x);
    const double c = bar.c0(), E = bar.settings().youngs_modulus;
    if (courant < 1.0)
      bar.set_time_step(courant * h / c);
    else
      bar.set_time_step_unchecked(courant * h / c); // exactly the stability limit
    bar.initialize();
    double e2 = 0.0, r2 = 0.0, emax = 0.0, rmax = 0.0;
    for (unsigned n = 0; n < steps; ++n)
    {
      bar.step();
      const double exact = c / E * pulse->integral(bar.time() - x / c);
      const double d = bar.gauge_displacement(g) - exact;
      e2 += d * d;
      r2 += exact * exact;
      emax = std::max(emax, std::abs(d));
      rmax = std::max(rmax, std::abs(exact));
    }
    if (peak)
      *peak = emax / rmax;
    return std::sqrt(e2 / r2);
  }
} // namespace

TEST(Bar, LanczosFindsTheLargestEigenvalueOfTheLumpedRod)
{
  // free-free chain with half masses at the ends: λmax = 4 c0² / h² exactly
  Bar bar(rod(1.0, 0.01));
  const double h = bar.cell_size()[0], c = bar.c0();
  EXPECT_NEAR(bar.largest_eigenvalue() / (4 * c * c / (h * h)), 1.0, 1e-6);
  EXPECT_NEAR(bar.critical_time_step(), h / c, 1e-6 * h / c);
}

TEST(Bar, RefusesAnUnstableTimeStep)
{
  Bar bar(rod(1.0, 0.01, 2));
  const double stable = bar.stable_time_step();
  EXPECT_NO_THROW(bar.set_time_step(stable));
  try
  {
    bar.set_time_step(1.01 * stable);
    FAIL() << "an unstable dt was accepted";
  }
  catch (const kolsky::core::InputError &e)
  {
    const std::string m = e.what();
    EXPECT_NE(m.find("bar 'test rod'"), std::string::npos) << m;
    EXPECT_NE(m.find("stable step"), std::string::npos) << m;
    std::ostringstream want;
    want.precision(6);
    want << 1.01 * stable;
    EXPECT_NE(m.find(want.str()), std::string::npos) << m;
  }
}

TEST(Bar, LinearRodAtCourantOneIsExact)
{
  // p = 1, lumped mass, dt = h / c0: the discrete recursion is d'Alembert's
  // (the load enters as its mean over [t - dt, t + dt])
  double peak = 0.0;
  const double err = dalembert_error(2.5e-3, 1.0, 0.75, 850, &peak);
  EXPECT_LT(err, 1e-10);
  EXPECT_LT(peak, 1e-10);
}

TEST(Bar, ErrorConvergesAtSecondOrderInH)
{
  // fixed Courant number 0.5: the error is second order in h (and dt ∝ h)
  std::vector<double> errors;
  for (double h : {10e-3, 5e-3, 2.5e-3})
  {
    const double c = std::sqrt(210e9 / 7800.0);
    const unsigned steps = unsigned(std::lround((0.75 + 0.6) / c / (0.5 * h / c)));
    errors.push_back(dalembert_error(h, 0.5, 0.75, steps));
  }
  for (unsigned i = 1; i < errors.size(); ++i)
  {
    const double rate = std::log2(errors[i - 1] / errors[i]);
    EXPECT_NEAR(rate, 2.0, 0.2) << "h ratio 2, errors " << errors[i - 1] << " " << errors[i];
  }
  EXPECT_LT(errors.back(), 1e-3);
}

TEST(Bar, FreeBarConservesEnergy)
{
  BarSettings s = rod(2.0, 0.01);
  s.end_condition[0] = s.end_condition[1] = EndCondition::free;
  Bar bar(s);
  // a Gaussian displacement at rest splits into two pulses that reflect off the free ends
  for (unsigned i = 0; i < bar.n_dofs(); ++i)
  {
    const double x = bar.dof_point(i)[0] - 1.0;
    bar.displacement()[i] = 1e-5 * std::exp(-x * x / (2 * 0.2 * 0.2));
  }
  // small dt: the physical energy of Verlet wobbles by O((ω dt)²)
  bar.set_time_step(0.025 * bar.cell_size()[0] / bar.c0());
  bar.initialize();
  const double e0 = bar.energy().total(), s0 = bar.shadow_energy();
  double worst = 0.0, worst_shadow = 0.0;
  for (unsigned n = 0; n < 10000; ++n)
  {
    bar.step();
    if (n % 10 == 0)
    {
      worst = std::max(worst, std::abs(bar.energy().total() - e0) / e0);
      worst_shadow = std::max(worst_shadow, std::abs(bar.shadow_energy() - s0) / s0);
    }
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_shadow, 1e-11);
  std::cout << "free-bar energy drift = " << worst << " (physical), " << worst_shadow
            << " (Verlet invariant)\n";
}

TEST(Bar, AxisymmetricStiffnessIsConservative)
{
  BarSettings s;
  s.model = BarModel::axisymmetric;
  s.length = 0.2;
  s.element_size = 6.25e-3;
  s.degree = 2;
  s.end_condition[0] = s.end_condition[1] = EndCondition::free;
  Bar bar(s);
  for (unsigned i = 0; i < bar.n_dofs(); ++i)
    if (!bar.dof_constrained(i))
    {
      const auto p = bar.dof_point(i);
      bar.displacement()[i] = 1e-6 * std::exp(-std::pow((p[0] - 0.1) / 0.02, 2)) * (1 + p[1] / 0.025);
    }
  bar.set_time_step(bar.stable_time_step());
  bar.initialize();
  const double s0 = bar.shadow_energy();
  for (unsigned n = 0; n < 2000; ++n)
    bar.step();
  EXPECT_LT(std::abs(bar.shadow_energy() - s0) / s0, 1e-10);
}

TEST(Bar, DashpotEndsAbsorbThePulse)
{
  for (unsigned p : {1u, 2u})
  {
    Bar bar(rod(1.0, 2.5e-3 * p, p));
    bar.set_pulse(0, std::shared_ptr<const Pulse>(make_half_sine(100e6, 100e-6)));
    bar.set_time_step(bar.stable_time_step());
    bar.initialize();
    while (bar.time() < 3.0 * 1.0 / bar.c0())
      bar.step();
    const BarEnergy e = bar.energy();
    EXPECT_GT(e.dashpot_absorbed / e.external_work, 0.999) << "p = " << p;
    EXPECT_LT(e.total() / e.external_work, 1e-3) << "p = " << p;
    std::cout << "p = " << p << ": dashpot absorbed " << e.dashpot_absorbed / e.external_work
              << " of the input, " << e.total() / e.external_work << " left in the bar\n";
  }
}

TEST(Bar, FaceForcesConserveMomentumAndFollowShapeFunctions)
{
  BarSettings s;
  s.model = BarModel::fem2d;
  s.cross_section = CrossSection::strip;
  s.length = 0.1;
  s.element_size = 5e-3;
  s.degree = 3;
  s.end_condition[0] = s.end_condition[1] = EndCondition::free;
  Bar bar(s);
  double face_area = 0.0;
  for (unsigned k = 0; k < bar.face_n_nodes(0); ++k)
    face_area += bar.face_node_area(0, k);
  EXPECT_NEAR(face_area, bar.area(), 1e-12 * bar.area());
  bar.set_time_step(bar.stable_time_step());
  bar.initialize();
  // a smoothly rising force, so that the energy balance is not spoilt by
  // modes near the stability limit
  const double F = 1000.0;
  double impulse = 0.0, previous = 0.0;
  for (unsigned n = 1; n <= 400; ++n)
  {
    bar.half_kick(bar.time_step());
    bar.drift(bar.time_step());
    const double Fn = F * 0.5 * (1.0 - std::cos(M_PI * std::min(1.0, n / 300.0)));
    bar.add_face_force(0, 0.013, Fn); // off the nodes: spread by the face shape functions
    bar.compute_forces(bar.time());
    EXPECT_NEAR(bar.face_applied_force(0), Fn, 1e-9 * F);
    bar.half_kick(bar.time_step());
    impulse += 0.5 * (previous + Fn) * bar.time_step();
    previous = Fn;
  }
  double momentum = 0.0;
  for (unsigned i = 0; i < bar.n_dofs(); ++i)
    if (bar.dof_component(i) == 0)
      momentum += bar.lumped_mass()[i] * bar.velocity()[i];
  // velocity Verlet changes the momentum by the trapezoidal impulse of the forces
  EXPECT_NEAR(momentum, impulse, 1e-9 * impulse);
  const BarEnergy e = bar.energy();
  EXPECT_NEAR(e.total(), e.external_work, 1e-3 * e.external_work);
}

TEST(Bar, StrikerGivesTheRectangularPulseOfRodTheory)
{
  BarSettings ss = rod(0.2, 2.5e-3), ts = rod(1.0, 2.5e-3);
  ss.name = "striker";
  ss.end_condition[0] = EndCondition::free;
  ss.end_condition[1] = EndCondition::free;
  ts.name = "incident";
  Bar striker(ss), target(ts);
  const double v0 = 10.0;
  StrikerImpact impact(striker, target, v0);
  impact.set_time_step(0.9 * impact.critical_time_step());
  const unsigned g = target.add_gauge("A", 0.5);
  impact.initialize();
  const double c = target.c0(), E = target.settings().youngs_modulus;
  const double sigma = 0.5 * 7800 * c * v0, T = 2 * 0.2 / c;
  double plateau = 0.0;
  unsigned n_plateau = 0;
  while (target.time() < 0.5 / c + T + 20e-6)
  {
    impact.step();
    const double tau = target.time() - 0.5 / c;
    if (tau > 0.2 * T && tau < 0.8 * T)
    {
      plateau += -E * target.gauge_strain(g);
      ++n_plateau;
    }
  }
  EXPECT_NEAR(plateau / n_plateau, sigma, 0.01 * sigma);
  EXPECT_LT(std::abs(target.gauge_strain(g)) * E, 0.05 * sigma); // pulse over
  // the striker separates nearly at rest: its momentum went into the bar
  double momentum = 0.0;
  for (unsigned i = 0; i < striker.n_dofs(); ++i)
    momentum += striker.lumped_mass()[i] * striker.velocity()[i];
  EXPECT_LT(std::abs(momentum), 0.05 * striker.total_mass() * v0);
}

// Issue 19, finding 7: an element size far too small for the bar is counted
// in double, so it neither wraps the unsigned cell count (1e-10 m on 1.5 m:
// 1.5e10 cells, 2.1e9 after wrapping) nor turns into a one-cell bar (1e-300 m).
TEST(Bar, ElementSizeWhoseCellCountOverflowsIsRefused)
{
  EXPECT_DOUBLE_EQ(bar_cell_count(rod(1.5, 1e-10)).total(), 1.5e10);
  EXPECT_DOUBLE_EQ(bar_cell_count(rod(1.5, 1e-300)).total(), 1.5e300);
  EXPECT_THROW(Bar(rod(1.5, 1e-10)), std::invalid_argument);
  EXPECT_THROW(Bar(rod(1.5, 1e-300)), std::invalid_argument);
  BarSettings strip = rod(0.5, 1e-3);
  strip.model = BarModel::fem2d;
  strip.cross_section = CrossSection::strip;
  strip.lateral_cells = 10;
  EXPECT_DOUBLE_EQ(bar_cell_count(strip).along, 500);
  EXPECT_DOUBLE_EQ(bar_cell_count(strip).across, 10);
}

// A displacement the elements hold exactly has its exact gradient at every
// node: u_x = x^2 in order-2 elements gives du_x/dx = 2x, from either cell
// at a shared node, in the rod and in the strip (u_x the same across it).
TEST(Bar, NodalStrainOfAnExactQuadraticIsItsGradient)
{
  for (const BarModel model : {BarModel::fem1d, BarModel::fem2d})
    {
      BarSettings s = rod(0.2, 0.01, 2);
      s.model = model;
      Bar bar(s);
      for (unsigned i = 0; i < bar.n_dofs(); ++i)
        {
          const double x = bar.dof_point(i)[0];
          bar.displacement()[i] = bar.dof_component(i) == 0 ? x * x : 0.0;
        }
      const std::vector<double> strain = bar.nodal_axial_strain();
      const kolsky::io::PointCloud cloud = bar.field_cloud(1.0);
      std::size_t axial = 0;
      for (unsigned i = 0; i < bar.n_dofs(); ++i)
        if (bar.dof_component(i) == 0)
          {
            const double x = bar.dof_point(i)[0];
            EXPECT_NEAR(strain[i], 2 * x, 1e-12) << to_string(model) << " node at x = " << x;
            EXPECT_DOUBLE_EQ(cloud.x[axial], 1.0 + x);
            ++axial;
          }
      ASSERT_EQ(cloud.x.size(), axial);
      ASSERT_EQ(cloud.scalars.back().first, "axial_stress");
      for (std::size_t k = 0; k < axial; ++k)
        EXPECT_NEAR(cloud.scalars.back().second[k], s.youngs_modulus * 2 * (cloud.x[k] - 1.0), 1e-12 * s.youngs_modulus);
    }
}
