#include <kolsky/core/input_error.h>
#include <kolsky/dem/contact_law.h>
#include <kolsky/dem/neighbour_list.h>
#include <kolsky/dem/walls.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kolsky::dem
{
  Vec2 closest_on_segment(Vec2 a, Vec2 b, Vec2 p)
  {
    const double ex = b.x - a.x, ey = b.y - a.y;
    const double l2 = ex * ex + ey * ey;
    double s = l2 > 0 ? ((p.x - a.x) * ex + (p.y - a.y) * ey) / l2 : 0.0;
    s = std::clamp(s, 0.0, 1.0);
    return {a.x + s * ex, a.y + s * ey};
  }

  std::size_t Walls::add(const WallSpec &spec)
  {
    if (!(spec.modulus > 0) || !(spec.stiffness_ratio > 0) || spec.friction < 0)
      throw core::InputError("DEM wall '" + spec.name + "': modulus and stiffness ratio must be positive");
    Wall w;
    w.spec = spec;
    walls_.push_back(w);
    return walls_.size() - 1;
  }

  void Walls::set_velocity(std::size_t id, Vec2 velocity)
  {
    Wall &w = walls_.at(id);
    if (w.spec.drive != WallDrive::prescribed)
      throw std::logic_error("set_wall_velocity on an externally driven wall");
    w.velocity = velocity;
  }

  void Walls::set_state(std::size_t id, Vec2 offset, Vec2 velocity)
  {
    Wall &w = walls_.at(id);
    w.travel += std::hypot(offset.x - w.offset.x, offset.y - w.offset.y);
    w.offset   = offset;
    w.velocity = velocity;
  }

  double Walls::moment(std::size_t id, Vec2 point) const
  {
    const Wall &w = walls_.at(id);
    return w.moment_origin - (point.x * w.force.y - point.y * w.force.x);
  }

  std::size_t Walls::contact_count(std::size_t id) const
  {
    std::size_t n = 0;
    for (std::size_t k = 0; k < wc_wall_.size(); ++k)
      if (wc_wall_[k] == id && (wc_fx_[k] != 0.0 || wc_fy_[k] != 0.0))
        ++n;
    return n;
  }

  void Walls::advance_prescribed(double dt)
  {
    for (Wall &w : walls_)
      if (w.spec.drive == WallDrive::prescribed)
        {
          w.offset.x += dt * w.velocity.x;
          w.offset.y += dt * w.velocity.y;
          w.travel += std::hypot(w.velocity.x, w.velocity.y) * dt;
        }
  }

  double Walls::max_travel() const
  {
    double t = 0;
    for (const Wall &w : walls_)
      t = std::max(t, w.travel);
    return t;
  }

  void Walls::segment(std::size_t w, Vec2 &a, Vec2 &b) const
  {
    const Wall &wall = walls_[w];
    a = {wall.spec.a.x + wall.offset.x, wall.spec.a.y + wall.offset.y};
    b = {wall.spec.b.x + wall.offset.x, wall.spec.b.y + wall.offset.y};
  }

  void Walls::find_candidates(const Particles &p, double reach)
  {
    std::vector<std::uint32_t> nw, np;
    std::vector<double> nfs;
    std::size_t old = 0;
    for (std::size_t w = 0; w < walls_.size(); ++w)
      {
        Vec2 a, b;
        segment(w, a, b);
        for (std::size_t q = 0; q < p.size(); ++q)
          {
            const Vec2 cp   = closest_on_segment(a, b, {p.x[q], p.y[q]});
            const double dx = p.x[q] - cp.x, dy = p.y[q] - cp.y;
            const double r  = p.radius[q] + reach;
            if (dx * dx + dy * dy >= r * r)
              continue;
            const std::uint64_t k = pair_key(std::uint32_t(w), std::uint32_t(q));
            while (old < wc_wall_.size() && pair_key(wc_wall_[old], wc_particle_[old]) < k)
              ++old;
            double fs = 0;
            if (old < wc_wall_.size() && pair_key(wc_wall_[old], wc_particle_[old]) == k)
              fs = wc_fs_[old];
            nw.push_back(std::uint32_t(w));
            np.push_back(std::uint32_t(q));
            nfs.push_back(fs);
          }
      }
    wc_wall_     = std::move(nw);
    wc_particle_ = std::move(np);
    wc_fs_       = std::move(nfs);
    wc_fx_.assign(wc_wall_.size(), 0.0);
    wc_fy_.assign(wc_wall_.size(), 0.0);
    wc_m_.assign(wc_wall_.size(), 0.0);
    for (Wall &w : walls_)
      w.travel = 0;
  }

  void Walls::contact_force(std::size_t k, Particles &p, double dt, double t, double viscous_damping,
                            double &slip_work, double &viscous_work)
  {
    Wall &wall            = walls_[wc_wall_[k]];
    const std::uint32_t q = wc_particle_[k];
    Vec2 a, b;
    segment(wc_wall_[k], a, b);
    const Vec2 cp   = closest_on_segment(a, b, {p.x[q], p.y[q]});
    const double dx = p.x[q] - cp.x, dy = p.y[q] - cp.y;
    const double r  = p.radius[q];
    const double d2 = dx * dx + dy * dy;
    const double kn = pfc_normal_stiffness(wall.spec.modulus, r, 0.0, t);
    if (d2 >= r * r || d2 == 0.0)
      {
        if (wc_fs_[k] != 0.0)
          slip_work += 0.5 * wc_fs_[k] * wc_fs_[k] * wall.spec.stiffness_ratio / kn;
        wc_fs_[k] = wc_fx_[k] = wc_fy_[k] = wc_m_[k] = 0;
        return;
      }
    const double d = std::sqrt(d2), nx = dx / d, ny = dy / d;
    const double g = d - r, dj = r + 0.5 * g;
    const double vs = -(p.vx[q] - wall.velocity.x) * ny + (p.vy[q] - wall.velocity.y) * nx - p.omega[q] * dj;
    const double ks = kn / wall.spec.stiffness_ratio;
    double Fn       = linear_contact(kn, ks, wall.spec.friction, g, vs * dt, wc_fs_[k], slip_work);
    double Fs       = wc_fs_[k];
    if (viscous_damping > 0)
      {
        const double vn = (p.vx[q] - wall.velocity.x) * nx + (p.vy[q] - wall.velocity.y) * ny;
        viscous_work += viscous_dashpots(2 * viscous_damping, p.mass[q], kn, ks, vn, vs, dt, Fn, Fs);
      }
    // force on the wall = +(Fn n + Fs s), on the particle the opposite
    const double fwx = Fn * nx - Fs * ny, fwy = Fn * ny + Fs * nx;
    wc_fx_[k] = -fwx;
    wc_fy_[k] = -fwy;
    wc_m_[k]  = dj * Fs;
    p.fx[q] -= fwx;
    p.fy[q] -= fwy;
    p.moment[q] += dj * Fs;
    wall.force.x += fwx;
    wall.force.y += fwy;
    const double xc = p.x[q] - dj * nx, yc = p.y[q] - dj * ny;
    wall.moment_origin += xc * fwy - yc * fwx;
  }

  void Walls::compute_forces(Particles &p, double dt, double thickness, double viscous_damping, double &slip_work,
                             double &viscous_work)
  {
    force_old_.resize(walls_.size());
    for (std::size_t w = 0; w < walls_.size(); ++w)
      {
        force_old_[w]           = walls_[w].force;
        walls_[w].force         = {0, 0};
        walls_[w].moment_origin = 0;
      }
    for (std::size_t k = 0; k < wc_wall_.size(); ++k)
      contact_force(k, p, dt, thickness, viscous_damping, slip_work, viscous_work);
    integrate_work();
  }

  void Walls::integrate_work()
  {
    for (std::size_t w = 0; w < walls_.size(); ++w)
      {
        Wall &wall = walls_[w];
        const double ux = wall.offset.x - wall.offset_at_forces.x, uy = wall.offset.y - wall.offset_at_forces.y;
        // work on the particles: the force on them is minus the force on the wall
        wall.work -= 0.5 * ((force_old_[w].x + wall.force.x) * ux + (force_old_[w].y + wall.force.y) * uy);
        wall.offset_at_forces = wall.offset;
      }
  }

  void Walls::add_strain_energy(const Particles &p, double thickness, double &strain) const
  {
    for (std::size_t k = 0; k < wc_wall_.size(); ++k)
      {
        const Wall &wall      = walls_[wc_wall_[k]];
        const std::uint32_t q = wc_particle_[k];
        Vec2 a, b;
        segment(wc_wall_[k], a, b);
        const Vec2 cp  = closest_on_segment(a, b, {p.x[q], p.y[q]});
        const double g = std::hypot(p.x[q] - cp.x, p.y[q] - cp.y) - p.radius[q];
        if (g < 0)
          {
            const double kn = pfc_normal_stiffness(wall.spec.modulus, p.radius[q], 0.0, thickness);
            const double ks = kn / wall.spec.stiffness_ratio;
            strain += 0.5 * kn * g * g + 0.5 * wc_fs_[k] * wc_fs_[k] / ks;
          }
      }
  }

  void Walls::reset_work()
  {
    for (Wall &w : walls_)
      w.work = 0;
  }

  void Walls::candidate_stiffness(std::size_t k, const Particles &p, double thickness, double &translational,
                                  double &rotational) const
  {
    const WallSpec &w = walls_[wc_wall_[k]].spec;
    const double R    = p.radius[wc_particle_[k]];
    const double kn   = pfc_normal_stiffness(w.modulus, R, 0.0, thickness);
    translational     = kn + kn / w.stiffness_ratio;
    rotational        = kn / w.stiffness_ratio * R * R;
  }

  std::size_t Walls::bytes() const
  {
    return (wc_wall_.capacity() + wc_particle_.capacity()) * 4 +
           (wc_fs_.capacity() + wc_fx_.capacity() + wc_fy_.capacity() + wc_m_.capacity()) * 8 +
           walls_.capacity() * sizeof(Wall);
  }
} // namespace kolsky::dem
