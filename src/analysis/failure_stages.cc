#include <kolsky/analysis/failure_stages.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kolsky::analysis
{
  namespace
  {
    /// Where f(t) first crosses `level` (upward when `rising`) at or after
    /// index `from`, interpolated linearly between the samples; NaN if never.
    double first_crossing(const std::vector<double> &t, const std::vector<double> &f, std::size_t from, double level,
                          bool rising)
    {
      for (std::size_t i = std::max<std::size_t>(from, 1); i < f.size(); ++i)
        {
          const bool before = rising ? f[i - 1] < level : f[i - 1] > level;
          const bool after = rising ? f[i] >= level : f[i] <= level;
          if (before && after)
            return t[i - 1] + (level - f[i - 1]) / (f[i] - f[i - 1]) * (t[i] - t[i - 1]);
        }
      return NAN;
    }
  } // namespace

  std::vector<double> crack_rate(const std::vector<double> &sorted, const std::vector<double> &times, double window)
  {
    std::vector<double> rate(times.size());
    for (std::size_t i = 0; i < times.size(); ++i)
      {
        const auto lo = std::lower_bound(sorted.begin(), sorted.end(), times[i] - 0.5 * window);
        const auto hi = std::lower_bound(sorted.begin(), sorted.end(), times[i] + 0.5 * window);
        rate[i] = double(hi - lo) / window;
      }
    return rate;
  }

  FailureStages find_failure_stages(const std::vector<double> &crack_times, const std::vector<double> &stress_time,
                                    const std::vector<double> &stress, const FailureStageRule &rule)
  {
    if (stress_time.size() != stress.size())
      throw std::invalid_argument("failure stages: the stress history's times and values differ in length");
    if (!(rule.rate_window > 0) || !(rule.initiation_share > 0 && rule.initiation_share < 1) ||
        !(rule.eruption_share > 0 && rule.eruption_share < 1) || !(rule.calm_share > 0 && rule.calm_share < 1) ||
        !(rule.release_share > 0 && rule.release_share < 1))
      throw std::invalid_argument("failure stages: the rule needs a positive window and shares between 0 and 1");
    FailureStages stages;
    std::vector<std::string> missing;

    std::vector<double> sorted = crack_times;
    std::sort(sorted.begin(), sorted.end());
    if (sorted.empty())
      missing.push_back("A-D: no crack");
    else
      {
        // A: the count reaches its share; the (k+1)-th crack is the k-th
        // crossing of the step function of the cumulative count.
        const std::size_t k = std::size_t(std::ceil(rule.initiation_share * double(sorted.size())));
        stages.initiation = sorted[std::min(sorted.size(), std::max<std::size_t>(k, 1)) - 1];
        // The rate on a clock of a quarter window from one window before the
        // first crack to one after the last.
        const double dt = 0.25 * rule.rate_window;
        std::vector<double> &t = stages.rate_time;
        for (double s = sorted.front() - rule.rate_window; s <= sorted.back() + rule.rate_window; s += dt)
          t.push_back(s);
        const std::vector<double> &rate = stages.rate = crack_rate(sorted, t, rule.rate_window);
        const std::size_t peak = std::size_t(std::max_element(rate.begin(), rate.end()) - rate.begin());
        stages.peak_crack_rate = rate[peak];
        stages.coalescence = t[peak];
        stages.propagation = first_crossing(t, rate, 0, rule.eruption_share * rate[peak], true);
        stages.branching = first_crossing(t, rate, peak, rule.calm_share * rate[peak], false);
        if (std::isnan(stages.branching))
          missing.push_back("D: the crack rate never falls below " + std::to_string(rule.calm_share) +
                            " of its peak after it");
      }
    if (stress.empty())
      missing.push_back("E: no stress history");
    else
      {
        const std::size_t peak = std::size_t(std::max_element(stress.begin(), stress.end()) - stress.begin());
        stages.peak_stress = stress[peak];
        stages.peak_stress_time = stress_time[peak];
        if (stress[peak] > 0)
          stages.crushing = first_crossing(stress_time, stress, peak, rule.release_share * stress[peak], false);
        if (std::isnan(stages.crushing))
          missing.push_back("E: the stress never falls below " + std::to_string(rule.release_share) +
                            " of its peak after it");
      }
    for (const auto &m : missing)
      stages.missing += (stages.missing.empty() ? "" : "; ") + m;
    return stages;
  }
} // namespace kolsky::analysis
