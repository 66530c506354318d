#pragma once

#include <deal.II/lac/vector.h>

#include <functional>
#include <vector>

namespace kolsky::fem
{
  /// dst = K src for a symmetric positive semi-definite K.
  using StiffnessProduct = std::function<void(const dealii::Vector<double> &src, dealii::Vector<double> &dst)>;

  /// An estimate of the largest eigenvalue of M⁻¹K (M diagonal, `mass`) over
  /// the dofs that are not `constrained`, that errs on the high side, for the
  /// stable step 2 / sqrt(λmax) of velocity Verlet (doc/model.md 3.1).
  ///
  /// Lanczos on M^-1/2 K M^-1/2 from a fixed random start (so the estimate,
  /// and the step, are the same every run), at most 120 steps, stopping when
  /// the Krylov space is exhausted. The largest Ritz value θ of the Lanczos
  /// matrix lies below λmax; the Ritz residual |β_m y_m| (y the Ritz vector)
  /// bounds θ's distance to an eigenvalue, and θ + |β_m y_m| is returned.
  ///
  /// deal.II has Utilities::LinearAlgebra::lanczos_largest_eigenvalue, which
  /// returns θ + β_m, the looser bound of Zhou et al. (2006) that does not
  /// weigh β_m with y_m. On the bars of the shipped scenes (fem1d p = 1..4,
  /// fem2d, axisymmetric; 10 to 120 steps) it is 21-40 % above λmax where
  /// θ + |β_m y_m| is within 0.06 %, which costs 9-15 % of the stable step and
  /// as many more steps; it also divides by zero when the Krylov space is
  /// exhausted before its k steps (bars of a few dofs). Hence this estimate.
  double largest_eigenvalue_estimate(const StiffnessProduct &apply_stiffness, const dealii::Vector<double> &mass,
                                     const std::vector<bool> &constrained);
} // namespace kolsky::fem
