#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace kolsky::analysis
{
  /// When a strain gauge glued across the loading axis of a Brazilian disc
  /// ruptures. A crack that runs under the gauge opens inside its length, so
  /// the gauge reads a sudden rise on top of the elastic strain (and drops
  /// once its foil tears): the paper reads the rupture times off that rise.
  /// A fixed strain level cannot tell that rise from elastic strain, which
  /// differs from gauge to gauge with the stress state and the grains under
  /// it. So each gauge is measured against itself: its
  /// compliance C is fitted (least squares through the origin, eps = C sigma)
  /// while the disc is loaded elastically, and it has ruptured when its strain
  /// first exceeds (1 + departure) C sigma(t).
  struct GaugeRuptureSettings
  {
    /// The fit uses samples with fit_low <= sigma / peak <= fit_high before the peak.
    double fit_low = 0.1, fit_high = 0.5;
    /// Relative excess over the elastic strain that counts as rupture.
    double departure = 0.25;
    /// Rupture is looked for while sigma >= search_from * peak (from the
    /// rise to the unloading past the peak): below that the elastic strain is
    /// small and its noise a large part of it, and an unloaded disc rings.
    double search_from = 0.2;
  };

  struct GaugeRupture
  {
    bool found = false;
    double time = 0;            ///< s, interpolated between the samples either side
    double compliance = 0;      ///< C, 1/Pa
    std::size_t fit_samples = 0;
    double fit_relative_rms = 0; ///< rms of eps - C sigma over the fit, relative to the rms of eps
    std::string why_not;        ///< when not found
  };

  /// time, strain (tension positive) and the disc's tensile stress sigma at
  /// the same instants. Throws std::invalid_argument when the lengths differ.
  GaugeRupture gauge_rupture(const std::vector<double> &time, const std::vector<double> &strain,
                             const std::vector<double> &stress, const GaugeRuptureSettings &settings);

  /// Crack velocity between two gauges a distance apart that ruptured at t_a
  /// then t_b; NaN when either time is missing or t_b <= t_a (the crack did
  /// not run from the first gauge to the second).
  double crack_velocity(double distance, double t_a, double t_b);
} // namespace kolsky::analysis
