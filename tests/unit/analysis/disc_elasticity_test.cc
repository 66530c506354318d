#include <kolsky/analysis/disc_elasticity.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <utility>
#include <stdexcept>

using namespace kolsky::analysis;

namespace
{
  /// The closed form on the loaded diameter, independent of the field: -sigma_xx
  /// / sigma_t at x for two opposite point loads along x (Hondros, Frocht) is
  /// D (2/(D - 2x) + 2/(D + 2x)) - 1, 3 at the centre.
  double axial_compression_ratio(double x, double diameter)
  {
    if (!(diameter > 0) || !(std::abs(x) < 0.5 * diameter))
      throw std::invalid_argument("axial_compression_ratio: expected |x| < D/2 and D > 0");
    return diameter * (2 / (diameter - 2 * x) + 2 / (diameter + 2 * x)) - 1;
  }
} // namespace

TEST(DiscElasticity, CompressionRatioIsThreeAtTheCentre)
{
  EXPECT_DOUBLE_EQ(axial_compression_ratio(0, 0.05), 3.0);
  // x = D/4: D (2/(D/2) + 2/(3D/2)) - 1 = 4 + 4/3 - 1.
  EXPECT_NEAR(axial_compression_ratio(0.0125, 0.05), 13.0 / 3.0, 1e-12);
  EXPECT_NEAR(axial_compression_ratio(-0.0125, 0.05), 13.0 / 3.0, 1e-12);
  EXPECT_THROW(axial_compression_ratio(0.025, 0.05), std::invalid_argument);
}

TEST(DiscElasticity, PointLoadFieldIsTractionFreeAndInEquilibrium)
{
  const double D = 0.05, R = 0.5 * D;
  const auto centre = disc_stress(0, 0, D);
  EXPECT_NEAR(centre[0], -3.0, 1e-12);
  EXPECT_NEAR(centre[1], 1.0, 1e-12);
  EXPECT_NEAR(centre[2], 0.0, 1e-12);
  // The rim carries no traction away from the two loads.
  for (double theta = 0.2; theta < M_PI - 0.19; theta += 0.1)
    for (double sign : {1.0, -1.0})
      {
        const double c = std::cos(theta), n = sign * std::sin(theta);
        const auto s = disc_stress(R * c, R * n, D);
        EXPECT_NEAR(s[0] * c + s[2] * n, 0.0, 1e-9) << theta;
        EXPECT_NEAR(s[2] * c + s[1] * n, 0.0, 1e-9) << theta;
      }
  // div sigma = 0 inside (central differences).
  const double h = 1e-6;
  for (auto [x, y] : {std::pair{0.003, 0.007}, std::pair{-0.011, -0.004}, std::pair{0.015, 0.002}})
    {
      const auto xp = disc_stress(x + h, y, D), xm = disc_stress(x - h, y, D);
      const auto yp = disc_stress(x, y + h, D), ym = disc_stress(x, y - h, D);
      const double scale = std::abs(xp[0]) + std::abs(yp[1]) + 1;
      EXPECT_NEAR((xp[0] - xm[0]) / (2 * h) + (yp[2] - ym[2]) / (2 * h), 0.0, 1e-5 * scale / h);
      EXPECT_NEAR((xp[2] - xm[2]) / (2 * h) + (yp[1] - ym[1]) / (2 * h), 0.0, 1e-5 * scale / h);
    }
}

TEST(DiscElasticity, SmallGaugesSeeThePointValues)
{
  const double D = 0.05;
  const auto c = gauge_stress_ratios(0, 0, 1e-5, D);
  EXPECT_NEAR(c[0], 1.0, 1e-6);
  EXPECT_NEAR(c[1], 3.0, 1e-6);
  const auto q = gauge_stress_ratios(0.0125, 0, 1e-5, D);
  EXPECT_NEAR(q[0], 1.0, 1e-6);
  EXPECT_NEAR(q[1], axial_compression_ratio(0.0125, D), 1e-6);
  EXPECT_THROW(gauge_stress_ratios(0.02, 0, 6e-3, D), std::invalid_argument);
}

TEST(DiscElasticity, RecoversTheConstantsOfAnElasticDisc)
{
  // Strains from plane elasticity with E = 42.3 GPa, nu = 0.21, for a small
  // gauge at the centre and large gauges at the centre and off it, with gauge
  // noise of 1 % of the largest strain.
  const double E = 42.3e9, nu = 0.21, D = 0.05;
  std::mt19937 rng(5);
  for (auto [x, radius] : {std::pair{0.0, 1e-4}, std::pair{0.0, 6e-3}, std::pair{0.0125, 4e-3}})
    {
      const auto ratios = gauge_stress_ratios(x, 0, radius, D);
      const double p = ratios[0], q = ratios[1];
      std::vector<double> sigma, exx, eyy;
      const double peak = 20e6, noise = 0.01 * (q + nu * p) * peak / E;
      std::normal_distribution<double> n(0, noise);
      for (int i = 1; i <= 200; ++i)
        {
          const double st = peak * i / 200.0;
          sigma.push_back(st);
          exx.push_back(-(q + nu * p) * st / E + n(rng));
          eyy.push_back((p + nu * q) * st / E + n(rng));
        }
      const auto r = fit_disc_elasticity(sigma, exx, eyy, ratios);
      ASSERT_TRUE(r.measured) << r.why_not;
      EXPECT_NEAR(r.modulus, E, 0.01 * E);
      EXPECT_NEAR(r.poisson, nu, 0.01);
      EXPECT_GT(r.relative_rms, 0.01); // the noise shows in the misfit ...
      EXPECT_LT(r.relative_rms, 0.03); // ... and nothing else
    }
}

