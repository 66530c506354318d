#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace kolsky::dem
{
  struct Vec2
  {
    double x = 0.0;
    double y = 0.0;
  };

  /// Degrees of freedom a particle may have held at a prescribed velocity.
  /// A held dof keeps the velocity stored in vx / vy / omega: the kicks skip
  /// it, the drift moves it. Set the value with Model::fix_particle.
  enum Fixity : std::uint8_t
  {
    free_dofs  = 0,
    fix_x      = 1,
    fix_y      = 2,
    fix_rotation = 4,
    fix_all    = 7,
  };

  /// Rigid disks as structure-of-arrays (the hot loops stream through each
  /// field separately). Every extensive quantity carries the model
  /// thickness t: mass = rho pi R^2 t, inertia = m R^2 / 2.
  ///
  /// The prescribed velocity of a held dof is the value of vx / vy / omega
  /// itself (PFC convention), so that no extra arrays ride along in the
  /// update loops; `fixity` says which dofs are held.
  struct Particles
  {
    std::vector<double> x, y;          ///< centre [m]
    std::vector<double> vx, vy;        ///< velocity [m/s]
    std::vector<double> rotation;      ///< rotation angle [rad], counter-clockwise
    std::vector<double> omega;         ///< angular velocity [rad/s]
    std::vector<double> fx, fy;        ///< resultant contact force [N]
    std::vector<double> moment;        ///< resultant moment [N m]
    std::vector<double> radius;        ///< [m]
    std::vector<double> mass;          ///< [kg]
    std::vector<double> inertia;       ///< [kg m^2]
    std::vector<std::uint8_t> mineral; ///< index into ContactParameters::transgranular
    std::vector<std::int32_t> grain;   ///< grain id (contacts within one grain are TG)
    std::vector<std::uint8_t> fixity;  ///< Fixity bits

    std::size_t size() const { return x.size(); }

    /// Appends a disk at rest. Returns its index.
    std::size_t add(double x0, double y0, double r, double density, double thickness,
                    std::uint8_t mineral_id = 0, std::int32_t grain_id = 0)
    {
      const double m = density * M_PI * r * r * thickness;
      x.push_back(x0);
      y.push_back(y0);
      vx.push_back(0.0);
      vy.push_back(0.0);
      rotation.push_back(0.0);
      omega.push_back(0.0);
      fx.push_back(0.0);
      fy.push_back(0.0);
      moment.push_back(0.0);
      radius.push_back(r);
      mass.push_back(m);
      inertia.push_back(0.5 * m * r * r);
      mineral.push_back(mineral_id);
      grain.push_back(grain_id);
      fixity.push_back(free_dofs);
      return x.size() - 1;
    }

    void shrink_to_fit()
    {
      for (auto *v : {&x, &y, &vx, &vy, &rotation, &omega, &fx, &fy, &moment, &radius, &mass, &inertia})
        v->shrink_to_fit();
      mineral.shrink_to_fit();
      grain.shrink_to_fit();
      fixity.shrink_to_fit();
    }

    std::size_t bytes() const
    {
      return (x.capacity() + y.capacity() + vx.capacity() + vy.capacity() + rotation.capacity() +
              omega.capacity() + fx.capacity() + fy.capacity() + moment.capacity() +
              radius.capacity() + mass.capacity() + inertia.capacity()) * sizeof(double) +
             mineral.capacity() + fixity.capacity() + grain.capacity() * sizeof(std::int32_t);
    }
  };
} // namespace kolsky::dem
