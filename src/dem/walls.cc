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

  void Walls::set_profile(std::size_t id, std::vector<double> stations, Vec2 direction)
  {
    Wall &w = walls_.at(id);
    if (w.spec.drive != WallDrive::external)
      throw std::logic_error("DEM wall '" + w.spec.name + "': only an externally driven wall can be flexible");
    const double length = std::hypot(w.spec.b.x - w.spec.a.x, w.spec.b.y - w.spec.a.y);
    const double norm   = std::hypot(direction.x, direction.y);
    if (stations.size() < 2 || !std::is_sorted(stations.begin(), stations.end()) ||
        std::adjacent_find(stations.begin(), stations.end()) != stations.end() || stations.front() < 0 ||
        stations.back() > length * (1 + 1e-12) || !(norm > 0))
      throw std::invalid_argument("DEM wall '" + w.spec.name +
                                  "': a flexible wall needs two or more distinct ascending stations within its "
                                  "length and a nonzero direction");
    w.direction = {direction.x / norm, direction.y / norm};
    w.station   = std::move(stations);
    const std::size_t n = w.station.size();
    w.shape_u.assign(n, 0.0);
    w.shape_v.assign(n, 0.0);
    w.shape_u_at_forces.assign(n, 0.0);
    w.station_force.assign(n, 0.0);
    w.station_force_old.assign(n, 0.0);
  }

  void Walls::set_profile_state(std::size_t id, const std::vector<double> &u, const std::vector<double> &v)
  {
    Wall &w = walls_.at(id);
    if (u.size() != w.station.size() || v.size() != w.station.size())
      throw std::invalid_argument("DEM wall '" + w.spec.name + "': the profile state needs one value per station");
    double moved = 0;
    for (std::size_t j = 0; j < u.size(); ++j)
      moved = std::max(moved, std::abs(u[j] - w.shape_u[j]));
    w.travel += moved;
    w.shape_u = u;
    w.shape_v = v;
  }

  WallPoint Walls::contact_point(std::size_t id, Vec2 p) const
  {
    Vec2 a, b;
    segment(id, a, b);
    const Wall &wall = walls_[id];
    if (wall.station.empty())
      {
        WallPoint point;
        point.at       = closest_on_segment(a, b, p);
        point.velocity = wall.velocity;
        return point;
      }
    return flexible_point(wall, a, b, p);
  }

  WallPoint Walls::flexible_point(const Wall &wall, Vec2 a, Vec2 b, Vec2 p) const
  {
    // The wall is the polyline through a + s_j t + u_j d, held flat from the
    // end stations to the wall's ends. Its slopes are tiny (strain-sized), so
    // the closest point lies on the piece over the particle's projection or
    // on one of its two neighbours. Piece k spans stations k-1 and k; piece 0
    // and piece n are the flat ends.
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    const Vec2 t{(b.x - a.x) / length, (b.y - a.y) / length};
    const std::size_t n = wall.station.size();
    const double s      = std::clamp((p.x - a.x) * t.x + (p.y - a.y) * t.y, 0.0, length);
    const std::size_t k = std::upper_bound(wall.station.begin(), wall.station.end(), s) - wall.station.begin();
    auto vertex         = [&](double along, double u) {
      return Vec2{a.x + along * t.x + u * wall.direction.x, a.y + along * t.y + u * wall.direction.y};
    };
    WallPoint best;
    double best_d2 = INFINITY;
    for (std::size_t piece = k == 0 ? 0 : k - 1; piece <= std::min(k + 1, n); ++piece)
      {
        const std::uint32_t j0 = std::uint32_t(piece == 0 ? 0 : piece - 1);
        const std::uint32_t j1 = std::uint32_t(piece == n ? n - 1 : piece);
        const double s0 = piece == 0 ? 0.0 : wall.station[j0];
        const double s1 = piece == n ? length : wall.station[j1];
        const Vec2 q0 = vertex(s0, wall.shape_u[j0]), q1 = vertex(s1, wall.shape_u[j1]);
        const double ex = q1.x - q0.x, ey = q1.y - q0.y, l2 = ex * ex + ey * ey;
        const double lambda = l2 > 0 ? std::clamp(((p.x - q0.x) * ex + (p.y - q0.y) * ey) / l2, 0.0, 1.0) : 0.0;
        const Vec2 at{q0.x + lambda * ex, q0.y + lambda * ey};
        const double d2 = (p.x - at.x) * (p.x - at.x) + (p.y - at.y) * (p.y - at.y);
        if (d2 < best_d2)
          {
            best_d2        = d2;
            best.at        = at;
            best.station[0] = j0, best.station[1] = j1;
            best.weight[0] = j0 == j1 ? 1.0 : 1.0 - lambda;
            best.weight[1] = j0 == j1 ? 0.0 : lambda;
          }
      }
    const double v  = best.weight[0] * wall.shape_v[best.station[0]] + best.weight[1] * wall.shape_v[best.station[1]];
    best.velocity   = {wall.velocity.x + v * wall.direction.x, wall.velocity.y + v * wall.direction.y};
    return best;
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
        for (std::size_t q = 0; q < p.size(); ++q)
          {
            const Vec2 cp   = contact_point(w, {p.x[q], p.y[q]}).at;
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
    const WallPoint point = contact_point(wc_wall_[k], {p.x[q], p.y[q]});
    const Vec2 cp   = point.at;
    const Vec2 vw   = point.velocity;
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
    const double vs = -(p.vx[q] - vw.x) * ny + (p.vy[q] - vw.y) * nx - p.omega[q] * dj;
    const double ks = kn / wall.spec.stiffness_ratio;
    double Fn       = linear_contact(kn, ks, wall.spec.friction, g, vs * dt, wc_fs_[k], slip_work);
    double Fs       = wc_fs_[k];
    if (viscous_damping > 0)
      {
        const double vn = (p.vx[q] - vw.x) * nx + (p.vy[q] - vw.y) * ny;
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
    if (!wall.station.empty())
      {
        const double along = fwx * wall.direction.x + fwy * wall.direction.y;
        wall.station_force[point.station[0]] += point.weight[0] * along;
        wall.station_force[point.station[1]] += point.weight[1] * along;
      }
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
        walls_[w].station_force_old.swap(walls_[w].station_force);
        std::fill(walls_[w].station_force.begin(), walls_[w].station_force.end(), 0.0);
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
        // a flexible wall's bending, station by station
        for (std::size_t j = 0; j < wall.station.size(); ++j)
          wall.work -= 0.5 * (wall.station_force_old[j] + wall.station_force[j]) *
                       (wall.shape_u[j] - wall.shape_u_at_forces[j]);
        wall.shape_u_at_forces = wall.shape_u;
      }
  }

  void Walls::add_strain_energy(const Particles &p, double thickness, double &strain) const
  {
    for (std::size_t k = 0; k < wc_wall_.size(); ++k)
      {
        const Wall &wall      = walls_[wc_wall_[k]];
        const std::uint32_t q = wc_particle_[k];
        const Vec2 cp  = contact_point(wc_wall_[k], {p.x[q], p.y[q]}).at;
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
