// The stage rule on constructed curves whose stage points are known in
// closed form: a Gaussian crack rate and a half-sine stress pulse.
#include <kolsky/analysis/failure_stages.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace kolsky::analysis;

namespace
{
  double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

  double normal_quantile(double p)
  {
    double lo = -10, hi = 10;
    for (int i = 0; i < 200; ++i)
      (normal_cdf(0.5 * (lo + hi)) < p ? lo : hi) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi);
  }
} // namespace

TEST(FailureStages, TheRuleFindsTheStagesOfAConstructedCurve)
{
  // 20,000 cracks whose rate is a Gaussian of centre 85 us and spread 10 us:
  // crack k at the quantile (k + 1/2)/N of its cumulative count.
  const double centre = 85e-6, spread = 10e-6;
  const int n = 20000;
  std::vector<double> cracks;
  for (int k = n - 1; k >= 0; --k) // in any order
    cracks.push_back(centre + spread * normal_quantile((k + 0.5) / n));
  // A half-sine stress of 30 MPa over 0-120 us, sampled every 0.1 us.
  const double T = 120e-6, peak = 30e6;
  std::vector<double> t, sigma;
  for (double s = 0; s <= 160e-6; s += 0.1e-6)
    t.push_back(s), sigma.push_back(s < T ? peak * std::sin(M_PI * s / T) : 0.0);

  const FailureStageRule rule; // 1 %, 20 %, 50 %, 10 %, 2 us
  const FailureStages stages = find_failure_stages(cracks, t, sigma, rule);
  EXPECT_TRUE(stages.missing.empty()) << stages.missing;
  // A: 1 % of the count, z = Phi^-1(0.01)
  EXPECT_NEAR(stages.initiation, centre + spread * normal_quantile(0.01), 0.01e-6);
  // B: the rate rises through 20 % of its peak, exp(-z^2/2) = 0.2
  EXPECT_NEAR(stages.propagation, centre - spread * std::sqrt(2 * std::log(5.0)), 0.1e-6);
  // C: the rate's peak
  EXPECT_NEAR(stages.coalescence, centre, 0.5e-6);
  EXPECT_NEAR(stages.peak_crack_rate, n / (spread * std::sqrt(2 * M_PI)), 0.01 * n / spread);
  // the curve it returns is the one it read the points from
  ASSERT_EQ(stages.rate.size(), stages.rate_time.size());
  EXPECT_EQ(*std::max_element(stages.rate.begin(), stages.rate.end()), stages.peak_crack_rate);
  // D: the rate falls through half its peak
  EXPECT_NEAR(stages.branching, centre + spread * std::sqrt(2 * std::log(2.0)), 0.1e-6);
  // E: the stress falls through 10 % of its peak after it
  EXPECT_NEAR(stages.peak_stress, peak, 1e-4 * peak);
  EXPECT_NEAR(stages.crushing, T - T / M_PI * std::asin(0.1), 0.01e-6);
  EXPECT_LT(stages.initiation, stages.propagation);
  EXPECT_LT(stages.propagation, stages.coalescence);
  EXPECT_LT(stages.coalescence, stages.branching);
}

TEST(FailureStages, SayWhichPointsTheCurvesDoNotHold)
{
  // No crack, and a stress that never falls after its peak.
  const FailureStages stages = find_failure_stages({}, {0.0, 1e-6, 2e-6}, {0.0, 1e6, 2e6});
  EXPECT_TRUE(std::isnan(stages.initiation));
  EXPECT_TRUE(std::isnan(stages.crushing));
  EXPECT_NE(stages.missing.find("no crack"), std::string::npos) << stages.missing;
  EXPECT_NE(stages.missing.find("E: the stress never falls"), std::string::npos) << stages.missing;
  FailureStageRule bad;
  bad.calm_share = 1.5;
  EXPECT_THROW(find_failure_stages({1e-6}, {0.0}, {1.0}, bad), std::invalid_argument);
}
