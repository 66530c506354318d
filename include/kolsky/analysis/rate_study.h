#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace kolsky::analysis
{
  /// One run's scalar results by summary key (a row of a sweep's table).
  using RunFigures = std::map<std::string, double>;

  /// The summary keys a rate study reads.
  struct RateStudyKeys
  {
    /// the strain rate of a dynamic run: the paper's eqs. 4-5 (peak over its
    /// time, over the static modulus) by default
    std::string strain_rate = "strain_rate_secant_per_s";
    std::string dynamic_strength = "dynamic_tensile_strength_Pa";
    std::string static_strength = "static_tensile_strength_Pa";
  };

  /// One quantity against the strain rate: its law, the points it was fitted
  /// to, its parameters with standard errors and the fitted curve sampled.
  struct RateFit
  {
    std::string name;  ///< dif, d50, weibull_a, ...
    std::string law;   ///< the fitted law, in words
    std::string y_key; ///< the summary key (or how y is made from keys)
    std::string y_unit;
    std::vector<std::pair<std::string, double>> parameters, standard_errors;
    bool fitted = false; ///< false: too few points to fit at all (caveat says why)
    std::string caveat;  ///< empty when the data support every parameter
    std::vector<double> x, y;
    std::vector<double> curve_x, curve_y;
  };

  /// A figure of the static test over its runs (seeds).
  struct StaticFigure
  {
    std::string key;
    double mean = 0, standard_deviation = 0;
    std::size_t runs = 0;
  };

  struct RateStudy
  {
    std::vector<StaticFigure> statics;
    std::vector<RateFit> fits;
  };

  /// The fits of the paper's rate study over the dynamic runs of a sweep and
  /// the static runs beside it (doc/model.md 4, "Fits over a sweep"):
  /// - DIF = 1 + (rate / rate0)^alpha with DIF = strength / the static runs'
  ///   mean strength (paper eq. 16);
  /// - d50 = 1 / (a + b rate^c), the static runs at rate 0, where it is 1/a;
  /// - y = intercept + slope ln(rate) for the Weibull a and b, the four crack
  ///   shares, and the kinetic and slip (friction) energies per unit
  ///   thickness (J/m when the runs give `specimen.thickness_m`).
  /// A run that lacks a key, or whose value is not finite, is left out of
  /// that fit only; a fit with too few points says why instead of fitting.
  RateStudy fit_rate_study(const std::vector<RunFigures> &dynamic, const std::vector<RunFigures> &statics,
                           const RateStudyKeys &keys = {});
} // namespace kolsky::analysis
