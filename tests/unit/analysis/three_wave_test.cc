#include <kolsky/analysis/three_wave.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace kolsky::analysis;

namespace
{
  // A smooth pulse on [0, T]: sin^2, so that its slope is continuous.
  double pulse(double t, double T)
  {
    return t <= 0 || t >= T ? 0.0 : std::pow(std::sin(M_PI * t / T), 2);
  }

  struct Synthetic
  {
    ThreeWaveSetup setup;
    GaugeRecord record;
    double amplitude = -400e-6; // incident strain (compression)
    double T = 120e-6;          // incident duration
    double t_start = 20e-6;     // incident front at gauge A
    // The specimen passes on a fraction of the incident wave as a delayed
    // copy; what it does not pass is reflected (equal bars).
    double transmission = 0.3;
    double delay = 10e-6;
    double unbalance = 0.0; // extra reflected strain breaking equilibrium
    double reflected_scale = 1.0; // a tensile reflected strain for its stress: E / E_tension of a bimodular bar

    double transmitted_at_face(double tau) const { return transmission * amplitude * pulse(tau - delay, T); }
    double incident_at_face(double tau) const { return amplitude * pulse(tau, T); }
    double reflected_at_face(double tau) const
    {
      return transmitted_at_face(tau) - incident_at_face(tau) + unbalance * amplitude * pulse(tau - delay, T);
    }

    void build()
    {
      setup.incident_bar.area = setup.transmitted_bar.area = M_PI * 0.025 * 0.025;
      const double c = setup.incident_bar.wave_speed();
      const double ta = setup.gauge_a_to_specimen / c, tb = setup.gauge_b_to_specimen / c;
      const double dt = 0.1e-6;
      for (double t = 0; t < 900e-6; t += dt)
        {
          record.time.push_back(t);
          const double reflected = reflected_at_face(t - t_start - 2 * ta);
          record.incident.push_back(incident_at_face(t - t_start) +
                                    (reflected > 0 ? reflected_scale : 1.0) * reflected);
          record.transmitted.push_back(transmitted_at_face(t - t_start - ta - tb));
        }
    }
  };
} // namespace

