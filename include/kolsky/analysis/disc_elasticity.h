#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace kolsky::analysis
{
  /// The stress of a disc of diameter D under two opposite point loads along
  /// x at (+-D/2, 0) (Flamant's solution for each load plus a uniform
  /// tension), in units of sigma_t = 2 P / (pi D t): {sigma_xx, sigma_yy,
  /// sigma_xy} at (x, y).
  std::array<double, 3> disc_stress(double x, double y, double diameter);

  /// The mean of that stress over a gauge circle of radius r at (x, y), by
  /// quadrature: {p, q} with mean sigma_yy = p sigma_t and mean sigma_xx =
  /// -q sigma_t. A small gauge at x on the axis gives {1, D (2/(D - 2x) + 2/(D + 2x)) - 1}.
  std::array<double, 2> gauge_stress_ratios(double x, double y, double radius, double diameter);

  /// The elastic constants of a disc from a strain gauge whose mean stress is
  /// sigma_yy = p sigma_t, sigma_xx = -q sigma_t: with eps_yy = (p + nu q)
  /// sigma_t / E and eps_xx = -(q + nu p) sigma_t / E, the slopes a =
  /// d eps_yy / d sigma_t and b = -d eps_xx / d sigma_t (least squares
  /// through the origin) give E = (q^2 - p^2) / (b q - a p) and
  /// nu = (a q - b p) / (b q - a p).
  struct DiscElasticity
  {
    bool measured = false;
    std::string why_not;  ///< when not measured
    double modulus = 0;   ///< E, Pa
    double poisson = 0;   ///< nu
    std::size_t samples = 0;
    double relative_rms = 0; ///< rms misfit of the two linear laws over the rms strain
  };

  DiscElasticity fit_disc_elasticity(const std::vector<double> &sigma_t, const std::vector<double> &eps_xx,
                                     const std::vector<double> &eps_yy, std::array<double, 2> stress_ratios);
} // namespace kolsky::analysis
