#include <kolsky/analysis/crack_pattern.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

using namespace kolsky::analysis;

TEST(CrackPattern, StripAreaMatchesTheClosedForms)
{
  const double R = 0.025;
  EXPECT_NEAR(disc_strip_area(R, R, R), M_PI * R * R, 1e-9 * R * R);
  for (double h : {0.1 * R, 0.37 * R, 0.9 * R})
    {
      // |y| < h: 2 (h sqrt(R^2 - h^2) + R^2 asin(h / R)).
      const double exact = 2 * (h * std::sqrt(R * R - h * h) + R * R * std::asin(h / R));
      EXPECT_NEAR(disc_strip_area(R, h, R), exact, 1e-8 * R * R);
    }
  // |x| < a cuts two circular segments of area R^2 acos(a/R) - a sqrt(R^2 - a^2).
  const double a = 0.8 * R;
  const double segment = R * R * std::acos(a / R) - a * std::sqrt(R * R - a * a);
  EXPECT_NEAR(disc_strip_area(R, R, a), M_PI * R * R - 2 * segment, 1e-8 * R * R);
}

TEST(CrackPattern, UniformCracksShowNoPreference)
{
  // Cracks scattered uniformly over the disc: every share must equal the
  // corresponding area share, within binomial noise.
  const double R = 0.01;
  const SplittingGeometry g{R, R, 0.2 * R, 0.2 * R};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-R, R);
  std::vector<CrackPoint> cracks;
  while (cracks.size() < 200000)
    {
      const double x = u(rng), y = u(rng);
      if (x * x + y * y < R * R)
        cracks.push_back({double(cracks.size()), x, y, false});
    }
  const auto p = measure_splitting(cracks, g);
  const double n = double(cracks.size());
  const auto within = [n](double observed, double expected) {
    return std::abs(observed - expected) < 4 * std::sqrt(expected * (1 - expected) / n);
  };
  EXPECT_TRUE(within(p.central_tension_count / n, 0.25)); // r < R/2 holds a quarter of the area
  const double segment = R * R * std::acos(0.8) - 0.8 * R * std::sqrt(R * R - 0.64 * R * R);
  EXPECT_TRUE(within(p.contact_zone_count / n, 2 * segment / (M_PI * R * R)));
  const double outside = n - p.contact_zone_count;
  EXPECT_TRUE(std::abs(p.axial_band_tension_share - p.axial_band_area_share) <
              4 * std::sqrt(p.axial_band_area_share * (1 - p.axial_band_area_share) / outside));
  EXPECT_GT(p.axial_band_area_share, 0.2);
  EXPECT_LT(p.axial_band_area_share, 0.35);
  // The cracks' principal axes are the region's: |x| < 0.8 R of the disc,
  // across the loading axis, to sampling noise.
  EXPECT_NEAR(p.axis_angle, 90.0, 3.0);
  EXPECT_NEAR(p.axis_elongation, p.uniform_axis_elongation, 0.01);
}

TEST(CrackPattern, UniformAxesMatchTheRegionsSecondMoments)
{
  // Second moments of |x| < a of a disc, integrated here by the midpoint
  // rule across x (a chord of half-length h = sqrt(R^2 - x^2) holds 2 h x^2 dx
  // and (2/3) h^3 dx), against the code's closed form.
  const double R = 0.02;
  const auto moments = [R](double a) {
    const int n = 20000;
    const double dx = 2 * a / n;
    double ixx = 0, iyy = 0;
    for (int k = 0; k < n; ++k)
      {
        const double x = -a + (k + 0.5) * dx, h = std::sqrt(std::max(0.0, R * R - x * x));
        ixx += 2 * h * x * x * dx;
        iyy += 2.0 / 3.0 * h * h * h * dx;
      }
    return std::sqrt(iyy / ixx);
  };
  for (double a : {0.2 * R, 0.74 * R, 0.95 * R})
    {
      const auto p = measure_splitting({{0, 0, 0, false}}, SplittingGeometry{R, R, R - a, 0.1 * R});
      EXPECT_EQ(p.uniform_axis_angle, 90.0);
      EXPECT_NEAR(p.uniform_axis_elongation, moments(a), 1e-6);
    }
  // The whole disc has no direction.
  const auto whole = measure_splitting({{0, 0, 0, false}}, SplittingGeometry{R, R, 0, 0.1 * R});
  EXPECT_NEAR(whole.uniform_axis_elongation, 1.0, 1e-5);
}

