#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace kolsky::analysis
{
  /// Damage omega(t) = sum over cracks so far of r_i l_i / sum over all cracks
  /// (paper eq. 13), evaluated at the given times. Crack times need not be
  /// sorted.
  std::vector<double> damage_curve(const std::vector<double> &crack_times, const std::vector<double> &crack_radius,
                                   const std::vector<double> &crack_length, const std::vector<double> &times);

  /// omega = 1 - exp(-(1/b) (t/a)^b) (paper eq. 14).
  struct WeibullFit
  {
    double a = 0; // s
    double b = 0; // 1
    double rms_residual = 0;
    double evaluate(double t) const;
  };
  /// Least squares in omega (Levenberg-Marquardt), started from the
  /// linearised fit ln(-ln(1-omega)) = b ln t - b ln a - ln b over the points
  /// with 0.02 <= omega <= 0.98. Throws std::invalid_argument with fewer than
  /// three usable points.
  WeibullFit fit_weibull_damage(const std::vector<double> &t, const std::vector<double> &omega);

  /// DIF = 1 + (rate / rate0)^alpha (paper eq. 16).
  struct DifFit
  {
    double reference_rate = 0; // rate0, 1/s
    double alpha = 0;
    double rms_residual = 0;
    double evaluate(double rate) const;
  };
  /// Least squares in DIF (Levenberg-Marquardt) from the log-linear start.
  DifFit fit_dif_law(const std::vector<double> &strain_rate, const std::vector<double> &dif);

  /// d50 = 1 / (a + b rate^c) (doc/model.md 4).
  struct FragmentSizeFit
  {
    double a = 0, b = 0, c = 0;
    double rms_residual = 0;
    double evaluate(double rate) const;
  };
  FragmentSizeFit fit_fragment_size_law(const std::vector<double> &strain_rate, const std::vector<double> &d50);

} // namespace kolsky::analysis
