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

TEST(Fits, DifLawStandardErrorsAreTheSpreadOverNoise)
{
  // The reported standard errors against the scatter of the estimates over
  // 400 draws of the noise: the independent measure of the uncertainty.
  const DifFit truth{5.0, 0.78};
  const std::vector<double> rate{1.0, 3.0, 5.7, 9.0, 12.5, 20.0, 41.0};
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, 0.05);
  double sum_alpha = 0, sum2_alpha = 0, sum_rate = 0, sum2_rate = 0, error_alpha = 0, error_rate = 0;
  int covered = 0;
  const int draws = 400;
  for (int n = 0; n < draws; ++n)
    {
      std::vector<double> dif;
      for (const double r : rate)
        dif.push_back(truth.evaluate(r) + noise(rng));
      const auto fit = fit_dif_law(rate, dif);
      ASSERT_TRUE(fit.quality.supported()) << fit.quality.caveat;
      EXPECT_EQ(fit.quality.degrees_of_freedom, rate.size() - 2);
      sum_alpha += fit.alpha, sum2_alpha += fit.alpha * fit.alpha, error_alpha += fit.alpha_error;
      sum_rate += fit.reference_rate, sum2_rate += fit.reference_rate * fit.reference_rate;
      error_rate += fit.reference_rate_error;
      covered += std::abs(fit.alpha - truth.alpha) < 2 * fit.alpha_error;
    }
  const double spread_alpha = std::sqrt(sum2_alpha / draws - std::pow(sum_alpha / draws, 2));
  const double spread_rate = std::sqrt(sum2_rate / draws - std::pow(sum_rate / draws, 2));
  EXPECT_NEAR(error_alpha / draws / spread_alpha, 1.0, 0.25);
  EXPECT_NEAR(error_rate / draws / spread_rate, 1.0, 0.25);
  EXPECT_NEAR(sum_alpha / draws, truth.alpha, 3 * spread_alpha / std::sqrt(draws) + 0.01);
  // two standard errors hold the truth about 95 % of the time (t with 5 dof: 89 %)
  EXPECT_GT(covered, 0.82 * draws);
}

TEST(Fits, FragmentSizeLawErrorsHoldTheTruth)
{
  const FragmentSizeFit truth{0.009, 0.002, 1.3};
  std::vector<double> rate, d50;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.01);
  for (double r : {0.5, 2.0, 5.7, 9.0, 12.5, 20.0, 30.0, 41.0})
    rate.push_back(r), d50.push_back(truth.evaluate(r) * (1 + noise(rng)));
  const auto fit = fit_fragment_size_law(rate, d50);
  ASSERT_TRUE(fit.quality.supported()) << fit.quality.caveat;
  EXPECT_GT(fit.c_error, 0.0);
  EXPECT_NEAR(fit.a, truth.a, 3 * fit.a_error);
  EXPECT_NEAR(fit.b, truth.b, 3 * fit.b_error);
  EXPECT_NEAR(fit.c, truth.c, 3 * fit.c_error);
}