TEST(CrackPattern, PrincipalAxisOfALineOfCracks)
{
  // Points spread uniformly along a segment of length L at 25 degrees, with a
  // uniform scatter of width w across it: the variances are L^2/12 and
  // w^2/12, so the elongation is L / w.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const double L = 0.01, w = 0.002, c = std::cos(25 * M_PI / 180), s = std::sin(25 * M_PI / 180);
  std::vector<double> x, y;
  for (int k = 0; k < 100000; ++k)
    {
      const double along = L * u(rng), across = w * u(rng);
      x.push_back(0.003 + along * c - across * s);
      y.push_back(-0.001 + along * s + across * c);
    }
  const auto [angle, elongation] = principal_axis(x, y);
  EXPECT_NEAR(angle, 25.0, 0.3);
  EXPECT_NEAR(elongation, L / w, 0.05);
  // The mirror image lies at the same angle from the axis.
  for (double &v : y)
    v = -v;
  EXPECT_NEAR(principal_axis(x, y).first, 25.0, 0.3);
  EXPECT_TRUE(std::isnan(principal_axis({0, 1}, {0, 1}).first));
  EXPECT_TRUE(std::isinf(principal_axis({0, 1, 2}, {0, 2, 4}).second));
}

TEST(CrackPattern, InitiationSkipsContactZonesAndShear)
{
  const double R = 0.01;
  const SplittingGeometry g{R, R, 0.1 * 2 * R, 0.2 * R};
  std::vector<CrackPoint> cracks{
    {1e-6, -0.0097, 0.0001, false},  // crushing under the incident face
    {2e-6, 0.0095, -0.0002, false},  // and under the transmitted face
    {3e-6, 0.0010, 0.0040, true},    // shear: not part of the splitting crack
    {9e-6, -0.0005, 0.0002, false},  // later than the next one
    {4e-6, 0.0030, -0.0001, false},  // the splitting crack starts here
    {5e-6, 0.0020, 0.0001, false},   {6e-6, 0.0010, 0.0000, false},
    {7e-6, -0.0010, 0.0003, false},  {8e-6, -0.0040, 0.0032, false},
  };
  const auto p = measure_splitting(cracks, g);
  EXPECT_EQ(p.contact_zone_count, 2u);
  EXPECT_EQ(p.tension_count, 8u);
  ASSERT_TRUE(p.initiation_found);
  EXPECT_DOUBLE_EQ(p.initiation_time, 4e-6);
  EXPECT_DOUBLE_EQ(p.initiation_x, 0.0030);
  EXPECT_EQ(p.early_count, 5u);                  // at least five
  EXPECT_DOUBLE_EQ(p.early_median_abs_x, 0.002); // |x| of 4..8 us: 3, 2, 1, 1, 4 mm
  EXPECT_DOUBLE_EQ(p.axial_band_tension_share, 5.0 / 6.0); // y = 3.2 mm is outside |y| < 2 mm
  EXPECT_EQ(p.central_tension_count, 5u);                  // r < 5 mm: all six outside the zones but (-4, 3.2)

  const auto none = measure_splitting({{1e-6, -0.0097, 0, false}}, g);
  EXPECT_FALSE(none.initiation_found);
  EXPECT_EQ(none.contact_zone_count, 1u);
}

TEST(CrackPattern, RejectsImpossibleGeometry)
{
  EXPECT_THROW(measure_splitting({}, {0.01, 0.011, 0.001, 0.001}), std::invalid_argument); // face outside the disc
  EXPECT_THROW(measure_splitting({}, {0.01, 0.01, 0.01, 0.001}), std::invalid_argument);   // zones meet
  EXPECT_THROW(measure_splitting({}, {0.01, 0.01, 0.001, 0}), std::invalid_argument);
}

