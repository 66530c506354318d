#include <kolsky/analysis/three_wave.h>
#include <kolsky/fem/dispersion.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <cmath>
#include <vector>

using namespace kolsky;

namespace
{
  /// A trapezoid with 8 us sin^2 ramps and a 40 us top, -500e-6 at the top.
  double trapezoid(double t)
  {
    if (t <= 0 || t >= 56e-6)
      return 0.0;
    const double x = std::min({t, 56e-6 - t, 8e-6});
    return -500e-6 * std::pow(std::sin(M_PI * x / 16e-6), 2);
  }

  double at(const std::vector<double> &v, double dt, double t)
  {
    const double s = t / dt;
    if (s <= 0 || s >= double(v.size() - 1))
      return 0.0;
    const auto i = std::size_t(s);
    return v[i] + (s - double(i)) * (v[i + 1] - v[i]);
  }
} // namespace

TEST(ThreeWaveDispersion, CorrectedWavesGiveTheFacesForces)
{
  // Steel bars of 20 mm, gauges 1.6 m and 1.0 m from the disc. The clean
  // trapezoid passes gauge A at 50 us and reaches the face dispersed by
  // Pochhammer-Chree (fem::propagate); the disc passes on 40 % of it 3 us
  // later in equilibrium (P1 = P2 = P), and the reflected and transmitted
  // waves disperse on their way to the gauges. Each wave is thus measured
  // where it is dispersed differently from where it acts.
  const double E = 210e9, rho = 7800, nu = 0.29, a = 0.01, dt = 0.1e-6, tg = 50e-6;
  const fem::DispersionCurve pc(fem::DispersionRelation::pochhammer_chree, E, rho, nu, a);
  // Whole numbers of samples over c0 (1.557 m and 1.038 m), so that the
  // shifts interpolate nothing: what remains is the dispersion's alone.
  const double LA = 3000 * dt * pc.c0(), LB = 2000 * dt * pc.c0();
  analysis::ThreeWaveSetup setup;
  setup.incident_bar.youngs_modulus = setup.transmitted_bar.youngs_modulus = E;
  setup.incident_bar.density = setup.transmitted_bar.density = rho;
  setup.incident_bar.area = setup.transmitted_bar.area = M_PI * a * a;
  setup.gauge_a_to_specimen = LA;
  setup.gauge_b_to_specimen = LB;
  setup.specimen_diameter = 0.02;
  setup.specimen_thickness = 0.01;
  const double EA = E * setup.incident_bar.area, c0 = pc.c0();

  // 1.6 ms: the highest frequencies run near the Rayleigh speed, 0.58 c0,
  // and reach the gauges up to 200 us after c0 would bring them.
  const std::size_t n = 16384;
  std::vector<double> gauge_incident(n), time(n);
  for (std::size_t i = 0; i < n; ++i)
    time[i] = double(i) * dt, gauge_incident[i] = trapezoid(time[i] - tg);
  const auto face_incident = fem::propagate(gauge_incident, dt, LA, pc); // on the record's clock
  std::vector<double> force(n), face_reflected(n), face_transmitted(n);
  for (std::size_t i = 0; i < n; ++i)
    {
      force[i] = -0.4 * EA * at(face_incident, dt, time[i] - 3e-6);
      face_transmitted[i] = -force[i] / EA;
      face_reflected[i] = face_transmitted[i] - face_incident[i];
    }
  const auto reflected = fem::propagate(face_reflected, dt, LA, pc);
  const auto transmitted = fem::propagate(face_transmitted, dt, LB, pc);
  // The gauges read nothing before a wave can have come (the phase-only
  // propagation leaves a floor of 1e-9 from its FFT there, and an early part
  // of about 10 us before each front).
  analysis::GaugeRecord record;
  record.time = time;
  for (std::size_t i = 0; i < n; ++i)
    {
      record.incident.push_back(gauge_incident[i] + (i > 6000 ? reflected[i] : 0.0));
      record.transmitted.push_back(i > 5000 ? transmitted[i] : 0.0);
    }

  // The worst |P1 - P| and |P2 - P| over the pulse, relative to the peak P.
  const double peak = *std::max_element(force.begin(), force.end());
  auto worst = [&](const analysis::ThreeWaveResult &r) {
    double w1 = 0, w2 = 0;
    for (std::size_t i = 0; i < r.time.size() && r.time[i] < 80e-6; ++i)
      {
        const double p = at(force, dt, r.time[i] + tg + LA / c0);
        w1 = std::max(w1, std::abs(r.force_incident_face[i] - p) / peak);
        w2 = std::max(w2, std::abs(r.force_transmitted_face[i] - p) / peak);
      }
    return std::make_pair(w1, w2);
  };
  const auto plain = analysis::analyse_three_waves(record, setup);
  ASSERT_NEAR(plain.gauge_a_front_time, tg, dt);
  setup.dispersion = [&](const std::vector<double> &w, double step, double distance, bool) {
    return fem::dispersive_shift(w, step, distance, pc);
  };
  const auto corrected = analysis::analyse_three_waves(record, setup);
  const auto [p1_plain, p2_plain] = worst(plain);
  const auto [p1_fixed, p2_fixed] = worst(corrected);
  std::cout << "worst |P - P_face| / P_peak: uncorrected P1 " << p1_plain << ", P2 " << p2_plain
            << "; corrected P1 " << p1_fixed << ", P2 " << p2_fixed << "\n";
  // Uncorrected, P1 adds an undispersed incident wave to a reflected one
  // dispersed over 2 L_A, wrong by most of the peak at the rise (77 %), and
  // P2 is wrong by the rounding of its rise and the ringing behind it (14 %).
  // Corrected, the phase shifts undo fem::propagate's exactly, and only what
  // the windows cut off remains: within 0.1 %.
  EXPECT_GT(p1_plain, 0.3);
  EXPECT_GT(p2_plain, 0.05);
  EXPECT_LT(p1_fixed, 1e-3);
  EXPECT_LT(p2_fixed, 1e-3);
}
