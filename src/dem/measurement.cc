#include <kolsky/dem/measurement.h>

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace kolsky::dem
{
  StrainGauge::StrainGauge(const Model &model, Vec2 centre, double radius) : centre_(centre)
  {
    const Particles &p = model.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (std::hypot(p.x[i] - centre.x, p.y[i] - centre.y) <= radius)
        {
          members_.push_back(std::uint32_t(i));
          x0_.push_back(p.x[i]);
          y0_.push_back(p.y[i]);
        }
    if (members_.size() < 3)
      throw std::invalid_argument("a specimen strain gauge needs at least three particles in its circle; make it larger");
  }

  std::array<double, 3> StrainGauge::strain(const Model &model) const
  {
    // u_x = a + G_xx X + G_xy Y and u_y = b + G_yx X + G_yy Y, least squares,
    // with X, Y relative to the members' mean position.
    const Particles &p = model.particles();
    const std::size_t n = members_.size();
    double mx = 0, my = 0;
    for (std::size_t k = 0; k < n; ++k)
      mx += x0_[k] / double(n), my += y0_[k] / double(n);
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d bx = Eigen::Vector3d::Zero(), by = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < n; ++k)
      {
        const Eigen::Vector3d row(1.0, x0_[k] - mx, y0_[k] - my);
        const std::uint32_t i = members_[k];
        A += row * row.transpose();
        bx += row * (p.x[i] - x0_[k]);
        by += row * (p.y[i] - y0_[k]);
      }
    const auto solver = A.ldlt();
    const Eigen::Vector3d gx = solver.solve(bx), gy = solver.solve(by);
    return {{gx[1], gy[2], 0.5 * (gx[2] + gy[1])}};
  }

  std::vector<std::array<double, 3>> particle_stress(const Model &model)
  {
    const Particles &p = model.particles();
    const Contacts &c = model.contacts();
    std::vector<std::array<double, 3>> s(p.size(), std::array<double, 3>{{0.0, 0.0, 0.0}});
    // The resultant minus the particle-particle contacts is what walls exert.
    std::vector<double> rest_x(p.fx), rest_y(p.fy);
    auto add = [&](std::size_t i, double bx, double by, double fx, double fy) {
      s[i][0] += bx * fx;
      s[i][1] += by * fy;
      s[i][2] += 0.5 * (bx * fy + by * fx);
    };
    for (std::size_t k = 0; k < c.size(); ++k)
      {
        if (c.fx[k] == 0.0 && c.fy[k] == 0.0)
          continue;
        const std::uint32_t i = c.i[k], j = c.j[k];
        const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], d = std::hypot(dx, dy);
        const double nx = dx / d, ny = dy / d;
        const double overlap = p.radius[i] + p.radius[j] - d;
        const double ri = p.radius[i] - 0.5 * overlap, rj = p.radius[j] - 0.5 * overlap;
        add(i, ri * nx, ri * ny, c.fx[k], c.fy[k]);
        add(j, -rj * nx, -rj * ny, -c.fx[k], -c.fy[k]);
        rest_x[i] -= c.fx[k], rest_y[i] -= c.fy[k];
        rest_x[j] += c.fx[k], rest_y[j] += c.fy[k];
      }
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        const double f = std::hypot(rest_x[i], rest_y[i]);
        // A wall pushes the particle away from itself: the contact point lies
        // a radius against the force.
        if (f > 1e-12 * (std::abs(p.fx[i]) + std::abs(p.fy[i]) + 1e-300))
          add(i, -p.radius[i] * rest_x[i] / f, -p.radius[i] * rest_y[i] / f, rest_x[i], rest_y[i]);
        const double volume = M_PI * p.radius[i] * p.radius[i] * model.thickness();
        for (double &v : s[i])
          v /= volume;
      }
    return s;
  }
} // namespace kolsky::dem
