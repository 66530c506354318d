#include <kolsky/core/input_error.h>
#include <kolsky/dem/model.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>
#include <type_traits>

namespace kolsky::dem
{
  namespace
  {
    // Fixed block length of every parallel loop: the partial sums of a block
    // are summed in order, then the blocks in order, so that no result
    // depends on the number of threads.
    constexpr std::size_t block = 2048;

    inline std::size_t blocks_of(std::size_t n) { return (n + block - 1) / block; }

    // std::min / std::max by value: those by reference make the vectoriser
    // see loads from temporaries under a condition and give up.
    inline double min_of(double a, double b) { return b < a ? b : a; }
    inline double max_of(double a, double b) { return a < b ? b : a; }

    std::string format_number(double v)
    {
      std::ostringstream s;
      s.precision(4);
      s << v;
      return s.str();
    }

    inline std::uint64_t key_of(std::uint32_t a, std::uint32_t b)
    {
      return (std::uint64_t(a) << 32) | b;
    }

    // Closest point of segment a-b to p.
    inline Vec2 closest_on_segment(Vec2 a, Vec2 b, Vec2 p)
    {
      const double ex = b.x - a.x, ey = b.y - a.y;
      const double l2 = ex * ex + ey * ey;
      double s = l2 > 0 ? ((p.x - a.x) * ex + (p.y - a.y) * ey) / l2 : 0.0;
      s = std::clamp(s, 0.0, 1.0);
      return {a.x + s * ex, a.y + s * ey};
    }
  } // namespace

  ContactParameters ContactParameters::granite_table3()
  {
    ContactParameters p;
    p.intergranular = {"IG", 0.2e9, 1.5, 0.8, 0.2e9, 3.0, 38.6, 50e6, 0.0, 23e6, 0.0};
    p.transgranular = {
      {"quartz", 95e9, 1.0, 0.13, 95e9, 1.0, 7.5, 196e6, 42e6, 105e6, 22e6},
      {"alkali feldspar", 35e9, 1.8, 0.16, 35e9, 1.8, 9.2, 142e6, 28e6, 90e6, 18e6},
      {"biotite", 32e9, 2.0, 0.31, 32e9, 2.0, 17.3, 116e6, 22e6, 72e6, 14e6},
      {"others", 5.8e9, 4.0, 0.44, 5.8e9, 4.0, 23.7, 25e6, 0.0, 12e6, 0.0},
    };
    p.beta = 1.0;
    return p;
  }

  void Contacts::resize(std::size_t n)
  {
    i.resize(n);
    j.resize(n);
    state.resize(n);
    klass.resize(n);
    fs_linear.resize(n);
    fs_bond.resize(n);
    m_bond.resize(n);
    gap_bond.resize(n);
    tensile.resize(n);
    cohesion.resize(n);
    fx.resize(n);
    fy.resize(n);
    mi.resize(n);
    mj.resize(n);
  }

  std::size_t Contacts::bytes() const
  {
    return (i.capacity() + j.capacity()) * 4 + state.capacity() + klass.capacity() +
           (fs_linear.capacity() + fs_bond.capacity() + m_bond.capacity() + fx.capacity() +
            fy.capacity() + mi.capacity() + mj.capacity()) * 8 +
           (gap_bond.capacity() + tensile.capacity() + cohesion.capacity()) * 4;
  }

  double Energies::input_work() const
  {
    double w = initial_energy + held_dof_work;
    for (double v : wall_work)
      w += v;
    return w;
  }

  double Energies::residual() const
  {
    return input_work() - (kinetic_translational + kinetic_rotational + strain_linear + strain_bond +
                           slip_work + local_damping_work + viscous_damping_work + broken_bond_energy);
  }

  Model::Model(const ModelOptions &options, const ContactParameters &parameters)
    : opt_(options), params_(parameters)
  {
    if (!(opt_.thickness > 0))
      throw core::InputError("DEM model: thickness must be positive");
    if (opt_.threads == 0)
      opt_.threads = 1;
    update_coefficients();
  }

  void Model::set_contact_parameters(const ContactParameters &parameters)
  {
    params_ = parameters;
    update_coefficients();
  }

  void Model::update_coefficients()
  {
    if (params_.transgranular.empty() || params_.transgranular.size() > 254)
      throw core::InputError("DEM model: between 1 and 254 transgranular parameter sets are needed");
    coef_.clear();
    for (std::size_t k = 0; k < params_.classes(); ++k)
      {
        const ContactClassParameters &c = params_.of_class(k);
        coef_.push_back({c.linear_modulus, 1.0 / c.linear_stiffness_ratio, c.friction, c.bond_modulus,
                         1.0 / c.bond_stiffness_ratio, std::tan(c.friction_angle * M_PI / 180.0)});
      }
  }

  std::size_t Model::add_particle(double x, double y, double radius, double density, std::uint8_t mineral,
                                  std::int32_t grain)
  {
    if (!(radius > 0) || !(density > 0))
      throw core::InputError("DEM model: particle radius and density must be positive");
    if (mineral >= params_.transgranular.size())
      throw core::InputError("DEM model: particle mineral id " + std::to_string(mineral) +
                             " has no transgranular parameter set");
    list_valid_   = false;
    forces_valid_ = false;
    return p_.add(x, y, radius, density, opt_.thickness, mineral, grain);
  }

  void Model::fix_particle(std::size_t p, std::uint8_t mask, double vx, double vy, double omega)
  {
    const bool was_held = p_.fixity.at(p) != 0;
    p_.fixity[p]        = mask & fix_all;
    if (mask & fix_x)
      p_.vx[p] = vx;
    if (mask & fix_y)
      p_.vy[p] = vy;
    if (mask & fix_rotation)
      p_.omega[p] = omega;
    if (was_held == (p_.fixity[p] != 0))
      return; // the held list is unchanged (the common case: a new velocity every step)
    // the held list stays sorted by particle, with each one's last force
    const auto at = std::lower_bound(held_.begin(), held_.end(), std::uint32_t(p)) - held_.begin();
    if (p_.fixity[p])
      {
        held_.insert(held_.begin() + at, std::uint32_t(p));
        held_fx_.insert(held_fx_.begin() + at, p_.fx[p]);
        held_fy_.insert(held_fy_.begin() + at, p_.fy[p]);
        held_m_.insert(held_m_.begin() + at, p_.moment[p]);
      }
    else
      {
        held_.erase(held_.begin() + at);
        held_fx_.erase(held_fx_.begin() + at);
        held_fy_.erase(held_fy_.begin() + at);
        held_m_.erase(held_m_.begin() + at);
      }
  }

  void Model::set_threads(unsigned threads) { opt_.threads = std::max(1u, threads); }

