#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace kolsky::analysis
{
  /// The stress of a disc of diameter D loaded along x, in units of sigma_t =
  /// 2 P / (pi D t) with P the resultant of each load: {sigma_xx, sigma_yy,
  /// sigma_xy} at (x, y).
  /// - half_angle = 0: two opposite point loads at (+-D/2, 0) (Flamant's
  ///   solution for each load plus a uniform tension).
  /// - half_angle = alpha > 0: a uniform radial pressure on the two arcs within
  ///   alpha of the axis (Hondros), the usual model of a flattened disc whose
  ///   flats span the loading angle 2 alpha. It is the sum of the point-load
  ///   fields along every diameter through the arcs, so it is exact for that
  ///   pressure; at the centre it gives sigma_yy = (sin 2a - a) / sin a and
  ///   sigma_xx = -(sin 2a + a) / sin a.
  std::array<double, 3> disc_stress(double x, double y, double diameter, double half_angle = 0);

  /// The mean of that stress over a gauge circle of radius r at (x, y), by
  /// quadrature: {p, q} with mean sigma_yy = p sigma_t and mean sigma_xx =
  /// -q sigma_t. A small gauge at x on the axis of a point-loaded disc gives
  /// {1, D (2/(D - 2x) + 2/(D + 2x)) - 1}.
  std::array<double, 2> gauge_stress_ratios(double x, double y, double radius, double diameter,
                                            double half_angle = 0);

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
