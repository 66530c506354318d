#include <kolsky/analysis/lab_record.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace kolsky::analysis;

TEST(LabRecord, ChannelCalibrationAndPolarity)
{
  ChannelCalibration c;
  c.volts = true;
  c.gauge_factor = 2.0;
  c.excitation_volts = 5.0;
  c.gain = 500.0;
  c.active_arms = 2;
  // Half bridge: eps = 4 V / (2 * 2 * 5 * 500) = V / 2500.
  EXPECT_DOUBLE_EQ(c.strain_per_unit(), 1.0 / 2500);
  c.compression_sign = 1.0; // compression reads positive: flipped to negative
  EXPECT_DOUBLE_EQ(c.strain_per_unit(), -1.0 / 2500);
  ChannelCalibration strain;
  EXPECT_DOUBLE_EQ(strain.strain_per_unit(), 1.0);
}

TEST(LabRecord, TwoGaugesOfOneBarCancelItsBending)
{
  // Each gauge reads the axial strain plus or minus a bending strain.
  const std::vector<double> axial{0, -1e-4, -3e-4, -2e-4}, bending{0, 4e-5, -7e-5, 2e-5};
  std::vector<double> a, b;
  for (std::size_t i = 0; i < axial.size(); ++i)
    a.push_back(axial[i] + bending[i]), b.push_back(axial[i] - bending[i]);
  const auto mean = channel_strain({&a, &b}, ChannelCalibration{});
  for (std::size_t i = 0; i < axial.size(); ++i)
    EXPECT_NEAR(mean[i], axial[i], 1e-18);
  const std::vector<double> short_column{0, 1};
  EXPECT_THROW(channel_strain({&a, &short_column}, ChannelCalibration{}), std::invalid_argument);
}

TEST(LabRecord, ZeroPhaseSmoothingMovesNoPeakAndKeepsALine)
{
  // A line is kept exactly (a symmetric kernel), also at the ends.
  std::vector<double> line;
  for (int i = 0; i < 50; ++i)
    line.push_back(3.0 - 0.25 * i);
  const auto kept = smooth_zero_phase(line, 7);
  for (std::size_t i = 0; i < line.size(); ++i)
    EXPECT_NEAR(kept[i], line[i], 1e-12);
  // A sine of period P = 40 samples through a 7-sample average run twice
  // keeps (sin(pi 7 / 40) / (7 sin(pi / 40)))^2 of its amplitude, and its
  // phase: a one-sided filter would delay it by (7 - 1) / 2 samples a pass.
  const double P = 40;
  std::vector<double> wave;
  for (int i = 0; i < 400; ++i)
    wave.push_back(std::sin(2 * M_PI * i / P));
  const auto s = smooth_zero_phase(wave, 7);
  const double gain = std::pow(std::sin(M_PI * 7 / P) / (7 * std::sin(M_PI / P)), 2);
  for (int i = 100; i < 300; ++i)
    EXPECT_NEAR(s[std::size_t(i)], gain * wave[std::size_t(i)], 1e-12) << i;
  EXPECT_EQ(smooth_zero_phase(wave, 1), wave);
}
