#include <kolsky/analysis/equilibrium.h>

#include <cmath>

namespace kolsky::analysis
{
  std::vector<std::size_t> equilibrium_samples(const std::vector<double> &time, const std::vector<double> &force_a,
                                               const std::vector<double> &force_b, const EquilibriumLimits &limits)
  {
    std::vector<std::size_t> window;
    for (std::size_t i = 0; i < time.size(); ++i)
      {
        const double sum = force_a[i] + force_b[i];
        const double load = sum * limits.scale;
        // A zero sum gives a NaN eta, which no tolerance admits.
        if (time[i] >= limits.from && time[i] <= limits.until && load >= limits.low && load <= limits.high &&
            std::abs(2 * (force_a[i] - force_b[i]) / sum) <= limits.tolerance)
          window.push_back(i);
      }
    return window;
  }

  ForcePeak peak_force_sum(const std::vector<double> &time, const std::vector<double> &force_a,
                           const std::vector<double> &force_b, double until)
  {
    ForcePeak peak;
    for (std::size_t i = 0; i < time.size(); ++i)
      if (time[i] <= until && force_a[i] + force_b[i] > peak.force_sum)
        peak = {true, i, force_a[i] + force_b[i]};
    return peak;
  }
} // namespace kolsky::analysis
