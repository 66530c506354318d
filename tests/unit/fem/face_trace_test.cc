#include <kolsky/fem/bar.h>
#include <kolsky/fem/largest_eigenvalue.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace kolsky::fem;

namespace
{
  BarSettings bar_of(BarModel model, unsigned degree)
  {
    BarSettings s;
    s.model = model;
    s.degree = degree;
    s.length = 0.05;
    s.element_size = 5e-3;
    s.lateral_cells = 3;
    return s;
  }
} // namespace

TEST(FaceTrace, ShapeValuesInterpolatePolynomialsOfTheElementOrder)
{
  for (const BarModel model : {BarModel::fem2d, BarModel::axisymmetric})
    for (unsigned p = 1; p <= 4; ++p)
      {
        const Bar bar(bar_of(model, p));
        for (unsigned face = 0; face < 2; ++face)
          {
            const FaceTrace &trace = bar.face_trace(face);
            ASSERT_EQ(trace.n_nodes(), 3 * p + 1);
            const double lo = trace.node(0).lateral, hi = trace.node(trace.n_nodes() - 1).lateral;
            for (double s = lo; s <= hi; s += (hi - lo) / 17)
              {
                double one = 0, sp = 0;
                for (const auto &[k, phi] : trace.shape_values(s))
                  {
                    one += phi;
                    sp += phi * std::pow(trace.node(k).lateral, p);
                  }
                EXPECT_NEAR(one, 1.0, 1e-13);
                EXPECT_NEAR(sp, std::pow(s, p), 1e-12 * std::pow(hi - lo, p)) << to_string(model) << " p = " << p;
              }
            // outside the face the value at its edge
            const auto outside = trace.shape_values(hi + 1.0);
            EXPECT_EQ(outside.back().first, trace.n_nodes() - 1);
            EXPECT_DOUBLE_EQ(outside.back().second, 1.0);
          }
      }
}

TEST(FaceTrace, TheRodFaceIsOneNodeCarryingTheWholeArea)
{
  const Bar bar(bar_of(BarModel::fem1d, 2));
  const FaceTrace &trace = bar.face_trace(1);
  ASSERT_EQ(trace.n_nodes(), 1u);
  EXPECT_EQ(trace.node(0).area, bar.area());
  EXPECT_EQ(trace.x(), bar.settings().length);
  const auto values = trace.shape_values(0.01);
  ASSERT_EQ(values.size(), 1u);
  EXPECT_EQ(values[0].second, 1.0);
}

TEST(FaceTrace, TheBarsFaceMotionIsTheTracesInterpolation)
{
  // A face displaced linearly across the lateral coordinate: the trace reads
  // back the same field where a load acts, and the area-weighted mean.
  Bar bar(bar_of(BarModel::fem2d, 3));
  const FaceTrace &trace = bar.face_trace(0);
  for (unsigned k = 0; k < trace.n_nodes(); ++k)
    bar.displacement()[trace.node(k).axial_dof] = 1e-6 * (1.0 + 20.0 * trace.node(k).lateral);
  EXPECT_NEAR(bar.face_mean_displacement(0), 1e-6, 1e-18);
  const double s = 0.013;
  double u = 0.0;
  for (const auto &[k, phi] : trace.shape_values(s))
    u += phi * bar.face_node_displacement(0, k);
  EXPECT_NEAR(u, 1e-6 * (1.0 + 20.0 * s), 1e-18);
}

TEST(LargestEigenvalue, ExhaustsASmallKrylovSpaceAndSkipsConstrainedDofs)
{
  // K = diag(1, 4, 9, 16, 100), M = diag(1, 2, 1, 1, 1), the last dof constrained:
  // the eigenvalues of M⁻¹K over the rest are 1, 2, 9, 16.
  const std::vector<double> k{1, 4, 9, 16, 100};
  dealii::Vector<double> mass(5);
  mass = 1.0;
  mass[1] = 2.0;
  const std::vector<bool> constrained{false, false, false, false, true};
  const StiffnessProduct K = [&](const dealii::Vector<double> &src, dealii::Vector<double> &dst) {
    for (unsigned i = 0; i < 5; ++i)
      dst[i] = constrained[i] ? 0.0 : k[i] * src[i];
  };
  EXPECT_NEAR(largest_eigenvalue_estimate(K, mass, constrained), 16.0, 1e-10);
}

TEST(LargestEigenvalue, ErrsOnTheHighSideForTheLumpedRod)
{
  // free-free chain with half masses at the ends: λmax = 4 c0² / h²
  BarSettings s = bar_of(BarModel::fem1d, 1);
  s.length = 1.0;
  s.element_size = 0.01;
  const Bar bar(s);
  const double h = bar.cell_size()[0], c = bar.c0();
  const double exact = 4 * c * c / (h * h);
  EXPECT_GE(bar.largest_eigenvalue(), exact * (1 - 1e-14));
  EXPECT_LT(bar.largest_eigenvalue(), exact * (1 + 1e-3));
}
