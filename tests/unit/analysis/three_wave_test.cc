#include <kolsky/analysis/three_wave.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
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
    double duration = 900e-6;     // record length
    double noise = 0;             // standard deviation of white noise on both channels
    double offset_a = 0, offset_b = 0; // bridge offsets of the channels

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
      std::mt19937 random(23);
      std::normal_distribution<double> gauss(0.0, 1.0);
      for (std::size_t k = 0; double(k) * dt < duration; ++k)
        {
          const double t = double(k) * dt;
          record.time.push_back(t);
          const double reflected = reflected_at_face(t - t_start - 2 * ta);
          record.incident.push_back(incident_at_face(t - t_start) +
                                    (reflected > 0 ? reflected_scale : 1.0) * reflected + offset_a +
                                    noise * gauss(random));
          record.transmitted.push_back(transmitted_at_face(t - t_start - ta - tb) + offset_b + noise * gauss(random));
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
  // The reflected wave already under way when its window opens (here 14 us
  // before, as if gauge A were 5 % nearer the face than the setup says; a
  // dispersed reflection's early part does the same): the record there holds
  // 13 % of the peak, but the incident wave is over, so nothing overlaps it.
  Synthetic early = fits;
  early.setup.gauge_a_to_specimen *= 1.05;
  const auto e = analyse_three_waves(early.record, early.setup);
  EXPECT_LT(e.incident_duration, 2 * early.setup.gauge_a_to_specimen / early.setup.incident_bar.wave_speed());
  EXPECT_FALSE(e.waves_overlap);
  EXPECT_EQ(e.warning.find("has not ended"), std::string::npos) << e.warning;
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

TEST(ThreeWave, FindsTheFrontAfterALongNoisyPreTrigger)
{
  // A 1 ms pre-trigger (more than the 2 L_A / c0 = 289 us within which the
  // pulse used to be sought), white noise of 0.25 % of the incident peak, a
  // bridge offset on each channel and spikes of twice the pulse in the
  // pre-trigger, each one sample long.
  Synthetic s;
  s.t_start = 1000e-6;
  s.duration = 1900e-6;
  s.noise = 1e-6;
  s.offset_a = 30e-6;
  s.offset_b = -12e-6;
  s.setup.remove_baseline = true;
  s.setup.end_with_pulse = true;
  s.build();
  for (std::size_t k : {1000u, 4000u, 7777u})
    s.record.incident[k] += (k % 2 ? 1 : -1) * 800e-6;
  const auto r = analyse_three_waves(s.record, s.setup);
  // The foot: the sin^2 toe reaches the two-deviation stop (0.5 % of the
  // peak) 2.7 us after the pulse starts; noise moves the stop by a few samples.
  EXPECT_NEAR(r.gauge_a_front_time, s.t_start, 4e-6);
  EXPECT_NEAR(r.incident_baseline, s.offset_a, 0.1e-6);
  EXPECT_NEAR(r.transmitted_baseline, s.offset_b, 0.1e-6);
  EXPECT_NEAR(r.incident_noise, s.noise, 0.05e-6);
  EXPECT_GT(r.pretrigger_samples, 9000u);
  EXPECT_NE(r.front_method.find("pre-trigger"), std::string::npos) << r.front_method;
  // Until the pulse is back within the threshold, five deviations (1.25 %
  // of the peak), which the sin^2 tail crosses 4.3 us before it ends.
  EXPECT_NEAR(r.incident_duration, s.T - 4.3e-6 - 2.7e-6, 3e-6);
  // The transmitted front: after (L_A + L_B) / c0 and the specimen's 10 us.
  // Its peak is 120 noise deviations, so that two of them (its foot) are
  // 1.7 % of it, which sin^2 reaches 5 us after it starts.
  const double c = s.setup.incident_bar.wave_speed();
  EXPECT_NEAR(r.gauge_b_front_time, s.t_start + (0.75 + 0.375) / c + s.delay + 5e-6, 3e-6);
  // The peak force of both faces is E A 0.3 400e-6; the noise of
  // P = (P1 + P2) / 2 is sqrt(3)/2 1e-6 E A, 0.7 % of it, and the largest of
  // the ~100 samples near the peak lies up to 3 deviations above: 3 %.
  const double ea = s.setup.incident_bar.youngs_modulus * s.setup.incident_bar.area;
  const double specimen = M_PI * 0.05 * 0.015;
  const double sigma_peak = 2 * ea * s.transmission * -s.amplitude / specimen;
  EXPECT_NEAR(r.dynamic_tensile_strength, sigma_peak, 0.03 * sigma_peak);
  // The top of sin^2 falls by two noise deviations (1.4 %) within
  // (T / pi) sqrt(0.014) = 4.5 us of the peak: the largest sample lies there.
  EXPECT_NEAR(r.time_of_peak + (r.gauge_a_front_time - s.t_start), s.delay + s.T / 2, 6e-6);
  // The window ends with the transmitted pulse, delay + T = 130 us after the
  // front less the 8 us its tail spends below five deviations (4 % of its
  // peak), not at the record's end 600 us later.
  EXPECT_GT(r.time.back(), 118e-6);
  EXPECT_LT(r.time.back(), 140e-6);
  EXPECT_TRUE(r.warning.empty()) << r.warning;
}

TEST(ThreeWave, RefusesAChannelOfTheWrongPolarity)
{
  Synthetic s;
  s.build();
  GaugeRecord a = s.record, b = s.record;
  for (double &v : a.incident)
    v = -v;
  for (double &v : b.transmitted)
    v = -v;
  for (const GaugeRecord *record : {&a, &b})
    {
      try
        {
          analyse_three_waves(*record, s.setup);
          ADD_FAILURE() << "a tensile pulse was analysed";
        }
      catch (const std::invalid_argument &e)
        {
          EXPECT_NE(std::string(e.what()).find(record == &a ? "gauge A is tensile" : "gauge B is tensile"),
                    std::string::npos)
            << e.what();
        }
    }
}

namespace
{
  /// A cylinder of known response between identical bars: elastic with
  /// modulus Es up to the flow stress sy, then perfectly plastic. The record
  /// is built from the 1-wave relations it obeys in equilibrium: given the
  /// incident wave eps_i at the face, eps_t = -sigma A_s / (E A_b), eps_r =
  /// eps_t - eps_i, and the specimen's rate 2 c eps_r / L drives sigma.
  struct Cylinder
  {
    double Es = 70e9, sy = 300e6, L = 0.005, d = 0.01;
    double t_start = 50e-6, dt = 0.1e-6;
    ThreeWaveSetup setup;
    GaugeRecord record;
    std::vector<double> tau, er, et, rate, strain; // the response on a grid of dt / 10
    double plateau_rate = 0;

    static double incident(double t)
    {
      // -1e-3 with 10 us sin^2 ramps either side of an 80 us flat top.
      if (t <= 0 || t >= 100e-6)
        return 0.0;
      const double ramp = t < 10e-6 ? std::pow(std::sin(M_PI * t / 20e-6), 2)
                          : t > 90e-6 ? std::pow(std::sin(M_PI * (100e-6 - t) / 20e-6), 2)
                                      : 1.0;
      return -1e-3 * ramp;
    }

    double at(const std::vector<double> &v, double t) const
    {
      const double h = dt / 10, s = t / h;
      if (s <= 0 || s >= double(v.size() - 1))
        return 0.0;
      const auto i = std::size_t(s);
      return v[i] + (s - double(i)) * (v[i + 1] - v[i]);
    }

    void build()
    {
      setup.specimen = SpecimenShape::cylinder;
      setup.specimen_diameter = d;
      setup.specimen_length = L;
      setup.incident_bar.area = setup.transmitted_bar.area = M_PI * 0.01 * 0.01;
      const double E = setup.incident_bar.youngs_modulus, c = setup.incident_bar.wave_speed();
      const double k = M_PI * d * d / 4 / (E * setup.incident_bar.area);
      plateau_rate = 2 * c * (1e-3 - sy * k) / L;
      const double h = dt / 10;
      double sigma = 0, eps = 0;
      for (std::size_t i = 0; double(i) * h < 200e-6; ++i)
        {
          const double t = double(i) * h;
          const double r = 2 * c * (-sigma * k - incident(t)) / L;
          tau.push_back(t), et.push_back(-sigma * k), er.push_back(-sigma * k - incident(t));
          rate.push_back(r), strain.push_back(eps);
          // Explicit steps of 10 ps against the 5.8 us time constant
          // E_s 2 c k / L of the specimen between the bars.
          for (int sub = 0; sub < 1000; ++sub)
            {
              const double ts = t + sub * h / 1000;
              const double rs = 2 * c * (-sigma * k - incident(ts)) / L;
              if (sigma < sy || rs < 0)
                sigma = std::min(sy, sigma + Es * rs * h / 1000);
              eps += rs * h / 1000;
            }
        }
      const double ta = setup.gauge_a_to_specimen / c, tb = setup.gauge_b_to_specimen / c;
      for (std::size_t j = 0; double(j) * dt < 700e-6; ++j)
        {
          const double t = double(j) * dt;
          record.time.push_back(t);
          record.incident.push_back(incident(t - t_start) + at(er, t - t_start - 2 * ta));
          record.transmitted.push_back(at(et, t - t_start - ta - tb));
        }
    }
  };
} // namespace

TEST(ThreeWave, ACylinderOfKnownModulusAndFlowStress)
{
  Cylinder s;
  s.setup.end_with_pulse = true;
  s.build();
  const auto r = analyse_three_waves(s.record, s.setup);
  const auto &c = r.compression;
  ASSERT_LT(r.time.back(), 190e-6); // within the generator's 200 us
  ASSERT_EQ(c.stress[2].size(), r.time.size());
  // Equal forces: the three forms agree, and the flow stress is the peak.
  for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(c.peak_stress[k], s.sy, 2e-3 * s.sy) << k;
      EXPECT_NEAR(c.mean_strain_rate[k], s.plateau_rate, 0.01 * s.plateau_rate) << k;
      EXPECT_NEAR(c.plateau_stress[k], s.sy, 2e-3 * s.sy) << k;
    }
  // The plateau rate 2 c (1e-3 - sy A_s / (E A_b)) / L = 1332 /s.
  EXPECT_NEAR(s.plateau_rate, 1332, 5);
  // The strain is the generator's own integral of its rate, on a grid ten
  // times finer; the loading's slope is Es.
  double worst = 0;
  for (std::size_t i = 0; i < r.time.size(); ++i)
    worst = std::max(worst, std::abs(c.strain[2][i] - s.at(s.strain, r.time[i])));
  EXPECT_LT(worst, 2e-3 * c.final_strain[2]);
  EXPECT_NEAR(c.modulus_fit, s.Es, 0.02 * s.Es);
  // A disc's quantities do not apply: no sigma_dot / E_s.
  EXPECT_TRUE(std::isnan(r.strain_rate));
  EXPECT_EQ(r.specimen, SpecimenShape::cylinder);
}

