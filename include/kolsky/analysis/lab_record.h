#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace kolsky::analysis
{
  /// How one recorder channel becomes engineering strain, tension positive
  /// (the convention of GaugeRecord): a bridge voltage through its gauge
  /// factor, excitation, gain and active arms, or a strain already; times the
  /// sign that makes a compressive wave negative.
  struct ChannelCalibration
  {
    bool volts = false;
    double gauge_factor = 2.0;
    double excitation_volts = 10.0;
    double gain = 1.0;
    unsigned active_arms = 1; ///< 1 quarter, 2 half, 4 full bridge (active axial gauges)
    /// The sign of a compressive wave in the record: -1 when compression
    /// reads negative (a bridge in the usual arrangement), +1 when it reads
    /// positive.
    double compression_sign = -1.0;
    /// Strain per unit of the record (per volt, or 1), with the sign.
    double strain_per_unit() const;
    /// One line for the summary: "volts: eps = 4 V / (N GF V_ex G) ...".
    std::string describe() const;
  };

  /// The mean of one or more gauges of one bar, each read through the same
  /// calibration: two gauges on opposite sides of a bar cancel its bending.
  /// All columns must have one length.
  std::vector<double> channel_strain(const std::vector<const std::vector<double> *> &gauges,
                                     const ChannelCalibration &calibration);

  /// A zero-phase smoothing: a centred moving average of `width` samples (odd;
  /// an even width is made odd by one more), run twice, so that the kernel is
  /// a symmetric triangle and no front or peak moves in time. Near the ends
  /// the window shrinks symmetrically. A sine of period P loses the factor
  /// (sin(pi w dt / P) / (w sin(pi dt / P)))^2 of its amplitude. width <= 1
  /// returns the signal.
  std::vector<double> smooth_zero_phase(const std::vector<double> &signal, std::size_t width);
} // namespace kolsky::analysis
