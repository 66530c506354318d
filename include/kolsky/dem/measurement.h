#pragma once

#include <kolsky/dem/model.h>

#include <array>
#include <vector>

namespace kolsky::dem
{
  /// A strain gauge on the specimen, as PFC's measurement circle: the
  /// particles whose centres lie within `radius` of `centre` when it is made.
  /// Its strain is the displacement gradient fitted by least squares to their
  /// displacements since then, u(X) = u0 + G (X - X0), symmetrised.
  class StrainGauge
  {
  public:
    StrainGauge(const Model &model, Vec2 centre, double radius);
    /// {eps_xx, eps_yy, eps_xy} now (tension positive).
    std::array<double, 3> strain(const Model &model) const;
    std::size_t particle_count() const { return members_.size(); }
    Vec2 centre() const { return centre_; }

  private:
    Vec2 centre_;
    std::vector<std::uint32_t> members_;
    std::vector<double> x0_, y0_;
  };

  /// Average stress of every particle, {sigma_xx, sigma_yy, sigma_xy} [Pa],
  /// tension positive: sigma = (1/V) sum over its contacts of the branch
  /// vector (centre to contact point) times the contact force on it, V the
  /// disk's volume pi R^2 t. Bonded and unbonded contacts and walls count.
  std::vector<std::array<double, 3>> particle_stress(const Model &model);
} // namespace kolsky::dem