  template <class F>
  void Model::for_blocks(std::size_t n, F &&f) const
  {
    const long nb = long(blocks_of(n));
    const int nt  = int(opt_.threads);
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1 && nb >= long(std::max(2u, opt_.min_parallel_blocks)))
    for (long b = 0; b < nb; ++b)
      f(std::size_t(b), std::size_t(b) * block, std::min(n, std::size_t(b + 1) * block));
  }

  // ---------------------------------------------------------------- walls

  std::size_t Model::add_wall(const WallSpec &spec)
  {
    if (!(spec.modulus > 0) || !(spec.stiffness_ratio > 0) || spec.friction < 0)
      throw core::InputError("DEM wall '" + spec.name + "': modulus and stiffness ratio must be positive");
    Wall w;
    w.spec = spec;
    walls_.push_back(w);
    list_valid_   = false;
    forces_valid_ = false;
    return walls_.size() - 1;
  }

  void Model::set_wall_velocity(std::size_t id, Vec2 velocity)
  {
    Wall &w = walls_.at(id);
    if (w.spec.drive != WallDrive::prescribed)
      throw std::logic_error("set_wall_velocity on an externally driven wall");
    w.velocity = velocity;
  }

  void Model::set_wall_state(std::size_t id, Vec2 offset, Vec2 velocity)
  {
    Wall &w = walls_.at(id);
    w.travel += std::hypot(offset.x - w.offset.x, offset.y - w.offset.y);
    w.offset   = offset;
    w.velocity = velocity;
  }

  double Model::wall_moment(std::size_t id, Vec2 point) const
  {
    const Wall &w = walls_.at(id);
    return w.moment_origin - (point.x * w.force.y - point.y * w.force.x);
  }

  std::size_t Model::wall_contact_count(std::size_t id) const
  {
    std::size_t n = 0;
    for (std::size_t k = 0; k < wc_wall_.size(); ++k)
      if (wc_wall_[k] == id && (wc_fx_[k] != 0.0 || wc_fy_[k] != 0.0))
        ++n;
    return n;
  }

  // --------------------------------------------------------- neighbour list

  bool Model::needs_rebuild() const
  {
    if (2.0 * travel_ > skin_)
      return true;
    for (const Wall &w : walls_)
      if (travel_ + w.travel > skin_)
        return true;
    return false;
  }

  void Model::rebuild(double search_extra)
  {
    const std::size_t n = p_.size();
    if (p_.x.capacity() > n + n / 8)
      p_.shrink_to_fit();
    double rmax = 0;
    for (double r : p_.radius)
      rmax = std::max(rmax, r);
    skin_ = opt_.skin > 0 ? opt_.skin : 0.2 * rmax;
    const double reach = std::max(skin_, search_extra);

    std::vector<std::uint64_t> keys;
    if (n > 0)
      {
        double x0 = p_.x[0], x1 = p_.x[0], y0 = p_.y[0], y1 = p_.y[0];
        for (std::size_t q = 0; q < n; ++q)
          {
            x0 = std::min(x0, p_.x[q]);
            x1 = std::max(x1, p_.x[q]);
            y0 = std::min(y0, p_.y[q]);
            y1 = std::max(y1, p_.y[q]);
          }
        if (!std::isfinite(x0 + x1 + y0 + y1))
          throw core::RunAborted("DEM: a particle position is not finite (the run became unstable)");
        double cell = 2 * rmax + reach;
        // A far outlier must not make the grid huge: grow the cells instead.
        while (((x1 - x0) / cell + 1) * ((y1 - y0) / cell + 1) > 4.0 * double(n) + 64.0)
          cell *= 1.5;
        const std::size_t ncx = std::size_t((x1 - x0) / cell) + 1;
        const std::size_t ncy = std::size_t((y1 - y0) / cell) + 1;
        std::vector<std::uint32_t> cell_of(n), start(ncx * ncy + 1, 0), order(n);
        for (std::size_t q = 0; q < n; ++q)
          {
            const std::size_t cx = std::min(ncx - 1, std::size_t((p_.x[q] - x0) / cell));
            const std::size_t cy = std::min(ncy - 1, std::size_t((p_.y[q] - y0) / cell));
            cell_of[q]           = std::uint32_t(cy * ncx + cx);
            ++start[cell_of[q] + 1];
          }
        std::partial_sum(start.begin(), start.end(), start.begin());
        {
          std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
          for (std::size_t q = 0; q < n; ++q)
            order[fill[cell_of[q]]++] = std::uint32_t(q);
        }
        keys.reserve(4 * n);
        auto test = [&](std::uint32_t a, std::uint32_t b) {
          const double dx = p_.x[b] - p_.x[a], dy = p_.y[b] - p_.y[a];
          const double r  = p_.radius[a] + p_.radius[b] + reach;
          if (dx * dx + dy * dy < r * r)
            keys.push_back(a < b ? key_of(a, b) : key_of(b, a));
        };
        const long offsets[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
        for (std::size_t cy = 0; cy < ncy; ++cy)
          for (std::size_t cx = 0; cx < ncx; ++cx)
            {
              const std::size_t c = cy * ncx + cx;
              for (std::uint32_t u = start[c]; u < start[c + 1]; ++u)
                {
                  for (std::uint32_t v = u + 1; v < start[c + 1]; ++v)
                    test(order[u], order[v]);
                  for (const auto &o : offsets)
                    {
                      const long nx = long(cx) + o[0], ny = long(cy) + o[1];
                      if (nx < 0 || nx >= long(ncx) || ny >= long(ncy))
                        continue;
                      const std::size_t d = std::size_t(ny) * ncx + std::size_t(nx);
                      for (std::uint32_t v = start[d]; v < start[d + 1]; ++v)
                        test(order[u], order[v]);
                    }
                }
            }
        std::sort(keys.begin(), keys.end());
      }

    // Merge with the old list: matched pairs keep their history, bonded pairs
    // stay even when they drifted out of reach, new pairs start unbonded.
    Contacts merged;
    {
      std::size_t count = 0, a = 0, b = 0;
      const std::size_t na = c_.size();
      // first pass: count
      while (a < na || b < keys.size())
        {
          const std::uint64_t ka = a < na ? key_of(c_.i[a], c_.j[a]) : ~std::uint64_t(0);
          const std::uint64_t kb = b < keys.size() ? keys[b] : ~std::uint64_t(0);
          if (ka == kb)
            ++a, ++b, ++count;
          else if (ka < kb)
            {
              if (c_.state[a] & contact_bonded)
                ++count;
              ++a;
            }
          else
            ++b, ++count;
        }
      merged.resize(count);
      std::size_t m = 0;
      a = b = 0;
      auto copy_old = [&](std::size_t from) {
        merged.i[m]         = c_.i[from];
        merged.j[m]         = c_.j[from];
        merged.state[m]     = c_.state[from];
        merged.klass[m]     = c_.klass[from];
        merged.fs_linear[m] = c_.fs_linear[from];
        merged.fs_bond[m]   = c_.fs_bond[from];
        merged.m_bond[m]    = c_.m_bond[from];
        merged.gap_bond[m]  = c_.gap_bond[from];
        merged.tensile[m]   = c_.tensile[from];
        merged.cohesion[m]  = c_.cohesion[from];
        merged.fx[m]        = c_.fx[from];
        merged.fy[m]        = c_.fy[from];
        merged.mi[m]        = c_.mi[from];
        merged.mj[m]        = c_.mj[from];
        ++m;
      };
      while (a < na || b < keys.size())
        {
          const std::uint64_t ka = a < na ? key_of(c_.i[a], c_.j[a]) : ~std::uint64_t(0);
          const std::uint64_t kb = b < keys.size() ? keys[b] : ~std::uint64_t(0);
          if (ka == kb)
            copy_old(a), ++a, ++b;
          else if (ka < kb)
            {
              if (c_.state[a] & contact_bonded)
                copy_old(a);
              ++a;
            }
          else
            {
              const std::uint32_t pi = std::uint32_t(kb >> 32), pj = std::uint32_t(kb & 0xffffffffu);
              merged.i[m]     = pi;
              merged.j[m]     = pj;
              merged.state[m] = 0;
              merged.klass[m] = p_.grain[pi] == p_.grain[pj] ? std::uint8_t(1 + p_.mineral[pi]) : 0;
              merged.fs_linear[m] = merged.fs_bond[m] = merged.m_bond[m] = 0;
              merged.gap_bond[m] = merged.tensile[m] = merged.cohesion[m] = 0;
              merged.fx[m] = merged.fy[m] = merged.mi[m] = merged.mj[m] = 0;
              ++m, ++b;
            }
        }
    }
    c_ = std::move(merged);
    std::vector<std::uint64_t>().swap(keys);

    // CSR
    const std::size_t nc = c_.size();
    first_i_.assign(n + 1, 0);
    first_j_.assign(n + 1, 0);
    for (std::size_t c = 0; c < nc; ++c)
      {
        ++first_i_[c_.i[c] + 1];
        ++first_j_[c_.j[c] + 1];
      }
    std::partial_sum(first_i_.begin(), first_i_.end(), first_i_.begin());
    std::partial_sum(first_j_.begin(), first_j_.end(), first_j_.begin());
    by_j_.resize(nc);
    {
      std::vector<std::uint32_t> fill(first_j_.begin(), first_j_.end() - 1);
      for (std::size_t c = 0; c < nc; ++c)
        by_j_[fill[c_.j[c]]++] = std::uint32_t(c);
    }

    // wall candidates, merged by (wall, particle)
    {
      std::vector<std::uint32_t> nw, np;
      std::vector<double> nfs;
      std::size_t old = 0;
      for (std::size_t w = 0; w < walls_.size(); ++w)
        {
          const Wall &wall = walls_[w];
          const Vec2 a{wall.spec.a.x + wall.offset.x, wall.spec.a.y + wall.offset.y};
          const Vec2 b{wall.spec.b.x + wall.offset.x, wall.spec.b.y + wall.offset.y};
          for (std::size_t q = 0; q < n; ++q)
            {
              const Vec2 cp = closest_on_segment(a, b, {p_.x[q], p_.y[q]});
              const double dx = p_.x[q] - cp.x, dy = p_.y[q] - cp.y;
              const double r  = p_.radius[q] + reach;
              if (dx * dx + dy * dy >= r * r)
                continue;
              const std::uint64_t k = key_of(std::uint32_t(w), std::uint32_t(q));
              while (old < wc_wall_.size() && key_of(wc_wall_[old], wc_particle_[old]) < k)
                ++old;
              double fs = 0;
              if (old < wc_wall_.size() && key_of(wc_wall_[old], wc_particle_[old]) == k)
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
    }

    travel_ = 0;
    for (Wall &w : walls_)
      w.travel = 0;
    list_valid_ = true;
    ++rebuilds_;
  }

  // ---------------------------------------------------------------- bonding

  std::size_t Model::bond_touching_pairs(double gap_tolerance, const ContactParameters &parameters,
                                         std::uint64_t seed)
  {
    if (gap_tolerance < 0)
      throw core::InputError("DEM bonding: the gap tolerance must not be negative");
    set_contact_parameters(parameters);
    rebuild(gap_tolerance * 1.01);
    rng_.seed(seed);
    std::size_t made = 0;
    for (std::size_t c = 0; c < c_.size(); ++c)
      {
        if (c_.state[c] & contact_bonded)
          continue;
        const std::uint32_t i = c_.i[c], j = c_.j[c];
        const double g = std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]) - p_.radius[i] - p_.radius[j];
        if (g > gap_tolerance)
          continue;
        const std::uint8_t k = p_.grain[i] == p_.grain[j] ? std::uint8_t(1 + p_.mineral[i]) : 0;
        const ContactClassParameters &cp = params_.of_class(k);
        c_.klass[c]    = k;
        c_.state[c]    = contact_bonded;
        c_.gap_bond[c] = float(g);
        c_.tensile[c]  = float(positive_gaussian(rng_, cp.tensile_mean, cp.tensile_std));
        c_.cohesion[c] = float(positive_gaussian(rng_, cp.cohesion_mean, cp.cohesion_std));
        c_.fs_bond[c]  = 0;
        c_.m_bond[c]   = 0;
        ++made;
      }
    forces_valid_ = false;
    return made;
  }

  std::size_t Model::bond_count() const
  {
    return std::size_t(std::count_if(c_.state.begin(), c_.state.end(),
                                     [](std::uint8_t s) { return (s & contact_bonded) != 0; }));
  }

  BondProperties Model::bond_properties(std::size_t c) const
  {
    const std::uint32_t i = c_.i[c], j = c_.j[c];
    const ClassCoefficients &k = coef_[c_.klass[c]];
    const double ri = p_.radius[i], rj = p_.radius[j];
    BondProperties b;
    b.geometry = bond_geometry(ri, rj, opt_.thickness);
    b.kn       = pfc_normal_stiffness(k.e_bond, ri, rj, opt_.thickness);
    b.ks       = b.kn * k.inv_ratio_bond;
    b.krot     = k.e_bond / (ri + rj) * b.geometry.inertia;
    b.tensile  = c_.tensile[c];
    b.cohesion = c_.cohesion[c];
    b.tan_phi  = k.tan_phi;
    b.beta     = params_.beta;
    return b;
  }

  // ------------------------------------------------------------ integration

  // One pass for the kick and, with Drift, the drift that follows it (the
  // arithmetic per particle is that of half_kick then drift).
  template <bool Drift>
  void Model::kick_impl(double dt)
  {
    const std::size_t n  = p_.size();
    const std::size_t nb = blocks_of(n);
    scratch_.assign(2 * nb, 0.0);
    for_blocks(n, [this, dt](std::size_t b, std::size_t lo, std::size_t hi) {
      const double h     = 0.5 * dt;
      const double alpha = opt_.local_damping;
      double *__restrict vx = p_.vx.data(), *__restrict vy = p_.vy.data(), *__restrict om = p_.omega.data();
      double *__restrict x = p_.x.data(), *__restrict y = p_.y.data(), *__restrict rot = p_.rotation.data();
      const double *__restrict fx = p_.fx.data(), *__restrict fy = p_.fy.data(), *__restrict mo = p_.moment.data();
      const double *__restrict ma = p_.mass.data(), *__restrict in = p_.inertia.data();
      const std::uint8_t *__restrict fix = p_.fixity.data();
      double vmax2 = 0;
      double dissipated = 0;
      // Branch-free so that it vectorises: a held dof keeps its value by
      // selection (not by adding zero), exactly as if it were skipped; the
      // selection masks are made a chunk at a time.
      constexpr std::size_t chunk = 256;
      double hx[chunk], hy[chunk], hr[chunk];
      auto held_mask = [&](std::size_t q0, std::size_t len) {
        for (std::size_t u = 0; u < len; ++u)
          {
            const std::uint8_t f = fix[q0 + u];
            hx[u] = (f & fix_x) ? 1.0 : 0.0;
            hy[u] = (f & fix_y) ? 1.0 : 0.0;
            hr[u] = (f & fix_rotation) ? 1.0 : 0.0;
          }
      };
      // PFC local damping: F_d = -alpha |F| sign(v) a component; its work is
      // F_d times the mean velocity of the kick, which is exactly the part of
      // the kinetic-energy change it causes. Without damping the step keeps
      // its own arithmetic (one division for h/m and h/I).
      auto kick_chunks = [&](auto damped) {
        constexpr bool Damped = decltype(damped)::value;
        for (std::size_t q0 = lo; q0 < hi; q0 += chunk)
          {
            const std::size_t len = std::min(chunk, hi - q0);
            held_mask(q0, len);
            double vm = 0, work = 0; // max of |v|^2 (exact in any order), damping work
#pragma omp simd reduction(max : vm) reduction(+ : work)
            for (std::size_t u = 0; u < len; ++u)
              {
                const std::size_t q = q0 + u;
                double nvx, nvy, nom;
                if constexpr (Damped)
                  {
                    const double hm = 1.0 / ma[q] * h, hi_ = 1.0 / in[q] * h;
                    auto damping = [alpha](double v, double force) {
                      return v > 0 ? -alpha * std::fabs(force) : (v < 0 ? alpha * std::fabs(force) : 0.0);
                    };
                    const double dx = damping(vx[q], fx[q]), dy = damping(vy[q], fy[q]), dr = damping(om[q], mo[q]);
                    nvx = vx[q] + hm * (fx[q] + dx);
                    nvy = vy[q] + hm * (fy[q] + dy);
                    nom = om[q] + hi_ * (mo[q] + dr);
                    work += (hx[u] != 0.0 ? 0.0 : dx * 0.5 * (vx[q] + nvx) * h) +
                            (hy[u] != 0.0 ? 0.0 : dy * 0.5 * (vy[q] + nvy) * h) +
                            (hr[u] != 0.0 ? 0.0 : dr * 0.5 * (om[q] + nom) * h);
                  }
                else
                  {
                    const double hw = h / (ma[q] * in[q]); // one division for h/m and h/I
                    const double hm = hw * in[q], hi_ = hw * ma[q];
                    nvx = vx[q] + hm * fx[q];
                    nvy = vy[q] + hm * fy[q];
                    nom = om[q] + hi_ * mo[q];
                  }
                const double ux = hx[u] != 0.0 ? vx[q] : nvx;
                const double uy = hy[u] != 0.0 ? vy[q] : nvy;
                const double uo = hr[u] != 0.0 ? om[q] : nom;
                vx[q] = ux;
                vy[q] = uy;
                om[q] = uo;
                if constexpr (Drift)
                  {
                    x[q] += dt * ux;
                    y[q] += dt * uy;
                    rot[q] += dt * uo;
                    vm = max_of(vm, ux * ux + uy * uy);
                  }
              }
            vmax2 = max_of(vmax2, vm);
            dissipated -= work;
          }
      };
      if (alpha == 0.0)
        kick_chunks(std::false_type{});
      else
        kick_chunks(std::true_type{});
      scratch_[2 * b]     = dissipated;
      scratch_[2 * b + 1] = vmax2;
    });
    if (opt_.local_damping != 0.0)
      for (std::size_t b = 0; b < nb; ++b)
        local_damp_ += scratch_[2 * b];
    if constexpr (Drift)
      {
        double vmax2 = 0;
        for (std::size_t b = 0; b < nb; ++b)
          vmax2 = std::max(vmax2, scratch_[2 * b + 1]);
        finish_drift(dt, vmax2);
      }
  }

  void Model::half_kick(double dt) { kick_impl<false>(dt); }

  void Model::half_kick_and_drift(double dt) { kick_impl<true>(dt); }

  void Model::drift(double dt)
  {
    const std::size_t n = p_.size();
    scratch_.assign(blocks_of(n), 0.0);
    for_blocks(n, [this, dt](std::size_t b, std::size_t lo, std::size_t hi) {
      double *__restrict x = p_.x.data(), *__restrict y = p_.y.data(), *__restrict rot = p_.rotation.data();
      const double *__restrict vx = p_.vx.data(), *__restrict vy = p_.vy.data(), *__restrict om = p_.omega.data();
      double vmax2 = 0; // max of |v|^2, exact in any order
#pragma omp simd reduction(max : vmax2)
      for (std::size_t q = lo; q < hi; ++q)
        {
          x[q] += dt * vx[q];
          y[q] += dt * vy[q];
          rot[q] += dt * om[q];
          vmax2 = max_of(vmax2, vx[q] * vx[q] + vy[q] * vy[q]);
        }
      scratch_[b] = vmax2;
    });
    double vmax2 = 0;
    for (double s : scratch_)
      vmax2 = std::max(vmax2, s);
    finish_drift(dt, vmax2);
  }

  void Model::finish_drift(double dt, double vmax2)
  {
    if (!std::isfinite(vmax2))
      throw core::RunAborted("DEM: a particle velocity became infinite or NaN at t = " +
                             format_number(time_) + " s (time step too large or a blow-up)");
    travel_ += std::sqrt(vmax2) * dt;
    for (Wall &w : walls_)
      if (w.spec.drive == WallDrive::prescribed)
        {
          w.offset.x += dt * w.velocity.x;
          w.offset.y += dt * w.velocity.y;
          w.travel += std::hypot(w.velocity.x, w.velocity.y) * dt;
        }
    last_dt_ = dt;
    time_ += dt;
  }

  void Model::step(double dt)
  {
    if (!forces_valid_)
      compute_forces();
    half_kick_and_drift(dt);
    compute_forces();
    half_kick(dt);
    ++steps_;
  }

  void Model::compute_forces()
  {
    if (!list_valid_ || needs_rebuild())
      rebuild();
    compute_contact_forces();
    gather();
    compute_wall_forces();
    // work through held dofs: the holder supplies -F over the step's displacement
    {
      double w = 0;
      for (std::size_t h = 0; h < held_.size(); ++h)
        {
          const std::uint32_t q = held_[h];
          const std::uint8_t f  = p_.fixity[q];
          if (f & fix_x)
            w -= 0.5 * (held_fx_[h] + p_.fx[q]) * p_.vx[q] * last_dt_;
          if (f & fix_y)
            w -= 0.5 * (held_fy_[h] + p_.fy[q]) * p_.vy[q] * last_dt_;
          if (f & fix_rotation)
            w -= 0.5 * (held_m_[h] + p_.moment[q]) * p_.omega[q] * last_dt_;
          held_fx_[h] = p_.fx[q];
          held_fy_[h] = p_.fy[q];
          held_m_[h]  = p_.moment[q];
        }
      held_work_ += w;
    }
    log_breaks();
    last_dt_      = 0; // a second compute_forces without a drift moves nothing
    forces_valid_ = true;
    if (!account_started_)
      reset_energy_account();
  }

  // The contact kernel over contacts [lo, hi) of block b. The loop is free
  // of branches so that it vectorises: every part (linear contact, bond,
  // damping) is evaluated for every contact and the results are selected,
  // with the operations of the branching kernel in the same order, so that
  // every result has the same bits. In a touching packing the sign of the
  // gap is a coin toss, so branches on it would mispredict half the time.
  template <bool Damped>
  void Model::contact_block(std::size_t b, std::size_t lo, std::size_t hi)
  {
    const double dt    = last_dt_;
    const double t     = opt_.thickness;
    const double beta  = params_.beta;
    const double zeta2 = 2 * opt_.viscous_damping;
    const double hold_bonded = params_.bonded_contacts_slide ? 0.0 : 1.0;
    const double *__restrict x = p_.x.data(), *__restrict y = p_.y.data();
    const double *__restrict vx = p_.vx.data(), *__restrict vy = p_.vy.data();
    const double *__restrict om = p_.omega.data(), *__restrict rad = p_.radius.data();
    const double *__restrict mass = p_.mass.data();
    const std::uint32_t *__restrict ci = c_.i.data(), *__restrict cj = c_.j.data();
    std::uint8_t *__restrict st       = c_.state.data();
    const std::uint8_t *__restrict kl = c_.klass.data();
    double *__restrict fsl = c_.fs_linear.data(), *__restrict fsb = c_.fs_bond.data();
    double *__restrict mb = c_.m_bond.data();
    const float *__restrict g0 = c_.gap_bond.data(), *__restrict sig = c_.tensile.data();
    const float *__restrict coh = c_.cohesion.data();
    double *__restrict ofx = c_.fx.data(), *__restrict ofy = c_.fy.data();
    double *__restrict omi = c_.mi.data(), *__restrict omj = c_.mj.data();
    const ClassCoefficients *__restrict coef = coef_.data();

    // What the vector loop cannot do in contact order goes through small
    // buffers: the energy sums (so that they are summed in contact order),
    // the divisions of the rare slip terms, and the break bookkeeping.
    constexpr double sliding = 1, opened_near = 2, opened_far = 3; // slip_kind, else 0
    constexpr std::size_t chunk = 128;
    double slip_kind[chunk], slip_num[chunk], slip_fs[chunk], slip_ks[chunk];
    double e_visc[chunk], mode[chunk], bond_on[chunk];
    std::uint32_t cls[chunk];
    double slip = 0, visc = 0, breaks = 0;
    for (std::size_t c0 = lo; c0 < hi; c0 += chunk)
      {
        const std::size_t len = std::min(chunk, hi - c0);
        // The byte arrays widened first: bytes in the vector loop would make
        // it 16 contacts wide and spill.
        for (std::size_t u = 0; u < len; ++u)
          {
            cls[u]     = kl[c0 + u];
            bond_on[u] = (st[c0 + u] & contact_bonded) ? 1.0 : 0.0;
          }
#pragma omp simd
        for (std::size_t u = 0; u < len; ++u)
          {
            const std::size_t c   = c0 + u;
            const std::uint32_t i = ci[c], j = cj[c];
            const ClassCoefficients &k = coef[cls[u]];
            const double bonded = bond_on[u];
            const double dx = x[j] - x[i], dy = y[j] - y[i];
            const double d2 = dx * dx + dy * dy;
            const double ri = rad[i], rj = rad[j], L = ri + rj;
            // an unbonded pair apart has no force (the branching kernel skips it)
            const double active = max_of(bonded, d2 < L * L ? 1.0 : 0.0);
            const double d      = std::sqrt(d2);
            const double rmin   = min_of(ri, rj);
            // one division for 1/d, 1/L and 1/rmin (divisions dominate the kernel)
            const double inv_all = 1.0 / (d * L * rmin);
            const double inv = L * rmin * inv_all, inv_L = d * rmin * inv_all, inv_r = d * L * inv_all;
            const double nx = dx * inv, ny = dy * inv;
            const double g = d - L;
            const double di = ri + 0.5 * g, dj = rj + 0.5 * g;
            const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i];
            const double vs  = -dvx * ny + dvy * nx - (om[i] * di + om[j] * dj);
            const double dus = vs * dt;
            const double geo = 2.0 * rmin * t * inv_L;

            // linear part: linear_contact() of contact_law.h
            const double on     = g < 0 ? 1.0 : 0.0;
            const double fs_old = fsl[c];
            const double kn = geo * k.e_lin, ks = kn * k.inv_ratio_lin;
            const double fn_lin = kn * g;
            const double trial  = fs_old + ks * dus;
            const double limit  = -k.mu * fn_lin;
            // the Coulomb cap: +-limit when |trial| > limit (limit >= 0 while
            // touching); an intact bond holds its linear part unless
            // bonded contacts slide (ContactParameters::bonded_contacts_slide)
            const double held   = bonded * hold_bonded;
            const double fs_new = held * trial + (1.0 - held) * max_of(-limit, min_of(limit, trial));
            const double fs_lin = on * fs_new;
            fsl[c]              = fs_lin;
            // a sliding contact dissipates (fs + fnew)(trial - fnew) / 2ks, one
            // that opens drops the energy fs^2 / 2ks of its spring
            const double slides = (1.0 - held) * (std::fabs(trial) > limit ? 1.0 : 0.0);
            const double has_ks = ks > 0.0 ? 1.0 : 0.0, had_fs = fs_old != 0.0 ? 1.0 : 0.0;
            slip_kind[u] = on * slides * has_ks * sliding +
                           (1.0 - on) * had_fs * (active * has_ks * opened_near + (1.0 - active) * opened_far);
            slip_num[u] = 0.5 * (fs_old + fs_new) * (trial - fs_new);
            slip_fs[u]  = fs_old;
            slip_ks[u]  = ks;

            // bond part: parallel_bond() of contact_law.h written out with the
            // reciprocals above: A = 2 rbar t, rbar / I_b = 3 / (2 t rbar^2).
            // An unbonded contact keeps its zero bond force and moment.
            const double inv_A   = 0.5 * inv_r / t;
            const double I_b     = t * 8.0 * rmin * rmin * rmin / 12.0;
            const double kn_b    = geo * k.e_bond, ks_b = kn_b * k.inv_ratio_bond;
            const double fn      = kn_b * (g - double(g0[c]));
            const double fsb_old = fsb[c], mb_old = mb[c];
            const double fs      = fsb_old + ks_b * dus;
            const double m       = mb_old + k.e_bond * inv_L * I_b * (om[j] - om[i]) * dt;
            // fs_bond / m_bond of a bond that breaks keep their last values for the crack log
            fsb[c]               = bonded * fs + (1.0 - bonded) * fsb_old;
            mb[c]                = bonded * m + (1.0 - bonded) * mb_old;
            const double sigma_n = fn * inv_A;
            const double sigma   = sigma_n + beta * std::fabs(m) * 1.5 * inv_r * inv_r / t;
            const double tau_max = sigma_n <= 0.0 ? double(coh[c]) - sigma_n * k.tan_phi : double(coh[c]);
            const bool tension   = sigma >= double(sig[c]);
            const bool shear     = std::fabs(fs) * inv_A >= tau_max; // counts only without tension
            const double keep    = bonded * ((tension || shear) ? 0.0 : 1.0);
            mode[u]              = bonded * (tension ? 1.0 : (shear ? 2.0 : 0.0));

            // Selections by products with 1 or 0 are exact for finite values
            // (up to the sign of a zero, which no sum keeps).
            double Fn = on * fn_lin + keep * fn, Fs = fs_lin + keep * fs;
            const double M = keep * m;
            if constexpr (Damped)
              {
                const double kn_sum = on * kn + keep * kn_b, ks_sum = on * ks + keep * ks_b;
                const double meff   = mass[i] * mass[j] / (mass[i] + mass[j]);
                const double cn = zeta2 * std::sqrt(meff * kn_sum), cs = zeta2 * std::sqrt(meff * ks_sum);
                const double vn = dvx * nx + dvy * ny;
                Fn += cn * vn;
                Fs += cs * vs;
                e_visc[u] = (cn * vn * vn + cs * vs * vs) * dt;
              }
            else
              (void)mass, (void)zeta2;
            ofx[c] = Fn * nx - Fs * ny;
            ofy[c] = Fn * ny + Fs * nx;
            omi[c] = di * Fs + M;
            omj[c] = dj * Fs - M;
          }
        for (std::size_t u = 0; u < len; ++u)
          {
            const std::size_t c = c0 + u;
            if (slip_kind[u] == sliding)
              slip += slip_num[u] / slip_ks[u];
            else if (slip_kind[u] == opened_near)
              slip += 0.5 * slip_fs[u] * slip_fs[u] / slip_ks[u];
            else if (slip_kind[u] == opened_far)
              {
                // the stiffness the branching kernel takes for a pair apart
                const ClassCoefficients &k = coef[cls[u]];
                const double ks = pfc_normal_stiffness(k.e_lin, rad[ci[c]], rad[cj[c]], t) * k.inv_ratio_lin;
                if (ks > 0)
                  slip += 0.5 * slip_fs[u] * slip_fs[u] / ks;
              }
            if constexpr (Damped)
              visc += e_visc[u];
            if (mode[u] != 0.0)
              {
                st[c] = std::uint8_t((st[c] & ~contact_bonded) | contact_was_bonded | contact_broke_now |
                                     (mode[u] == 2.0 ? contact_broke_shear : 0));
                breaks += 1;
              }
          }
      }
    double *sums    = scratch_.data();
    sums[3 * b]     = slip;
    sums[3 * b + 1] = visc;
    sums[3 * b + 2] = breaks;
  }

  void Model::compute_contact_forces()
  {
    const std::size_t nc = c_.size();
    const std::size_t nb = blocks_of(nc);
    scratch_.assign(3 * nb, 0.0);
    if (opt_.viscous_damping > 0)
      for_blocks(nc, [this](std::size_t b, std::size_t lo, std::size_t hi) { contact_block<true>(b, lo, hi); });
    else
      for_blocks(nc, [this](std::size_t b, std::size_t lo, std::size_t hi) { contact_block<false>(b, lo, hi); });
    for (std::size_t b = 0; b < nb; ++b)
      {
        slip_ += scratch_[3 * b];
        visc_damp_ += scratch_[3 * b + 1];
      }
    // keep the per-block break counts for log_breaks
    for (std::size_t b = 0; b < nb; ++b)
      scratch_[b] = scratch_[3 * b + 2];
    scratch_.resize(nb);
  }

  void Model::gather()
  {
    const std::size_t n = p_.size();
    for_blocks(n, [this](std::size_t, std::size_t lo, std::size_t hi) {
      double *__restrict fx = p_.fx.data(), *__restrict fy = p_.fy.data(), *__restrict mo = p_.moment.data();
      const double *__restrict cfx = c_.fx.data(), *__restrict cfy = c_.fy.data();
      const double *__restrict cmi = c_.mi.data(), *__restrict cmj = c_.mj.data();
      const std::uint32_t *__restrict fi = first_i_.data(), *__restrict fj = first_j_.data();
      const std::uint32_t *__restrict bj = by_j_.data();
      for (std::size_t q = lo; q < hi; ++q)
        {
          double sx = 0, sy = 0, sm = 0;
          for (std::uint32_t c = fi[q]; c < fi[q + 1]; ++c)
            {
              sx += cfx[c];
              sy += cfy[c];
              sm += cmi[c];
            }
          for (std::uint32_t e = fj[q]; e < fj[q + 1]; ++e)
            {
              const std::uint32_t c = bj[e];
              sx -= cfx[c];
              sy -= cfy[c];
              sm += cmj[c];
            }
          fx[q] = sx;
          fy[q] = sy;
          mo[q] = sm;
        }
    });
  }

  void Model::compute_wall_forces()
  {
    const double dt = last_dt_;
    const double t  = opt_.thickness;
    std::vector<Vec2> &force_old = wall_force_old_; // a member: no allocation per step
    force_old.resize(walls_.size());
    for (std::size_t w = 0; w < walls_.size(); ++w)
      {
        force_old[w]            = walls_[w].force;
        walls_[w].force         = {0, 0};
        walls_[w].moment_origin = 0;
      }
    for (std::size_t k = 0; k < wc_wall_.size(); ++k)
      {
        Wall &wall            = walls_[wc_wall_[k]];
        const std::uint32_t q = wc_particle_[k];
        const Vec2 a{wall.spec.a.x + wall.offset.x, wall.spec.a.y + wall.offset.y};
        const Vec2 b{wall.spec.b.x + wall.offset.x, wall.spec.b.y + wall.offset.y};
        const Vec2 cp   = closest_on_segment(a, b, {p_.x[q], p_.y[q]});
        const double dx = p_.x[q] - cp.x, dy = p_.y[q] - cp.y;
        const double r  = p_.radius[q];
        const double d2 = dx * dx + dy * dy;
        if (d2 >= r * r || d2 == 0.0)
          {
            if (wc_fs_[k] != 0.0)
              slip_ += 0.5 * wc_fs_[k] * wc_fs_[k] * wall.spec.stiffness_ratio /
                       pfc_normal_stiffness(wall.spec.modulus, r, 0.0, t);
            wc_fs_[k] = wc_fx_[k] = wc_fy_[k] = wc_m_[k] = 0;
            continue;
          }
        const double d = std::sqrt(d2), nx = dx / d, ny = dy / d;
        const double g = d - r, dj = r + 0.5 * g;
        const double vs = -(p_.vx[q] - wall.velocity.x) * ny + (p_.vy[q] - wall.velocity.y) * nx - p_.omega[q] * dj;
        const double kn = pfc_normal_stiffness(wall.spec.modulus, r, 0.0, t);
        const double ks = kn / wall.spec.stiffness_ratio;
        double Fn       = linear_contact(kn, ks, wall.spec.friction, g, vs * dt, wc_fs_[k], slip_);
        double Fs       = wc_fs_[k];
        if (opt_.viscous_damping > 0)
          {
            const double m  = p_.mass[q];
            const double cn = 2 * opt_.viscous_damping * std::sqrt(m * kn);
            const double cs = 2 * opt_.viscous_damping * std::sqrt(m * ks);
            const double vn = (p_.vx[q] - wall.velocity.x) * nx + (p_.vy[q] - wall.velocity.y) * ny;
            Fn += cn * vn;
            Fs += cs * vs;
            visc_damp_ += (cn * vn * vn + cs * vs * vs) * dt;
          }
        // force on the wall = +(Fn n + Fs s), on the particle the opposite
        const double fwx = Fn * nx - Fs * ny, fwy = Fn * ny + Fs * nx;
        wc_fx_[k] = -fwx;
        wc_fy_[k] = -fwy;
        wc_m_[k]  = dj * Fs;
        p_.fx[q] -= fwx;
        p_.fy[q] -= fwy;
        p_.moment[q] += dj * Fs;
        wall.force.x += fwx;
        wall.force.y += fwy;
        const double xc = p_.x[q] - dj * nx, yc = p_.y[q] - dj * ny;
        wall.moment_origin += xc * fwy - yc * fwx;
      }
    for (std::size_t w = 0; w < walls_.size(); ++w)
      {
        Wall &wall = walls_[w];
        const double ux = wall.offset.x - wall.offset_at_forces.x, uy = wall.offset.y - wall.offset_at_forces.y;
        // work on the particles: the force on them is minus the force on the wall
        wall.work -= 0.5 * ((force_old[w].x + wall.force.x) * ux + (force_old[w].y + wall.force.y) * uy);
        wall.offset_at_forces = wall.offset;
      }
  }

  void Model::log_breaks()
  {
    // scratch_ holds the break count of each contact block
    const double axis = opt_.loading_axis * M_PI / 180.0;
    for (std::size_t b = 0; b < scratch_.size(); ++b)
      {
        if (scratch_[b] == 0)
          continue;
        const std::size_t lo = b * block, hi = std::min(c_.size(), lo + block);
        for (std::size_t c = lo; c < hi; ++c)
          {
            if (!(c_.state[c] & contact_broke_now))
              continue;
            const std::uint32_t i = c_.i[c], j = c_.j[c];
            const double dx = p_.x[j] - p_.x[i], dy = p_.y[j] - p_.y[i];
            const double d = std::sqrt(dx * dx + dy * dy), nx = dx / d, ny = dy / d;
            const double g  = d - p_.radius[i] - p_.radius[j];
            const BondProperties bp = bond_properties(c);
            const double fn = bp.kn * (g - double(c_.gap_bond[c]));
            CrackRecord r;
            r.time          = time_;
            r.x             = p_.x[i] + (p_.radius[i] + 0.5 * g) * nx;
            r.y             = p_.y[i] + (p_.radius[i] + 0.5 * g) * ny;
            // the crack line runs along the tangent s = (-ny, nx)
            double a = std::atan2(nx, -ny) - axis;
            a        = std::fmod(a * 180.0 / M_PI, 180.0);
            if (a < 0)
              a += 180.0;
            if (a >= 180.0)
              a -= 180.0;
            r.angle         = a;
            r.transgranular = c_.klass[c] != 0;
            r.shear         = (c_.state[c] & contact_broke_shear) != 0;
            r.radius        = bp.geometry.radius;
            r.width         = 2 * bp.geometry.radius;
            r.energy        = bond_energy(bp, fn, c_.fs_bond[c], c_.m_bond[c]);
            r.i             = i;
            r.j             = j;
            broken_ += r.energy;
            cracks_.push_back(r);
            c_.fs_bond[c] = 0;
            c_.m_bond[c]  = 0;
            c_.state[c] &= std::uint8_t(~(contact_broke_now | contact_broke_shear));
          }
      }
  }

  Vec2 Model::held_force(std::uint8_t mask) const
  {
    Vec2 f;
    for (std::uint32_t q : held_)
      if (p_.fixity[q] & mask)
        {
          f.x += p_.fx[q];
          f.y += p_.fy[q];
        }
    return f;
  }

  // ---------------------------------------------------------------- time step

  void Model::contact_stiffness(std::size_t c, double &kt, double &kr_i, double &kr_j) const
  {
    const std::uint32_t i = c_.i[c], j = c_.j[c];
    const ClassCoefficients &k = coef_[c_.klass[c]];
    const double ri = p_.radius[i], rj = p_.radius[j];
    const double g = std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]) - ri - rj;
    const double di = ri + 0.5 * g, dj = rj + 0.5 * g;
    // the linear part counts for every listed pair: it may touch within the skin
    const double kn = pfc_normal_stiffness(k.e_lin, ri, rj, opt_.thickness);
    double kn_sum = kn, ks_sum = kn * k.inv_ratio_lin, krot = 0;
    if (c_.state[c] & contact_bonded)
      {
        const BondProperties b = bond_properties(c);
        kn_sum += b.kn;
        ks_sum += b.ks;
        krot = b.krot;
      }
    kt   = kn_sum + ks_sum;
    kr_i = ks_sum * di * di + krot;
    kr_j = ks_sum * dj * dj + krot;
  }

  Model::Limit Model::compute_limit()
  {
    if (!list_valid_)
      rebuild();
    Limit best;
    const std::size_t n = p_.size();
    std::vector<double> kt(n, 0.0), kr(n, 0.0);
    for (std::size_t c = 0; c < c_.size(); ++c)
      {
        double t = 0, ri = 0, rj = 0;
        contact_stiffness(c, t, ri, rj);
        kt[c_.i[c]] += t;
        kt[c_.j[c]] += t;
        kr[c_.i[c]] += ri;
        kr[c_.j[c]] += rj;
      }
    auto wall_stiffness = [&](std::size_t k, double &t, double &r) {
      const WallSpec &w = walls_[wc_wall_[k]].spec;
      const double R    = p_.radius[wc_particle_[k]];
      const double kn   = pfc_normal_stiffness(w.modulus, R, 0.0, opt_.thickness);
      t                 = kn + kn / w.stiffness_ratio;
      r                 = kn / w.stiffness_ratio * R * R;
    };
    for (std::size_t k = 0; k < wc_wall_.size(); ++k)
      {
        double t = 0, r = 0;
        wall_stiffness(k, t, r);
        kt[wc_particle_[k]] += t;
        kr[wc_particle_[k]] += r;
      }
    for (std::size_t q = 0; q < n; ++q)
      {
        if ((p_.fixity[q] & (fix_x | fix_y)) != (fix_x | fix_y) && kt[q] > 0)
          {
            const double dt = std::sqrt(p_.mass[q] / kt[q]);
            if (dt < best.dt)
              best.dt = dt, best.particle = q, best.rotational = false;
          }
        if (!(p_.fixity[q] & fix_rotation) && kr[q] > 0)
          {
            const double dt = std::sqrt(p_.inertia[q] / kr[q]);
            if (dt < best.dt)
              best.dt = dt, best.particle = q, best.rotational = true;
          }
      }
    if (!std::isfinite(best.dt))
      return best;
    // the contact class that contributes most at the limiting particle
    std::vector<double> by_class(params_.classes(), 0.0);
    for (std::size_t c = 0; c < c_.size(); ++c)
      if (c_.i[c] == best.particle || c_.j[c] == best.particle)
        {
          double t = 0, ri = 0, rj = 0;
          contact_stiffness(c, t, ri, rj);
          by_class[c_.klass[c]] += best.rotational ? (c_.i[c] == best.particle ? ri : rj) : t;
        }
    double top = -1;
    for (std::size_t k = 0; k < by_class.size(); ++k)
      if (by_class[k] > top)
        top = by_class[k], best.limiting_class = int(k);
    for (std::size_t k = 0; k < wc_wall_.size(); ++k)
      if (wc_particle_[k] == best.particle)
        {
          double t = 0, r = 0;
          wall_stiffness(k, t, r);
          const double v = best.rotational ? r : t;
          if (v > top)
            top = v, best.limiting_class = -1, best.wall_id = wc_wall_[k];
        }
    return best;
  }

  double Model::stable_time_step() { return opt_.safety * compute_limit().dt; }

  std::string Model::stable_time_step_limiter()
  {
    const Limit l = compute_limit();
    if (!std::isfinite(l.dt))
      return "no particle has a contact";
    std::string cls;
    if (l.limiting_class == -1)
      cls = "wall '" + walls_[l.wall_id].spec.name + "' contacts";
    else if (l.limiting_class == 0)
      cls = "IG contacts";
    else
      cls = "TG (" + params_.of_class(std::size_t(l.limiting_class)).name + ") contacts";
    return std::string(l.rotational ? "rotational" : "translational") + " limit sqrt(" +
           (l.rotational ? "I" : "m") + "/sum k) of particle " + std::to_string(l.particle) +
           " (radius " + format_number(p_.radius[l.particle]) + " m), dominated by its " + cls;
  }

  void Model::check_time_step(double dt, const std::string &what)
  {
    const double stable = stable_time_step();
    if (!(dt > 0) || dt > stable)
      throw core::InputError("DEM: the " + what + " " + format_number(dt) + " s exceeds the stable step " +
                             format_number(stable) + " s (safety " + format_number(opt_.safety) + " x " +
                             stable_time_step_limiter() + ")");
  }

  // ---------------------------------------------------------------- energies

  void Model::reset_energy_account()
  {
    slip_ = local_damp_ = visc_damp_ = broken_ = held_work_ = 0;
    for (Wall &w : walls_)
      w.work = 0;
    account_started_ = true;
    const Energies e = energies();
    initial_         = e.kinetic_translational + e.kinetic_rotational + e.strain_linear + e.strain_bond;
  }

  Energies Model::energies() const
  {
    Energies e;
    const std::size_t n = p_.size(), nc = c_.size();
    std::vector<double> pk(2 * blocks_of(n), 0.0), ck(2 * blocks_of(nc), 0.0);
    for_blocks(n, [&](std::size_t b, std::size_t lo, std::size_t hi) {
      double kt = 0, kr = 0;
      for (std::size_t q = lo; q < hi; ++q)
        {
          kt += 0.5 * p_.mass[q] * (p_.vx[q] * p_.vx[q] + p_.vy[q] * p_.vy[q]);
          kr += 0.5 * p_.inertia[q] * p_.omega[q] * p_.omega[q];
        }
      pk[2 * b]     = kt;
      pk[2 * b + 1] = kr;
    });
    for_blocks(nc, [&](std::size_t b, std::size_t lo, std::size_t hi) {
      double el = 0, eb = 0;
      for (std::size_t c = lo; c < hi; ++c)
        {
          const std::uint32_t i = c_.i[c], j = c_.j[c];
          const double ri = p_.radius[i], rj = p_.radius[j];
          const double g  = std::sqrt((p_.x[j] - p_.x[i]) * (p_.x[j] - p_.x[i]) +
                                     (p_.y[j] - p_.y[i]) * (p_.y[j] - p_.y[i])) - ri - rj;
          const ClassCoefficients &k = coef_[c_.klass[c]];
          if (g < 0)
            {
              const double kn = pfc_normal_stiffness(k.e_lin, ri, rj, opt_.thickness);
              const double ks = kn * k.inv_ratio_lin;
              el += 0.5 * kn * g * g + (ks > 0 ? 0.5 * c_.fs_linear[c] * c_.fs_linear[c] / ks : 0.0);
            }
          if (c_.state[c] & contact_bonded)
            {
              const BondProperties bp = bond_properties(c);
              eb += bond_energy(bp, bp.kn * (g - double(c_.gap_bond[c])), c_.fs_bond[c], c_.m_bond[c]);
            }
        }
      ck[2 * b]     = el;
      ck[2 * b + 1] = eb;
    });
    for (std::size_t b = 0; b < pk.size(); b += 2)
      {
        e.kinetic_translational += pk[b];
        e.kinetic_rotational += pk[b + 1];
      }
    for (std::size_t b = 0; b < ck.size(); b += 2)
      {
        e.strain_linear += ck[b];
        e.strain_bond += ck[b + 1];
      }
    for (std::size_t k = 0; k < wc_wall_.size(); ++k)
      {
        const Wall &wall = walls_[wc_wall_[k]];
        const std::uint32_t q = wc_particle_[k];
        const Vec2 a{wall.spec.a.x + wall.offset.x, wall.spec.a.y + wall.offset.y};
        const Vec2 b{wall.spec.b.x + wall.offset.x, wall.spec.b.y + wall.offset.y};
        const Vec2 cp = closest_on_segment(a, b, {p_.x[q], p_.y[q]});
        const double g = std::hypot(p_.x[q] - cp.x, p_.y[q] - cp.y) - p_.radius[q];
        if (g < 0)
          {
            const double kn = pfc_normal_stiffness(wall.spec.modulus, p_.radius[q], 0.0, opt_.thickness);
            const double ks = kn / wall.spec.stiffness_ratio;
            e.strain_linear += 0.5 * kn * g * g + 0.5 * wc_fs_[k] * wc_fs_[k] / ks;
          }
      }
    e.slip_work            = slip_;
    e.local_damping_work   = local_damp_;
    e.viscous_damping_work = visc_damp_;
    e.broken_bond_energy   = broken_;
    e.initial_energy       = initial_;
    e.held_dof_work        = held_work_;
    for (const Wall &w : walls_)
      e.wall_work.push_back(w.work);
    return e;
  }

  std::size_t Model::bytes() const
  {
    std::size_t b = p_.bytes() + c_.bytes();
    b += (first_i_.capacity() + first_j_.capacity() + by_j_.capacity()) * 4;
    b += (wc_wall_.capacity() + wc_particle_.capacity()) * 4 +
         (wc_fs_.capacity() + wc_fx_.capacity() + wc_fy_.capacity() + wc_m_.capacity()) * 8;
    b += held_.capacity() * 4 + (held_fx_.capacity() + held_fy_.capacity() + held_m_.capacity()) * 8;
    b += scratch_.capacity() * 8 + walls_.capacity() * sizeof(Wall) + cracks_.capacity() * sizeof(CrackRecord);
    return b;
  }
} // namespace kolsky::dem
