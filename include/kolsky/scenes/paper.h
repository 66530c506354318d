#pragma once

// The paper's reference figures (doc/model.md 5), which the scenes write
// beside their own results in the summary and on the console.

namespace kolsky::scenes::paper
{
  /// The simulated Test 1 of the SHPB. Its rates are its eqs. 4-5, peak over
  /// time of peak: 29.5 MPa / 78 us = 378 GPa/s, / 42.3 GPa = 9.0 /s, so
  /// they compare with the secant rates, not with the 10-90 % fit.
  namespace test1
  {
    constexpr double strength = 29.5e6, time_of_peak = 78e-6;           // Pa, s
    constexpr double stress_rate = 378e9, strain_rate = 9.0;            // Pa/s, 1/s
    constexpr double xi_window_start = 50e-6, xi_window_end = 106e-6;   // s
    constexpr double crack_velocity = 1136.0;                           // m/s, SG1 -> SG2
    constexpr int particles = 68693, grains = 2052;
  } // namespace test1

  /// The static tests the paper calibrated its rock against.
  namespace static_tests
  {
    constexpr double uniaxial_compressive_strength = 129.6e6; // Pa
    constexpr double tensile_strength = 13.3e6;               // Pa, the Brazilian test
    constexpr double elastic_modulus = 42.3e9;                // Pa
    constexpr double poisson_ratio = 0.21;
    constexpr double ig_tension_share = 0.72, tg_tension_share = 0.25; // of the Brazilian test's cracks
    constexpr double d50 = 104.4e-9;                                   // m^3
  } // namespace static_tests
} // namespace kolsky::scenes::paper
