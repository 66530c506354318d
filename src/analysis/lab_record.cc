#include <kolsky/analysis/lab_record.h>
#include <kolsky/analysis/three_wave.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace kolsky::analysis
{
  double ChannelCalibration::strain_per_unit() const
  {
    // The analysis wants compression negative: a record in which it reads
    // positive is flipped.
    const double flip = compression_sign > 0 ? -1.0 : 1.0;
    return flip * (volts ? bridge_voltage_to_strain(1.0, gauge_factor, excitation_volts, gain, active_arms) : 1.0);
  }

  std::string ChannelCalibration::describe() const
  {
    std::ostringstream s;
    if (volts)
      s << "volts: eps = 4 V / (N GF V_ex G), N " << active_arms << ", GF " << gauge_factor << ", V_ex "
        << excitation_volts << " V, G " << gain;
    else
      s << "strain";
    s << "; compression reads " << (compression_sign > 0 ? "positive" : "negative");
    return s.str();
  }

  std::vector<double> channel_strain(const std::vector<const std::vector<double> *> &gauges,
                                     const ChannelCalibration &calibration)
  {
    if (gauges.empty())
      throw std::invalid_argument("a channel needs at least one gauge column");
    const std::size_t n = gauges.front()->size();
    std::vector<double> strain(n, 0.0);
    const double scale = calibration.strain_per_unit() / double(gauges.size());
    for (const auto *g : gauges)
      {
        if (g->size() != n)
          throw std::invalid_argument("the gauges of one channel have columns of different lengths");
        for (std::size_t i = 0; i < n; ++i)
          strain[i] += scale * (*g)[i];
      }
    return strain;
  }

  namespace
  {
    std::vector<double> centred_average(const std::vector<double> &x, std::size_t half)
    {
      const std::size_t n = x.size();
      std::vector<double> prefix(n + 1, 0.0), y(n);
      for (std::size_t i = 0; i < n; ++i)
        prefix[i + 1] = prefix[i] + x[i];
      for (std::size_t i = 0; i < n; ++i)
        {
          const std::size_t h = std::min({half, i, n - 1 - i});
          y[i] = (prefix[i + h + 1] - prefix[i - h]) / double(2 * h + 1);
        }
      return y;
    }
  } // namespace

  std::vector<double> smooth_zero_phase(const std::vector<double> &signal, std::size_t width)
  {
    if (width <= 1 || signal.size() < 3)
      return signal;
    const std::size_t half = width / 2;
    return centred_average(centred_average(signal, half), half);
  }
} // namespace kolsky::analysis
