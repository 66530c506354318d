// The matrix-free stiffness against the assembled sparse matrix, for every
// bar model and element order.
#include <kolsky/fem/bar.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace kolsky::fem;

namespace
{
  const BarModel models[] = {BarModel::fem1d, BarModel::fem2d, BarModel::axisymmetric};

  BarSettings short_bar(BarModel model, unsigned p, StiffnessOperator op)
  {
    BarSettings s;
    s.name = to_string(model) + " p" + std::to_string(p);
    s.model = model;
    s.degree = p;
    s.length = 0.3;
    s.diameter = 0.05;
    s.element_size = 0.01;
    s.lateral_cells = 4;
    s.stiffness_operator = op;
    return s;
  }

  std::string label(BarModel model, unsigned p) { return to_string(model) + ", p = " + std::to_string(p); }
} // namespace

TEST(StiffnessOperator, NamesRoundTrip)
{
  for (StiffnessOperator o :
       {StiffnessOperator::automatic, StiffnessOperator::sparse_matrix, StiffnessOperator::matrix_free})
    EXPECT_EQ(parse_stiffness_operator(to_string(o)), o);
  EXPECT_THROW(parse_stiffness_operator("dense"), std::invalid_argument);
}

TEST(StiffnessOperator, AutoTakesThePreferredOperator)
{
  for (BarModel model : models)
    for (unsigned p = 1; p <= 4; ++p)
    {
      const Bar bar(short_bar(model, p, StiffnessOperator::automatic));
      EXPECT_EQ(bar.stiffness_operator(), preferred_stiffness_operator(model, p)) << label(model, p);
      EXPECT_NE(bar.stiffness_operator(), StiffnessOperator::automatic) << label(model, p);
    }
}

TEST(StiffnessOperator, MatrixFreeProductEqualsTheSparseMatrixProduct)
{
  for (BarModel model : models)
    for (unsigned p = 1; p <= 4; ++p)
    {
      // a fixed far end adds constrained dofs to the axis of the axisymmetric bar
      BarSettings s = short_bar(model, p, StiffnessOperator::sparse_matrix);
      s.end_condition[1] = EndCondition::fixed;
      const Bar sparse(s);
      s.stiffness_operator = StiffnessOperator::matrix_free;
      const Bar cells(s);
      ASSERT_EQ(sparse.stiffness_operator(), StiffnessOperator::sparse_matrix);
      ASSERT_EQ(cells.stiffness_operator(), StiffnessOperator::matrix_free);
      const unsigned n = sparse.n_dofs();
      ASSERT_EQ(cells.n_dofs(), n) << label(model, p);
      dealii::Vector<double> x(n), ys(n), ym(n);
      std::mt19937 rng(2024 + p);
      std::uniform_real_distribution<double> uni(-1.0, 1.0);
      for (unsigned i = 0; i < n; ++i)
        x[i] = uni(rng);
      sparse.apply_stiffness(x, ys);
      cells.apply_stiffness(x, ym);
      unsigned nonzero_constrained = 0;
      for (unsigned i = 0; i < n; ++i)
        nonzero_constrained += sparse.dof_constrained(i) && ym[i] != 0.0;
      EXPECT_EQ(nonzero_constrained, 0u) << label(model, p);
      dealii::Vector<double> diff(ym);
      diff -= ys;
      EXPECT_LT(diff.l2_norm(), 1e-12 * ys.l2_norm()) << label(model, p);
    }
}

TEST(StiffnessOperator, MatrixFreeForcesKeepTheRoundOffOfTheDeformation)
{
  // a bar in flight: a rigid axial shift a million times its deformation
  // (the assembled matrix loses 1e-10 of the forces to it here)
  for (BarModel model : models)
    for (unsigned p = 1; p <= 4; ++p)
    {
      const Bar bar(short_bar(model, p, StiffnessOperator::matrix_free));
      const unsigned n = bar.n_dofs();
      dealii::Vector<double> d(n), u(n), kd(n), ku(n);
      std::mt19937 rng(7 + p);
      std::uniform_real_distribution<double> uni(-1e-9, 1e-9);
      for (unsigned i = 0; i < n; ++i)
      {
        const double shift = bar.dof_component(i) == 0 ? 1e-3 : 0.0;
        u[i] = (bar.dof_constrained(i) ? 0.0 : uni(rng)) + shift;
        d[i] = u[i] - shift; // the deformation as u holds it
      }
      bar.apply_stiffness(d, kd);
      bar.apply_stiffness(u, ku);
      ku -= kd;
      EXPECT_LT(ku.l2_norm(), 1e-13 * kd.l2_norm()) << label(model, p);
    }
}

TEST(StiffnessOperator, BarWaveGaugeSignalIsTheSameEitherWay)
{
  // the bar_wave loop: a half-sine at x = 0, a surface gauge half way,
  // dashpot far end; long enough for the pulse to pass the gauge. Both runs
  // take the smaller of the two stable steps, as bar_wave does with `Run/Time step`
  // set: the Lanczos estimate of each bar's own stable step reacts to the
  // round-off of its product (differences up to 1e-8), which alone would
  // shift the signals by more than 1e-10.
  const auto pulse = std::shared_ptr<const Pulse>(make_half_sine(100e6, 20e-6, 0.0));
  for (BarModel model : models)
    for (unsigned p = 1; p <= 4; ++p)
    {
      const StiffnessOperator ops[2] = {StiffnessOperator::sparse_matrix, StiffnessOperator::matrix_free};
      std::unique_ptr<Bar> bars[2];
      double dt[2];
      for (unsigned k = 0; k < 2; ++k)
      {
        bars[k] = std::make_unique<Bar>(short_bar(model, p, ops[k]));
        dt[k] = bars[k]->stable_time_step();
      }
      std::vector<double> signal[2];
      for (unsigned k = 0; k < 2; ++k)
      {
        Bar &bar = *bars[k];
        bar.set_pulse(0, pulse);
        const double lateral = model == BarModel::fem1d ? 0.0 : 0.5 * bar.settings().diameter;
        const unsigned g = bar.add_gauge("A", 0.15, lateral);
        bar.set_time_step(std::min(dt[0], dt[1]));
        bar.initialize();
        const double t_end = 0.15 / bar.c0() + 30e-6;
        while (bar.time() < t_end)
        {
          bar.step();
          signal[k].push_back(bar.gauge_strain(g));
        }
      }
      EXPECT_NEAR(dt[1], dt[0], 1e-7 * dt[0]) << label(model, p);
      ASSERT_EQ(signal[1].size(), signal[0].size()) << label(model, p);
      double peak = 0.0, diff = 0.0;
      for (std::size_t i = 0; i < signal[0].size(); ++i)
      {
        peak = std::max(peak, std::abs(signal[0][i]));
        diff = std::max(diff, std::abs(signal[1][i] - signal[0][i]));
      }
      EXPECT_GT(peak, 1e-4) << label(model, p) << ": the pulse did not reach the gauge";
      EXPECT_LT(diff, 1e-10 * peak) << label(model, p);
    }
}
