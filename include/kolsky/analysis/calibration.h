#pragma once

#include <vector>

namespace kolsky::analysis
{
  /// The steps of `kolsky calibrate` (doc/calibrate.md): quasi-Newton in the
  /// logarithms of the parameters p_j and of the measured values y_i, with
  /// J_ij = d ln y_i / d ln p_j. Log space because the quasi-static response
  /// of a bonded-particle model is close to a power law in its scales: a
  /// strength is proportional to a strength scale (the contact model is
  /// positively homogeneous in force), E to a modulus scale, and nu a smooth
  /// function of a stiffness ratio; J then starts as those exponents and
  /// changes little, so that few runs reach the targets.
  using Matrix = std::vector<std::vector<double>>; ///< rows: targets; columns: parameters

  /// Broyden's rank-one ("good") update of J from one step: the J that maps
  /// the step made, dx = ln p1 - ln p0, onto the change measured,
  /// dy = ln y1 - ln y0, and is unchanged across directions orthogonal to dx.
  /// A zero step leaves J as it is.
  void broyden_update(Matrix &jacobian, const std::vector<double> &dx, const std::vector<double> &dy);

  struct LogStep
  {
    std::vector<double> values;   ///< the next parameters
    std::vector<bool> at_bound;   ///< a parameter the step would have taken past its bound
    bool shortened = false;       ///< the step was cut to the largest factor
  };

  /// The next parameters: the Gauss-Newton step in ln p for the residuals
  /// ln(target_i / measured_i) weighted by 1/ln(1 + tolerance_i) (each
  /// target counts in units of its tolerance), the least-norm one when the
  /// targets leave directions free; cut so that no parameter changes by
  /// more than `largest_factor` (> 1); parameters it would take past a bound
  /// are held at the bound and the step solved again for the others. All
  /// values, measured values, targets and bounds are > 0.
  LogStep log_newton_step(const Matrix &jacobian, const std::vector<double> &values,
                          const std::vector<double> &measured, const std::vector<double> &targets,
                          const std::vector<double> &tolerances, const std::vector<double> &lower,
                          const std::vector<double> &upper, double largest_factor);
} // namespace kolsky::analysis
