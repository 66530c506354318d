#pragma once

// Where a specimen loaded between two faces is in force equilibrium: the
// samples whose face forces F_a and F_b agree, |eta| = |2 (F_a - F_b) /
// (F_a + F_b)| within a tolerance, as the static solutions that turn the
// forces and the gauges' strains into a stress and elastic constants assume.

#include <cstddef>
#include <limits>
#include <vector>

namespace kolsky::analysis
{
  /// Which samples count, besides |eta| <= tolerance: time in [from, until]
  /// and the load (F_a + F_b) * scale in [low, high].
  struct EquilibriumLimits
  {
    double tolerance = 0.05;
    double from = -std::numeric_limits<double>::infinity(); ///< [s]
    double until = std::numeric_limits<double>::infinity(); ///< [s]
    double scale = 1;                                       ///< e.g. the stress a unit force sum makes [1/m^2]
    double low = -std::numeric_limits<double>::infinity();  ///< of the scaled load
    double high = std::numeric_limits<double>::infinity();  ///< of the scaled load
  };

  /// The indices of the samples in equilibrium within `limits`, increasing.
  std::vector<std::size_t> equilibrium_samples(const std::vector<double> &time, const std::vector<double> &force_a,
                                               const std::vector<double> &force_b, const EquilibriumLimits &limits);

  /// The first sample of the largest positive force sum F_a + F_b among the
  /// samples up to `until` [s]; `found` false when no sum is positive.
  struct ForcePeak
  {
    bool found = false;
    std::size_t index = 0;
    double force_sum = 0; ///< [N]
  };
  ForcePeak peak_force_sum(const std::vector<double> &time, const std::vector<double> &force_a,
                           const std::vector<double> &force_b, double until);
} // namespace kolsky::analysis