TEST(Fits, SayWhenTheDataCannotSupportThem)
{
  // two rates fit DIF's two parameters exactly: no uncertainty
  const DifFit truth{5.0, 0.78};
  auto exact = fit_dif_law({5.7, 41.0}, {truth.evaluate(5.7), truth.evaluate(41.0)});
  EXPECT_NEAR(exact.alpha, 0.78, 1e-6);
  EXPECT_FALSE(exact.quality.supported());
  EXPECT_NE(exact.quality.caveat.find("exactly"), std::string::npos) << exact.quality.caveat;
  EXPECT_TRUE(std::isnan(exact.alpha_error));
  // one rate cannot tell the reference rate from alpha
  auto one_rate = fit_dif_law({9.0, 9.0, 9.0, 9.0}, {2.1, 2.2, 2.15, 2.18});
  EXPECT_FALSE(one_rate.quality.supported());
  EXPECT_NE(one_rate.quality.caveat.find("tell its parameters apart"), std::string::npos) << one_rate.quality.caveat;
  // pure noise about DIF = 1.1 over rates: alpha is not determined
  auto flat = fit_dif_law({5.0, 9.0, 12.5, 24.0, 41.0}, {1.12, 1.08, 1.11, 1.09, 1.10});
  EXPECT_FALSE(flat.quality.supported()) << flat.alpha << " +- " << flat.alpha_error;
  // too little to fit at all
  EXPECT_THROW(fit_dif_law({5.0, 9.0}, {0.9, 1.0}), std::invalid_argument);
  EXPECT_THROW(fit_fragment_size_law({5.0, 5.0, 9.0}, {1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(fit_weibull_damage({1.0, 2.0, 3.0}, {0.0, 0.0, 1.0}), std::invalid_argument);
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

TEST(Fragments, HistoryIsTheFragmentsOfTheBondsIntactAtEachTime)
{
  // A 20 x 20 square lattice of bonds, a third of them broken at random
  // times: the history, built backward from the end, against the fragments
  // of the bonds intact at each time, found directly.
  const std::uint32_t side = 20;
  std::vector<double> volume(side * side);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  for (auto &v : volume)
    v = 1 + unit(rng);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> all, intact, broken;
  std::vector<double> broken_time, all_time;
  for (std::uint32_t y = 0; y < side; ++y)
    for (std::uint32_t x = 0; x < side; ++x)
      for (const auto [dx, dy] : {std::pair{1u, 0u}, std::pair{0u, 1u}})
        if (x + dx < side && y + dy < side)
          {
            const std::pair<std::uint32_t, std::uint32_t> bond{y * side + x, (y + dy) * side + x + dx};
            const double t = unit(rng) < 0.6 ? INFINITY : unit(rng);
            all.push_back(bond), all_time.push_back(t);
            if (std::isinf(t))
              intact.push_back(bond);
            else
              broken.push_back(bond), broken_time.push_back(t);
          }
  const std::vector<double> times{0.9, 0.0, 0.25, 0.5, 0.75, 1.0};
  const auto h = fragment_history(volume, intact, broken, broken_time, times);
  ASSERT_EQ(h.count.size(), times.size());
  for (std::size_t q = 0; q < times.size(); ++q)
    {
      std::vector<std::pair<std::uint32_t, std::uint32_t>> then;
      for (std::size_t b = 0; b < all.size(); ++b)
        if (all_time[b] > times[q])
          then.push_back(all[b]);
      const auto direct = find_fragments(volume, then);
      EXPECT_EQ(h.count[q], double(direct.size.size())) << "t = " << times[q];
      EXPECT_DOUBLE_EQ(h.largest[q], direct.size.front()) << "t = " << times[q];
      EXPECT_DOUBLE_EQ(h.d50[q], direct.d50) << "t = " << times[q];
    }
  EXPECT_GT(h.count[5], 10 * h.count[1]); // the lattice falls apart
}

TEST(Fits, LogTrendErrorsAreTheSpreadOverNoise)
{
  // a share falling by 0.1 per e-fold of the rate, with noise of 0.02, at the
  // paper's rates with two seeds each: the reported standard errors against
  // the scatter of the estimates over 400 draws
  const LogTrendFit truth{0.7, -0.1};
  std::vector<double> rate;
  for (double r : {5.7, 9.0, 12.5, 24.3, 41.0})
    rate.push_back(r), rate.push_back(r);
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0, 0.02);
  const int draws = 400;
  double sum = 0, sum2 = 0, error = 0;
  int covered = 0;
  for (int n = 0; n < draws; ++n)
    {
      std::vector<double> y;
      for (const double r : rate)
        y.push_back(truth.evaluate(r) + noise(rng));
      const auto fit = fit_log_trend(rate, y);
      ASSERT_TRUE(fit.quality.supported()) << fit.quality.caveat;
      sum += fit.slope, sum2 += fit.slope * fit.slope, error += fit.slope_error;
      covered += std::abs(fit.slope - truth.slope) < 2 * fit.slope_error;
    }
  const double spread = std::sqrt(sum2 / draws - std::pow(sum / draws, 2));
  EXPECT_NEAR(error / draws / spread, 1.0, 0.15);
  EXPECT_NEAR(sum / draws, truth.slope, 3 * spread / std::sqrt(draws));
  EXPECT_GT(covered, 0.88 * draws); // t with 8 dof: 92 % within 2 standard errors
  // without noise the line is recovered exactly
  std::vector<double> exact;
  for (const double r : rate)
    exact.push_back(truth.evaluate(r));
  const auto fit = fit_log_trend(rate, exact);
  EXPECT_NEAR(fit.slope, truth.slope, 1e-12);
  EXPECT_NEAR(fit.intercept, truth.intercept, 1e-12);
}

TEST(Fits, LogTrendSaysWhenItCannotGiveATrend)
{
  const auto two = fit_log_trend({5.7, 41.0}, {0.5, 0.3});
  EXPECT_FALSE(two.quality.supported());
  EXPECT_NE(two.quality.caveat.find("exactly"), std::string::npos) << two.quality.caveat;
  EXPECT_NEAR(two.slope, -0.2 / std::log(41.0 / 5.7), 1e-12);
  const auto one_rate = fit_log_trend({9.0, 9.0, 9.0}, {0.5, 0.52, 0.48});
  EXPECT_FALSE(one_rate.quality.supported());
  EXPECT_NE(one_rate.quality.caveat.find("one strain rate"), std::string::npos) << one_rate.quality.caveat;
  EXPECT_NEAR(one_rate.intercept, 0.5, 1e-12);
  EXPECT_THROW(fit_log_trend({9.0}, {0.5}), std::invalid_argument);
  EXPECT_THROW(fit_log_trend({0.0, 9.0, 12.0}, {0.5, 0.4, 0.3}), std::invalid_argument);
}
