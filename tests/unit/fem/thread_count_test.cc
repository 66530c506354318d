// A bar's step size, state and energies are the same bits on any number of
// threads (deal.II's threaded vector and matrix operations included).
#include <kolsky/fem/bar.h>

#include <deal.II/base/multithread_info.h>

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

using namespace kolsky::fem;

namespace
{
  // Everything of a run that a scene reports: the step, the final state, the
  // energies and a gauge's strain history.
  struct Record
  {
    double dt = 0.0;
    std::vector<double> values;
  };

  Record run(const BarSettings &settings, unsigned threads)
  {
    dealii::MultithreadInfo::set_thread_limit(threads);
    Bar bar(settings);
    bar.set_pulse(0, std::shared_ptr<const Pulse>(make_half_sine(100e6, 20e-6)));
    const unsigned g = bar.add_gauge("A", 0.5 * settings.length);
    Record r;
    r.dt = bar.stable_time_step();
    bar.set_time_step(r.dt);
    bar.initialize();
    for (unsigned n = 0; n < 300; ++n)
    {
      bar.step();
      r.values.push_back(bar.gauge_strain(g));
      if (n % 50 == 0)
      {
        const BarEnergy e = bar.energy();
        r.values.insert(r.values.end(), {e.kinetic, e.strain, e.dashpot_absorbed, e.external_work});
        r.values.push_back(bar.shadow_energy());
      }
    }
    r.values.insert(r.values.end(), bar.displacement().begin(), bar.displacement().end());
    r.values.insert(r.values.end(), bar.velocity().begin(), bar.velocity().end());
    return r;
  }

  bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

  void expect_same_bits_on_1_and_2_threads(const BarSettings &settings)
  {
    const Record one = run(settings, 1), two = run(settings, 2);
    dealii::MultithreadInfo::set_thread_limit();
    EXPECT_TRUE(same_bits(one.dt, two.dt)) << settings.name << ": dt " << one.dt << " against " << two.dt;
    ASSERT_EQ(one.values.size(), two.values.size());
    unsigned differ = 0;
    for (std::size_t i = 0; i < one.values.size(); ++i)
      differ += !same_bits(one.values[i], two.values[i]);
    EXPECT_EQ(differ, 0u) << settings.name << ": " << differ << " of " << one.values.size()
                          << " numbers differ between 1 and 2 threads";
  }

  // Bars with more dofs than deal.II's smallest parallel chunk (4 × 4096
  // entries of a vector), so that its threads do split the work.
  BarSettings bar(BarModel model, StiffnessOperator op)
  {
    BarSettings s;
    s.name = to_string(model) + ", " + to_string(op);
    s.model = model;
    s.degree = 2;
    s.length = model == BarModel::fem1d ? 10.0 : 0.5;
    s.diameter = 0.05;
    s.element_size = model == BarModel::fem1d ? 1e-3 : 2.5e-3;
    s.stiffness_operator = op;
    s.end_condition[1] = EndCondition::dashpot;
    return s;
  }
} // namespace

TEST(ThreadCount, Fem1dSparseMatrixGivesTheSameBits)
{
  expect_same_bits_on_1_and_2_threads(bar(BarModel::fem1d, StiffnessOperator::sparse_matrix));
}

TEST(ThreadCount, Fem1dMatrixFreeGivesTheSameBits)
{
  expect_same_bits_on_1_and_2_threads(bar(BarModel::fem1d, StiffnessOperator::matrix_free));
}

TEST(ThreadCount, Fem2dGivesTheSameBits)
{
  expect_same_bits_on_1_and_2_threads(bar(BarModel::fem2d, StiffnessOperator::sparse_matrix));
  expect_same_bits_on_1_and_2_threads(bar(BarModel::fem2d, StiffnessOperator::matrix_free));
}

TEST(ThreadCount, AxisymmetricGivesTheSameBits)
{
  expect_same_bits_on_1_and_2_threads(bar(BarModel::axisymmetric, StiffnessOperator::sparse_matrix));
  expect_same_bits_on_1_and_2_threads(bar(BarModel::axisymmetric, StiffnessOperator::matrix_free));
}