TEST(ThreeWave, AFlattenedDiscTakesHondrosCentreStress)
{
  Synthetic plain, flat;
  flat.setup.specimen = SpecimenShape::flattened_disc;
  flat.setup.flattening_deg = 20;
  plain.build();
  flat.build();
  const auto a = analyse_three_waves(plain.record, plain.setup);
  const auto b = analyse_three_waves(flat.record, flat.setup);
  // Hondros at the centre: (sin 2 alpha - alpha) / sin alpha, alpha = 10 deg.
  const double alpha = 10 * M_PI / 180;
  EXPECT_NEAR(b.dynamic_tensile_strength / a.dynamic_tensile_strength,
              (std::sin(2 * alpha) - alpha) / std::sin(alpha), 1e-5);
}

TEST(ThreeWave, WarnsWhenTheTransmittedFrontComesTooEarly)
{
  // Gauge B told 0.2 m farther than it is: the transmitted front then comes
  // 0.2 m / c0 - 10 us (the specimen's delay) = 28.5 us before the distances
  // allow.
  Synthetic s;
  s.build();
  EXPECT_EQ(analyse_three_waves(s.record, s.setup).warning.find("transmitted front"), std::string::npos);
  s.setup.gauge_b_to_specimen += 0.2;
  const auto r = analyse_three_waves(s.record, s.setup);
  EXPECT_NE(r.warning.find("the transmitted front reaches gauge B 28."), std::string::npos) << r.warning;
}