TEST(CrackPattern, MedianOfTheEarliestTenth)
{
  // 60 entries in reverse time order: the earliest tenth is the six with the
  // smallest times, values 54..59, whose upper median is 57.
  std::vector<double> time, value;
  for (int k = 0; k < 60; ++k)
    time.push_back(60.0 - k), value.push_back(k);
  const auto [median, count] = median_of_earliest(time, value);
  EXPECT_EQ(count, 6u);
  EXPECT_DOUBLE_EQ(median, 57.0);
  // Fewer than 50 entries: at least five of them, or all.
  EXPECT_EQ(median_of_earliest({3, 1, 2}, {30, 10, 20}).second, 3u);
  EXPECT_DOUBLE_EQ(median_of_earliest({3, 1, 2}, {30, 10, 20}).first, 20.0);
  EXPECT_TRUE(std::isnan(median_of_earliest({}, {}).first));
  EXPECT_THROW(median_of_earliest({1}, {}), std::invalid_argument);
}

TEST(MacroCrack, KeepsOnlyTheBondsBetweenTheTwoHalves)
{
  // Particles 0-2 form fragment 0 (intact bonds 0-1, 1-2), 3-4 fragment 1
  // (3-4), 5 broke loose (fragment 2) beside particle 4 only, and 6 broke
  // loose beside both halves (bonded to 2 and 3 before it broke).
  const std::vector<std::uint32_t> fragment_of{0, 0, 0, 1, 1, 2, 3};
  const std::vector<double> volume{3, 2, 0.5, 0.5};
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> intact{{0, 1}, {1, 2}, {3, 4}};
  // Crack k broke bond (first[k], second[k]).
  const std::vector<CrackPoint> cracks{{1e-6, -9e-3, 0, true},   // 0-2: inside fragment 0, the earliest
                                       {5e-6, 2e-3, 0, false},   // 2-3: straight across
                                       {6e-6, -1e-3, 0, false},  // 4-0: straight across
                                       {7e-6, 6e-3, 1e-4, true}, // 3-2: straight across, shear
                                       {2e-6, 8e-3, 0, false},   // 4-5: to a particle beside one half only
                                       {8e-6, 4e-3, 3e-4, false},   // 2-6: to the particle between the halves
                                       {9e-6, -7e-3, -5e-4, false}}; // 6-3: the same, on the other side
  const std::vector<std::uint32_t> first{0, 2, 4, 3, 4, 2, 6}, second{2, 3, 0, 2, 5, 6, 3};
  const auto m = measure_macro_crack(cracks, first, second, intact, fragment_of, volume);
  ASSERT_TRUE(m.found);
  EXPECT_EQ(m.members, (std::vector<std::size_t>{1, 2, 3, 5, 6}));
  EXPECT_EQ(m.count, 5u);
  EXPECT_DOUBLE_EQ(m.first_time, 5e-6);
  EXPECT_DOUBLE_EQ(m.first_x, 2e-3);
  EXPECT_DOUBLE_EQ(m.tension_share, 0.8);
  // At least five of the earliest: all five, |x| = 2, 1, 6, 4, 7 mm, median 4 mm.
  EXPECT_EQ(m.nucleation_count, 5u);
  EXPECT_DOUBLE_EQ(m.nucleation_median_abs_x, 4e-3);
  // Off the axis by |y| = 0, 0, 0.1, 0.3, 0.5 mm: median 0.1 mm.
  EXPECT_DOUBLE_EQ(m.median_abs_y, 1e-4);
  // With no band, only the bonds broken straight between the halves count.
  const auto line = measure_macro_crack(cracks, first, second, intact, fragment_of, volume, 0);
  EXPECT_EQ(line.members, (std::vector<std::size_t>{1, 2, 3}));
}

TEST(MacroCrack, NeedsASplit)
{
  const std::vector<CrackPoint> cracks{{1e-6, 0, 0, false}};
  const std::vector<std::uint32_t> a{0}, b{1};
  // The second fragment holds 5 % of the volume: a chip, not a split.
  const auto chip = measure_macro_crack(cracks, a, b, {}, {0, 1}, {19, 1});
  EXPECT_FALSE(chip.found);
  EXPECT_NE(chip.why_not.find("did not split"), std::string::npos);
  EXPECT_FALSE(measure_macro_crack(cracks, a, b, {}, {0, 0}, {20}).found);
  EXPECT_TRUE(measure_macro_crack(cracks, a, b, {}, {0, 1}, {12, 8}).found);
  EXPECT_THROW(measure_macro_crack(cracks, a, {}, {}, {0, 1}, {12, 8}), std::invalid_argument);
}
