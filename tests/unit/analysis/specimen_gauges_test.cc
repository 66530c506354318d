#include <kolsky/analysis/specimen_gauges.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

using namespace kolsky::analysis;

namespace
{
  // A disc loaded along sigma(t) = 30 MPa sin^2(pi t / 120 us), sampled every
  // 0.5 us, and a gauge of compliance C whose crack opens at t_crack: from
  // then on the crack adds an opening strain growing at `opening_rate`.
  struct Record
  {
    std::vector<double> time, stress, strain;
  };
  Record make_record(double compliance, double t_crack, double opening_rate, double noise = 0, unsigned seed = 1)
  {
    Record r;
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss(0, 1);
    for (int k = 0; k <= 240; ++k)
      {
        const double t = k * 0.5e-6;
        const double sigma = 30e6 * std::pow(std::sin(M_PI * t / 120e-6), 2);
        double eps = compliance * sigma * (1 + noise * gauss(rng));
        if (t > t_crack)
          eps += opening_rate * (t - t_crack);
        r.time.push_back(t);
        r.stress.push_back(sigma);
        r.strain.push_back(eps);
      }
    return r;
  }
} // namespace

TEST(GaugeRupture, ElasticGaugeNeverRuptures)
{
  const auto r = make_record(1.6 / 42.3e9, INFINITY, 0);
  const auto g = gauge_rupture(r.time, r.strain, r.stress, {});
  EXPECT_FALSE(g.found);
  EXPECT_NEAR(g.compliance, 1.6 / 42.3e9, 1e-9 / 42.3e9);
  EXPECT_LT(g.fit_relative_rms, 1e-12);
  EXPECT_GE(g.fit_samples, 5u);
}

TEST(GaugeRupture, FindsTheCrackWhateverTheGaugeStiffness)
{
  // Two gauges three times apart in elastic strain, cracked at 60 and 71 us
  // by an opening that adds 2.5e-4 per sample (a crack opening 1 um per
  // 0.5 us under a 4 mm gauge). A fixed strain level would call the
  // stiffer-reading gauge ruptured long before it cracks.
  const double rate = 2.5e-4 / 0.5e-6;
  const auto a = make_record(1.1 / 42.3e9, 60e-6, rate);
  const auto b = make_record(3.3 / 42.3e9, 71e-6, rate);
  const auto ga = gauge_rupture(a.time, a.strain, a.stress, {});
  const auto gb = gauge_rupture(b.time, b.strain, b.stress, {});
  ASSERT_TRUE(ga.found);
  ASSERT_TRUE(gb.found);
  // The excess reaches 25 % of the elastic strain C sigma after a lag of
  // 0.25 C sigma / rate (sigma nearly constant over the lag); the linear
  // interpolation between samples puts it within a tenth of a sample.
  const auto sigma = [](double t) { return 30e6 * std::pow(std::sin(M_PI * t / 120e-6), 2); };
  const double lag_a = 0.25 * ga.compliance * sigma(60e-6) / rate;
  const double lag_b = 0.25 * gb.compliance * sigma(71e-6) / rate;
  EXPECT_NEAR(ga.time, 60e-6 + lag_a, 0.05e-6);
  EXPECT_NEAR(gb.time, 71e-6 + lag_b, 0.05e-6);
  EXPECT_LT(lag_a, 0.5e-6);
  EXPECT_GT(lag_b, 0.5e-6);
  EXPECT_NEAR(crack_velocity(12.5e-3, ga.time, gb.time), 12.5e-3 / 11e-6, 0.1 * 12.5e-3 / 11e-6);
}

TEST(GaugeRupture, ToleratesGaugeNoise)
{
  // 3 % noise on the elastic strain, well inside the 25 % departure.
  const double rate = 2.5e-4 / 0.5e-6;
  for (unsigned seed = 1; seed <= 20; ++seed)
    {
      const auto r = make_record(1.6 / 42.3e9, 65e-6, rate, 0.03, seed);
      const auto g = gauge_rupture(r.time, r.strain, r.stress, {});
      ASSERT_TRUE(g.found) << "seed " << seed;
      // The lag to 25 % excess is 0.56 us here; the noise (3.3e-5 in
      // strain, 0.07 us of opening) moves it by a fraction of that.
      const double lag = 0.25 * (1.6 / 42.3e9) * r.stress[130] / rate; // sample 130 is 65 us
      EXPECT_NEAR(g.time, 65e-6 + lag, 0.25e-6) << "seed " << seed;
      EXPECT_NEAR(g.compliance, 1.6 / 42.3e9, 0.03 * 1.6 / 42.3e9);
    }
}

TEST(GaugeRupture, SaysWhyNot)
{
  auto r = make_record(-1.0 / 42.3e9, INFINITY, 0);
  EXPECT_NE(gauge_rupture(r.time, r.strain, r.stress, {}).why_not.find("compression"), std::string::npos);
  const std::vector<double> t{0, 1, 2}, e{0, 1, 2}, s{0, 1, 2};
  EXPECT_NE(gauge_rupture(t, e, s, {}).why_not.find("fewer than five"), std::string::npos);
  EXPECT_THROW(gauge_rupture(t, e, std::vector<double>{0, 1}, {}), std::invalid_argument);
  GaugeRuptureSettings bad;
  bad.fit_high = 0.05;
  EXPECT_THROW(gauge_rupture(t, e, s, bad), std::invalid_argument);
}

TEST(CrackVelocity, NeedsTheSecondGaugeLater)
{
  EXPECT_DOUBLE_EQ(crack_velocity(12.5e-3, 80e-6, 91e-6), 12.5e-3 / 11e-6);
  EXPECT_TRUE(std::isnan(crack_velocity(12.5e-3, 80e-6, 79e-6)));
  EXPECT_TRUE(std::isnan(crack_velocity(12.5e-3, NAN, 79e-6)));
}
