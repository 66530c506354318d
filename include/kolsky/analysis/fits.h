#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace kolsky::analysis
{
  /// How well a least-squares fit's data determine its parameters. The
  /// standard errors are the diagonal of s^2 (J^T J)^-1 at the optimum
  /// (s^2 = the residual sum of squares over the degrees of freedom), carried
  /// to each parameter's own scale to first order; they treat the residuals
  /// as independent, which understates them for a finely sampled curve such
  /// as a damage history, whose neighbouring points are not.
  struct FitQuality
  {
    std::size_t points = 0;             ///< data points the fit used
    std::size_t degrees_of_freedom = 0; ///< points minus parameters
    double rms_residual = 0;
    bool converged = false;
    /// Empty when the data determine every parameter; otherwise one
    /// sentence saying what they cannot support and what would help.
    std::string caveat;
    bool supported() const { return caveat.empty(); }
  };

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
    double a_error = 0, b_error = 0; ///< standard errors, s and 1
    FitQuality quality;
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
    double reference_rate_error = 0, alpha_error = 0; ///< standard errors, 1/s and 1
    FitQuality quality;
    double evaluate(double rate) const;
  };
  /// Least squares in DIF (Levenberg-Marquardt) from the log-linear start.
  /// Throws std::invalid_argument with fewer than two points of DIF > 1;
  /// two points fit exactly and give no uncertainty (quality.caveat).
  DifFit fit_dif_law(const std::vector<double> &strain_rate, const std::vector<double> &dif);

  /// d50 = 1 / (a + b rate^c) (doc/model.md 4).
  struct FragmentSizeFit
  {
    double a = 0, b = 0, c = 0;
    double rms_residual = 0;
    double a_error = 0, b_error = 0, c_error = 0; ///< standard errors, in the units of a, b, c
    FitQuality quality;
    double evaluate(double rate) const;
  };
  /// Least squares in d50; throws std::invalid_argument with fewer than three
  /// points or fewer than three distinct rates.
  FragmentSizeFit fit_fragment_size_law(const std::vector<double> &strain_rate, const std::vector<double> &d50);

  /// y = intercept + slope ln(rate): the trend of a quantity over strain
  /// rate where the paper gives no law (Weibull a and b, crack shares,
  /// energies). Ordinary least squares; the standard errors are those of a
  /// straight line with independent residuals.
  struct LogTrendFit
  {
    double intercept = 0; // y at rate 1 /s
    double slope = 0;     // change of y per e-fold of the rate
    double intercept_error = 0, slope_error = 0;
    FitQuality quality;
    double evaluate(double rate) const;
  };
  /// Throws std::invalid_argument with fewer than two points or a rate that
  /// is not positive; two points, or every point at one rate, give a caveat.
  LogTrendFit fit_log_trend(const std::vector<double> &strain_rate, const std::vector<double> &y);

} // namespace kolsky::analysis