TEST(ThreeWave, RecoversKnownForcesInEquilibrium)
{
  Synthetic s;
  s.build();
  const auto r = analyse_three_waves(s.record, s.setup);
  EXPECT_NEAR(r.gauge_a_front_time, s.t_start, 0.2e-6);
  const double ea = s.setup.incident_bar.youngs_modulus * s.setup.incident_bar.area;
  const double specimen = M_PI * 0.05 * 0.015;
  double worst = 0, worst_t = 0;
  for (std::size_t i = 0; i < r.time.size(); ++i)
    {
      const double p = -ea * s.transmitted_at_face(r.time[i]); // both faces carry the transmitted force
      const double e = std::max(std::abs(r.force_incident_face[i] - p), std::abs(r.force_transmitted_face[i] - p));
      if (e > worst)
        worst = e, worst_t = r.time[i];
    }
  const double peak_force = -ea * s.transmission * s.amplitude;
  EXPECT_LT(worst, 2e-3 * peak_force) << "at " << worst_t << " s";
  EXPECT_NEAR(r.dynamic_tensile_strength, 2 * peak_force / specimen, 1e-3 * 2 * peak_force / specimen);
  EXPECT_NEAR(r.time_of_peak, s.delay + s.T / 2, 0.2e-6);
  // The least-squares line through sin^2(pi x / T) between its 10 % and 90 %
  // points, x = (T/pi) asin(sqrt(0.1)) .. (T/pi) asin(sqrt(0.9)), integrated
  // here on a fine grid independent of the record's sampling.
  const double x0 = s.T / M_PI * std::asin(std::sqrt(0.1)), x1 = s.T / M_PI * std::asin(std::sqrt(0.9));
  double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
  for (double x = x0; x <= x1; x += (x1 - x0) / 10000, ++m)
    {
      const double y = std::pow(std::sin(M_PI * x / s.T), 2);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
  const double expected_rate = 2 * peak_force / specimen * (m * sxy - sx * sy) / (m * sxx - sx * sx);
  EXPECT_NEAR(r.stress_rate_fit, expected_rate, 0.03 * expected_rate);
  EXPECT_NEAR(r.strain_rate, r.stress_rate_fit / 42.3e9, 1e-12);
  // In equilibrium the window covers the loaded part of the pulse.
  EXPECT_LT(r.eta_window_start, s.delay + 0.1 * s.T);
  EXPECT_GT(r.eta_window_end, s.delay + 0.9 * s.T);
  EXPECT_TRUE(r.warning.empty()) << r.warning;
}

TEST(ThreeWave, ABimodularBarTakesEachWavesModulusFromItsSign)
{
  // A bar half as stiff in tension: the reflected (tensile) wave carries its
  // stress with twice the strain, and the faces are still in equilibrium.
  Synthetic s;
  s.setup.incident_bar.tensile_youngs_modulus = 0.5 * s.setup.incident_bar.youngs_modulus;
  s.reflected_scale = 2.0;
  s.build();
  const auto r = analyse_three_waves(s.record, s.setup);
  const double ea = s.setup.incident_bar.youngs_modulus * s.setup.incident_bar.area;
  double worst = 0;
  for (std::size_t i = 0; i < r.time.size(); ++i)
    {
      const double p = -ea * s.transmitted_at_face(r.time[i]);
      worst = std::max(worst, std::abs(r.force_incident_face[i] - p));
    }
  EXPECT_LT(worst, 2e-3 * -ea * s.transmission * s.amplitude);
  // read as one modulus, the same record is far from equilibrium
  s.setup.incident_bar.tensile_youngs_modulus = std::nan("");
  const auto one = analyse_three_waves(s.record, s.setup);
  EXPECT_GT(std::abs(one.dynamic_tensile_strength / r.dynamic_tensile_strength - 1), 0.1);
}

TEST(ThreeWave, MeasuresAKnownImbalance)
{
  Synthetic s;
  s.unbalance = 0.06; // P1 = -EA(eps_in + eps_re) = P2 * (0.3 + 0.06) / 0.3 = 1.2 P2
  s.build();
  const auto r = analyse_three_waves(s.record, s.setup);
  const std::size_t mid = std::size_t((s.delay + s.T / 2) / 0.1e-6);
  // eta = 2 (P1 - P2) / (P1 + P2) = 2 (0.2) / 2.2
  EXPECT_NEAR(r.eta[mid], 0.4 / 2.2, 1e-3);
  EXPECT_NEAR(r.xi[mid], 0.1 / 2.2, 1e-3);
  EXPECT_TRUE(std::isnan(r.eta_window_start)); // never within 5 %
}

TEST(ThreeWave, FlagsOverlappingWavesAndBadRecords)
{
  Synthetic s;
  s.T = 400e-6; // longer than the 2 L_A / c = 289 us round trip
  s.build();
  const auto overlapping = analyse_three_waves(s.record, s.setup);
  EXPECT_FALSE(overlapping.warning.empty());
  EXPECT_TRUE(overlapping.waves_overlap);
  Synthetic fits; // the 120 us pulse ends well before its reflection returns
  fits.build();
  EXPECT_FALSE(analyse_three_waves(fits.record, fits.setup).waves_overlap);
  GaugeRecord flat{{0, 1, 2, 3, 4, 5, 6, 7, 8}, std::vector<double>(9, 0.0), std::vector<double>(9, 0.0)};
  EXPECT_THROW(analyse_three_waves(flat, s.setup), std::invalid_argument);
  GaugeRecord uneven = s.record;
  uneven.time[5] += 0.05e-6;
  EXPECT_THROW(analyse_three_waves(uneven, s.setup), std::invalid_argument);
}

TEST(ThreeWave, BridgeConversion)
{
  // Quarter bridge, GF 2, 10 V, gain 100: 1 V is 4 / (2 * 10 * 100) = 2e-3 strain.
  EXPECT_DOUBLE_EQ(bridge_voltage_to_strain(1.0, 2.0, 10.0, 100.0), 2e-3);
}

TEST(ThreeWave, AnalysesOnlyWhileTheSpecimenIsPresentAndFlagsARisingEnd)
{
  Synthetic s;
  s.build();
  const double c = s.setup.incident_bar.wave_speed();
  // The specimen leaves 40 us after the front reached it, while the
  // transmitted force still rises (its peak is at delay + T/2 = 70 us).
  s.setup.specimen_present_until = s.t_start + s.setup.gauge_a_to_specimen / c + 40e-6;
  const auto r = analyse_three_waves(s.record, s.setup);
  EXPECT_NEAR(r.time.back(), 40e-6, 0.2e-6);
  EXPECT_NEAR(r.time_of_peak, r.time.back(), 0.2e-6);
  EXPECT_NE(r.warning.find("still rises"), std::string::npos) << r.warning;

  Synthetic whole;
  whole.build();
  EXPECT_EQ(analyse_three_waves(whole.record, whole.setup).warning.find("still rises"), std::string::npos);
}

TEST(ThreeWave, FirstCrossingInterpolatesBetweenSamples)
{
  // s = 2 t sampled every 1 s crosses 3 at t = 1.5 exactly (a linear signal).
  const std::vector<double> t = {0, 1, 2, 3}, s = {0, 2, 4, 6};
  EXPECT_DOUBLE_EQ(first_crossing(t, s, 3.0), 1.5);
  EXPECT_DOUBLE_EQ(first_crossing(t, s, -1.0), 0.0); // above the level from the start
  EXPECT_TRUE(std::isnan(first_crossing(t, s, 6.0))); // reaches it, never exceeds it
}

TEST(ThreeWave, EquilibriumWindowsAroundThePeakAndLongest)
{
  // |eta| within 0.05 over samples 2-4 (around a peak at 3) and 7-11 (longer,
  // after it); sample 9 is masked out as unloaded only in the second case.
  const std::vector<double> time{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const std::vector<double> eta{0.5, 0.2, 0.04, -0.01, 0.05, 0.3, 0.2, 0.0, 0.01, -0.02, 0.03, -0.05, 0.4};
  const std::vector<bool> loaded(time.size(), true);
  const auto around = window_around(time, eta, loaded, 0.05, 3);
  EXPECT_EQ(around.first, 2);
  EXPECT_EQ(around.second, 4);
  const auto longest = longest_window(time, eta, loaded, 0.05);
  EXPECT_EQ(longest.first, 7);
  EXPECT_EQ(longest.second, 11);
  EXPECT_TRUE(std::isnan(window_around(time, eta, loaded, 0.05, 5).first)); // out of equilibrium there
  std::vector<bool> gap = loaded;
  gap[9] = false;
  const auto split = window_around(time, eta, gap, 0.05, 10);
  EXPECT_EQ(split.first, 10);
  EXPECT_EQ(split.second, 11);
  EXPECT_EQ(longest_window(time, eta, gap, 0.05).first, 2); // 2-4 is now the longest
}

TEST(ThreeWave, ThePeakWindowIsNullWhenTheFacesDisagreeOnlyAroundThePeak)
{
  // Equilibrium everywhere except over the middle of the pulse, where P1 is
  // 1.5 P2 (eta = 0.4, xi = 0.1): the longest window exists, the peak's not.
  Synthetic s;
  s.build();
  auto record = s.record;
  const double c = s.setup.incident_bar.wave_speed();
  const double ta = s.setup.gauge_a_to_specimen / c;
  const double peak_tau = s.delay + s.T / 2;
  for (std::size_t i = 0; i < record.time.size(); ++i)
    {
      const double tau = record.time[i] - s.t_start - 2 * ta; // face time of the reflected sample
      if (std::abs(tau - peak_tau) < 10e-6)
        record.incident[i] += 0.5 * s.transmission * s.amplitude;
    }
  const auto r = analyse_three_waves(record, s.setup);
  EXPECT_TRUE(std::isnan(r.eta_window_start));
  EXPECT_TRUE(std::isnan(r.xi_window_start));
  EXPECT_TRUE(std::isfinite(r.eta_longest_start));
  // Outside the disturbed stretch, and long.
  EXPECT_TRUE(r.eta_longest_end < peak_tau - 10e-6 || r.eta_longest_start > peak_tau + 10e-6);
  EXPECT_GT(r.eta_longest_end - r.eta_longest_start, 20e-6);
}
