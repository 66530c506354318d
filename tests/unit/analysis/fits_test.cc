#include <kolsky/analysis/fits.h>
#include <kolsky/analysis/fragments.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace kolsky::analysis;

TEST(Fits, WeibullDamageRecoversItsParameters)
{
  const WeibullFit truth{86e-6, 8.5, 0};
  std::vector<double> t, w;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.003);
  for (double x = 20e-6; x < 160e-6; x += 1e-6)
    t.push_back(x), w.push_back(truth.evaluate(x) + noise(rng));
  const auto fit = fit_weibull_damage(t, w);
  EXPECT_NEAR(fit.a, 86e-6, 0.01 * 86e-6);
  EXPECT_NEAR(fit.b, 8.5, 0.03 * 8.5);
  EXPECT_LT(fit.rms_residual, 0.004);
}

TEST(Fits, DifLawRecoversItsParameters)
{
  const DifFit truth{5.0, 0.78, 0};
  std::vector<double> rate, dif;
  for (double r : {1.0, 3.0, 5.7, 9.0, 12.5, 20.0, 41.0})
    rate.push_back(r), dif.push_back(truth.evaluate(r));
  const auto fit = fit_dif_law(rate, dif);
  EXPECT_NEAR(fit.reference_rate, 5.0, 1e-6);
  EXPECT_NEAR(fit.alpha, 0.78, 1e-6);
}

TEST(Fits, FragmentSizeLawRecoversItsParameters)
{
  const FragmentSizeFit truth{0.009, 0.002, 1.3, 0};
  std::vector<double> rate, d50;
  for (double r : {0.5, 2.0, 5.7, 9.0, 12.5, 20.0, 41.0})
    rate.push_back(r), d50.push_back(truth.evaluate(r));
  const auto fit = fit_fragment_size_law(rate, d50);
  EXPECT_NEAR(fit.a, truth.a, 1e-4 * truth.a);
  EXPECT_NEAR(fit.b, truth.b, 1e-3 * truth.b);
  EXPECT_NEAR(fit.c, truth.c, 1e-3 * truth.c);
}

TEST(Fits, DamageCurveIsTheWeightedCrackFraction)
{
  const auto w = damage_curve({3, 1, 2}, {1, 1, 2}, {1, 1, 1}, {0, 1, 2, 2.5, 3, 4});
  ASSERT_EQ(w.size(), 6u);
  EXPECT_DOUBLE_EQ(w[0], 0.0);
  EXPECT_DOUBLE_EQ(w[1], 0.25);
  EXPECT_DOUBLE_EQ(w[2], 0.75);
  EXPECT_DOUBLE_EQ(w[3], 0.75);
  EXPECT_DOUBLE_EQ(w[4], 1.0);
  EXPECT_DOUBLE_EQ(w[5], 1.0);
}

TEST(Fragments, ConnectedComponentsAndD50)
{
  // 0-1-2 bonded (volume 3), 3-4 bonded (2), 5 alone (1): total 6.
  const auto f = find_fragments({1, 1, 1, 1, 1, 1}, {{0, 1}, {1, 2}, {3, 4}});
  ASSERT_EQ(f.size.size(), 3u);
  EXPECT_DOUBLE_EQ(f.size[0], 3);
  EXPECT_EQ(f.fragment_of[2], 0u);
  EXPECT_EQ(f.fragment_of[4], 1u);
  EXPECT_EQ(f.fragment_of[5], 2u);
  // Passing: 1/6 at size 1, 3/6 at size 2, 1 at size 3: 50 % at size 2.
  EXPECT_DOUBLE_EQ(f.d50, 2.0);
}
