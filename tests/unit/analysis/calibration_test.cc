#include <kolsky/analysis/calibration.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace kolsky::analysis;

namespace
{
  // A synthetic material: two responses that are power laws of two scales,
  // each mostly of one scale with a cross term, and a third (a Poisson's
  // ratio) that is no power law: nu = (r - 1) / (3 r + 1) of a stiffness
  // ratio r, the bonded hexagonal lattice's.
  std::vector<double> respond(const std::vector<double> &p)
  {
    return {13e6 * std::pow(p[0], 1.08) * std::pow(p[1], 0.06), 130e6 * std::pow(p[1], 0.93) * std::pow(p[0], 0.12),
            (p[2] - 1) / (3 * p[2] + 1)};
  }

  struct Outcome
  {
    std::vector<double> values;
    int runs = 0;
  };

  // The loop of `kolsky calibrate`: measure, stop within tolerance, update J
  // by Broyden, step.
  Outcome calibrate(std::vector<double> p, const std::vector<double> &targets, const std::vector<double> &tolerances,
                    const std::vector<double> &lower, const std::vector<double> &upper, int most_runs)
  {
    // The prior: the exponents the physics gives (1 for a strength against
    // its scale) and the lattice's d ln nu / d ln r at the start.
    const double r = p[2];
    Matrix jacobian = {{1, 0, 0}, {0, 1, 0}, {0, 0, 4 * r / ((r - 1) * (3 * r + 1))}};
    Outcome out;
    std::vector<double> last_x, last_y;
    for (out.runs = 1; out.runs <= most_runs; ++out.runs)
      {
        const std::vector<double> y = respond(p);
        std::vector<double> x(p.size()), ly(y.size());
        for (std::size_t j = 0; j < p.size(); ++j)
          x[j] = std::log(p[j]);
        for (std::size_t i = 0; i < y.size(); ++i)
          ly[i] = std::log(y[i]);
        bool reached = true;
        for (std::size_t i = 0; i < y.size(); ++i)
          reached = reached && std::abs(y[i] / targets[i] - 1) <= tolerances[i];
        if (reached)
          break;
        if (!last_x.empty())
          {
            std::vector<double> dx(x.size()), dy(ly.size());
            for (std::size_t j = 0; j < x.size(); ++j)
              dx[j] = x[j] - last_x[j];
            for (std::size_t i = 0; i < ly.size(); ++i)
              dy[i] = ly[i] - last_y[i];
            broyden_update(jacobian, dx, dy);
          }
        last_x = x, last_y = ly;
        p = log_newton_step(jacobian, p, y, targets, tolerances, lower, upper, 2.0).values;
      }
    out.values = p;
    return out;
  }
} // namespace

TEST(Calibration, BroydenMatchesTheStepMadeAndKeepsOtherDirections)
{
  Matrix j = {{1, 0}, {0, 1}};
  broyden_update(j, {0.1, 0}, {0.12, 0.02});
  EXPECT_NEAR(j[0][0], 1.2, 1e-12); // 0.12 / 0.1
  EXPECT_NEAR(j[1][0], 0.2, 1e-12);
  EXPECT_NEAR(j[0][1], 0.0, 1e-12); // orthogonal to the step: unchanged
  EXPECT_NEAR(j[1][1], 1.0, 1e-12);
  broyden_update(j, {0, 0}, {1, 1}); // no step, no information
  EXPECT_NEAR(j[0][0], 1.2, 1e-12);
}

TEST(Calibration, ExactPowerLawIsReachedInOneStep)
{
  // y = c p^1 with the prior's exponent 1: one step from any start.
  const Matrix j = {{1.0}};
  const auto step = log_newton_step(j, {1.0}, {10e6}, {13.3e6}, {0.01}, {0.1}, {10}, 2.0);
  EXPECT_NEAR(step.values[0], 1.33, 1e-12);
  EXPECT_FALSE(step.shortened);
  EXPECT_FALSE(step.at_bound[0]);
}

TEST(Calibration, ReachesTargetsOfKnownScalesInFewRuns)
{
  const std::vector<double> truth = {0.8, 1.25, 2.6};
  const std::vector<double> targets = respond(truth);
  const auto out = calibrate({1, 1, 1.8}, targets, {1e-3, 1e-3, 1e-3}, {0.1, 0.1, 1.05}, {10, 10, 20}, 8);
  EXPECT_LE(out.runs, 6);
  for (std::size_t j = 0; j < truth.size(); ++j)
    EXPECT_NEAR(out.values[j], truth[j], 0.01 * truth[j]) << "parameter " << j;
}

TEST(Calibration, LargeStepsAreCutAndBoundsHold)
{
  // A target 10x away: the step is cut to the largest factor.
  const Matrix j = {{1.0, 0.0}, {0.0, 1.0}};
  auto step = log_newton_step(j, {1, 1}, {1, 1}, {10, 1.5}, {0.01, 0.01}, {0.01, 0.01}, {100, 100}, 2.0);
  EXPECT_TRUE(step.shortened);
  EXPECT_NEAR(step.values[0], 2.0, 1e-12);
  EXPECT_NEAR(step.values[1], std::pow(1.5, std::log(2.0) / std::log(10.0)), 1e-12);
  // A bound in the way: that parameter stops there, the other goes on to
  // its target.
  step = log_newton_step(j, {1, 1}, {1, 1}, {1.5, 1.2}, {0.01, 0.01}, {0.5, 0.5}, {1.3, 2}, 2.0);
  EXPECT_TRUE(step.at_bound[0]);
  EXPECT_FALSE(step.at_bound[1]);
  EXPECT_NEAR(step.values[0], 1.3, 1e-12);
  EXPECT_NEAR(step.values[1], 1.2, 1e-12);
}

TEST(Calibration, FewerTargetsThanParametersTakesTheLeastChange)
{
  // One strength that both scales raise equally: the least-norm step in
  // ln p moves both by the same factor.
  const Matrix j = {{1.0, 1.0}};
  const auto step = log_newton_step(j, {1, 1}, {1}, {1.21}, {0.01}, {0.1, 0.1}, {10, 10}, 2.0);
  EXPECT_NEAR(step.values[0], 1.1, 1e-12);
  EXPECT_NEAR(step.values[1], 1.1, 1e-12);
}