TEST(DiscElasticity, RefusesWhatIsNotElastic)
{
  const std::vector<double> sigma{1, 2, 3, 4, 5}, zero(5, 0.0), grow{1, 2, 3, 4, 5};
  const std::array<double, 2> centre{{1.0, 3.0}};
  EXPECT_FALSE(fit_disc_elasticity(sigma, zero, zero, centre).measured); // no strain at all
  EXPECT_FALSE(fit_disc_elasticity({1, 2}, {0, 0}, {0, 0}, centre).measured);
  EXPECT_FALSE(fit_disc_elasticity(sigma, grow, grow, centre).measured); // eps_xx in tension
  EXPECT_THROW(fit_disc_elasticity(sigma, zero, {0}, centre), std::invalid_argument);
}

namespace
{
  /// Hondros' closed form on the loaded diameter of a disc under a uniform radial
  /// pressure on the arcs within alpha of the axis, in units of sigma_t = 2 P /
  /// (pi D t) with P = 2 p R t sin(alpha): {sigma_xx, sigma_yy} at x.
  std::array<double, 2> hondros_axis(double x, double diameter, double alpha)
  {
    const double rho_sq = std::pow(2 * x / diameter, 2);
    const double a = (1 - rho_sq) * std::sin(2 * alpha) / (1 - 2 * rho_sq * std::cos(2 * alpha) + rho_sq * rho_sq);
    const double b = std::atan((1 + rho_sq) / (1 - rho_sq) * std::tan(alpha));
    return {{-(a + b) / std::sin(alpha), (a - b) / std::sin(alpha)}};
  }
} // namespace

TEST(DiscElasticity, LoadedArcFieldMatchesHondrosOnTheAxis)
{
  const double D = 0.05, R = 0.5 * D;
  for (const double alpha_deg : {5.0, 10.0, 20.0})
    {
      const double alpha = alpha_deg * M_PI / 180;
      const auto centre = disc_stress(0, 0, D, alpha);
      EXPECT_NEAR(centre[1], (std::sin(2 * alpha) - alpha) / std::sin(alpha), 1e-4) << alpha_deg;
      EXPECT_NEAR(centre[0], -(std::sin(2 * alpha) + alpha) / std::sin(alpha), 1e-4) << alpha_deg;
      for (const double x : {0.004, 0.0125, -0.0125, 0.02})
        {
          const auto s = disc_stress(x, 0, D, alpha);
          const auto h = hondros_axis(x, D, alpha);
          EXPECT_NEAR(s[0], h[0], 1e-4 * std::abs(h[0])) << alpha_deg << " deg, x = " << x;
          EXPECT_NEAR(s[1], h[1], 1e-4 * std::max(1.0, std::abs(h[1]))) << alpha_deg << " deg, x = " << x;
          EXPECT_NEAR(s[2], 0.0, 1e-9);
        }
      // Away from the arcs the rim carries no traction.
      for (double theta = alpha + 0.1; theta < M_PI - alpha - 0.09; theta += 0.1)
        {
          const double c = std::cos(theta), n = std::sin(theta);
          const auto s = disc_stress(R * c, R * n, D, alpha);
          EXPECT_NEAR(s[0] * c + s[2] * n, 0.0, 1e-6) << theta;
          EXPECT_NEAR(s[2] * c + s[1] * n, 0.0, 1e-6) << theta;
        }
      // A small gauge sees the point values.
      const auto g = gauge_stress_ratios(0.0125, 0, 1e-5, D, alpha);
      const auto h = hondros_axis(0.0125, D, alpha);
      EXPECT_NEAR(g[0], h[1], 1e-4);
      EXPECT_NEAR(g[1], -h[0], 1e-4 * std::abs(h[0]));
    }
  // A narrow arc is a point load.
  const auto narrow = disc_stress(0.0125, 0.003, D, 1e-4), point = disc_stress(0.0125, 0.003, D);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(narrow[k], point[k], 1e-5);
  EXPECT_THROW(disc_stress(0, 0, D, -0.1), std::invalid_argument);
  EXPECT_THROW(disc_stress(0, 0, D, M_PI / 2), std::invalid_argument);
}
