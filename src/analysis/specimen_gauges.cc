#include <kolsky/analysis/specimen_gauges.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace kolsky::analysis
{
  GaugeRupture gauge_rupture(const std::vector<double> &time, const std::vector<double> &strain,
                             const std::vector<double> &stress, const GaugeRuptureSettings &s)
  {
    if (time.size() != strain.size() || time.size() != stress.size())
      throw std::invalid_argument("gauge_rupture: the time, strain and stress lists differ in length");
    if (!(0 <= s.fit_low && s.fit_low < s.fit_high && s.fit_high <= 1) || !(s.departure > 0) ||
        !(s.search_from >= 0 && s.search_from < 1))
      throw std::invalid_argument("gauge_rupture: expected 0 <= fit_low < fit_high <= 1, departure > 0 and "
                                  "0 <= search_from < 1");
    GaugeRupture r;
    if (time.empty())
      {
        r.why_not = "the record is empty";
        return r;
      }
    const std::size_t ip = std::size_t(std::max_element(stress.begin(), stress.end()) - stress.begin());
    const double peak = stress[ip];
    if (!(peak > 0))
      {
        r.why_not = "the disc was never in tension";
        return r;
      }
    double ss = 0, es = 0, ee = 0;
    for (std::size_t i = 0; i < ip; ++i)
      if (stress[i] >= s.fit_low * peak && stress[i] <= s.fit_high * peak)
        {
          ss += stress[i] * stress[i];
          es += strain[i] * stress[i];
          ee += strain[i] * strain[i];
          ++r.fit_samples;
        }
    if (r.fit_samples < 5)
      {
        r.why_not = "fewer than five samples load the disc between " + std::to_string(s.fit_low) + " and " +
                    std::to_string(s.fit_high) + " of its peak stress";
        return r;
      }
    r.compliance = es / ss;
    if (!(r.compliance > 0))
      {
        r.why_not = "the gauge is in compression while the disc is loaded: it is not across the loading axis";
        return r;
      }
    // sum (eps - C sigma)^2 = ee - 2 C es + C^2 ss = ee - C es at the least-squares C.
    r.fit_relative_rms = std::sqrt(std::max(0.0, ee - r.compliance * es) / ee);

    std::size_t from = 0;
    while (from < stress.size() && stress[from] < s.search_from * peak)
      ++from;
    const auto excess = [&](std::size_t i) { return strain[i] - (1 + s.departure) * r.compliance * stress[i]; };
    // The search ends once the disc has unloaded past the peak: a free disc
    // rings with no load on it, and any strain then is "above" C sigma.
    for (std::size_t i = from; i < time.size() && !(i > ip && stress[i] < s.search_from * peak); ++i)
      if (excess(i) > 0)
        {
          r.found = true;
          if (i == from)
            r.time = time[i];
          else
            {
              const double e0 = excess(i - 1), e1 = excess(i);
              r.time = time[i - 1] - e0 / (e1 - e0) * (time[i] - time[i - 1]);
            }
          return r;
        }
    std::ostringstream why;
    why << "the strain never rose " << 100 * s.departure << " % above the gauge's elastic response while the disc "
        << "was loaded";
    r.why_not = why.str();
    return r;
  }

  double crack_velocity(double distance, double t_a, double t_b)
  {
    return std::isfinite(t_a) && std::isfinite(t_b) && t_b > t_a ? std::abs(distance) / (t_b - t_a) : std::nan("");
  }
} // namespace kolsky::analysis
