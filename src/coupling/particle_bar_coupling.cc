#include <kolsky/core/binary_record.h>
#include <kolsky/core/input_error.h>
#include <kolsky/coupling/particle_bar_coupling.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace kolsky::coupling
{
  namespace
  {
    using clock_type = std::chrono::steady_clock;
    double seconds_since(clock_type::time_point t0)
    {
      return std::chrono::duration<double>(clock_type::now() - t0).count();
    }
    using Force3 = std::array<double, 3>;

    // Work of a force held as (last, now) over a step that moved its point
    // by dt v (trapezoidal in the force), moments on rotations dt omega.
    double trapezoid(const Force3 &last, const Force3 &now, double vx, double vy, double om, double dt)
    {
      return 0.5 * dt * ((last[0] + now[0]) * vx + (last[1] + now[1]) * vy + (last[2] + now[2]) * om);
    }
  } // namespace

  ParticleBarSpecimenCoupling::ParticleBarSpecimenCoupling(dem::Model &model, std::vector<ParticleFaceLink> links,
                                                           const InterfaceContactLaw &law)
    : model_(model)
    , links_(std::move(links))
    , law_(law)
    , links_state_(links_.size())
    , records_(links_.size())
  {
    for (const ParticleFaceLink &l : links_)
      if (l.bar == nullptr || l.end > 1)
        throw std::invalid_argument("ParticleBarSpecimenCoupling: link '" + l.name + "' has no bar or no such end");
  }

  double ParticleBarSpecimenCoupling::touching_origin_x(const dem::Model &model, const dem::ParticleBar &bar,
                                                        unsigned end, double axis_y)
  {
    const dem::Particles &P = model.particles();
    const double rb = bar.radius(), side = end == 1 ? -1.0 : 1.0;
    const double column_x = bar.site_x(end == 1 ? bar.columns() - 1 : 0);
    // the bar's end column sits at X + column_x; each pair (p, j) closer
    // than R + r_b across the axis allows X up to (end 1) or down to (end 0)
    // x_p + side sqrt((R + r_b)^2 - dy^2) - column_x
    double best = end == 1 ? INFINITY : -INFINITY;
    for (std::size_t p = 0; p < P.size(); ++p)
      {
        const double R = P.radius[p], reach = R + rb;
        const double row = (P.y[p] - axis_y - bar.site_y(0)) / (2 * rb);
        const long j0 = std::max(0L, long(std::floor(row - reach / (2 * rb))));
        const long j1 = std::min(long(bar.rows()) - 1, long(std::ceil(row + reach / (2 * rb))));
        for (long j = j0; j <= j1; ++j)
          {
            const double dy = P.y[p] - axis_y - bar.site_y(unsigned(j));
            if (std::abs(dy) >= reach)
              continue;
            const double x = P.x[p] + side * std::sqrt(reach * reach - dy * dy) - column_x;
            best = end == 1 ? std::min(best, x) : std::max(best, x);
          }
      }
    if (!std::isfinite(best))
      throw std::invalid_argument("ParticleBarSpecimenCoupling: no specimen particle lies across the bar's end");
    return best;
  }

  InterfaceEnergy ParticleBarSpecimenCoupling::interface_energy(std::size_t link) const
  {
    const LinkState &st = links_state_.at(link);
    InterfaceEnergy e;
    e.slip = st.slip;
    for (const auto &[key, pair] : st.pairs)
      e.strain += 0.5 * pair.kn * pair.gap * pair.gap + (pair.ks > 0 ? 0.5 * pair.fs * pair.fs / pair.ks : 0.0);
    return e;
  }

  void ParticleBarSpecimenCoupling::contact_forces(std::size_t k, double dt)
  {
    const ParticleFaceLink &link = links_[k];
    LinkState &st = links_state_[k];
    dem::ParticleBar &bar = *link.bar;
    const dem::Particles &P = model_.particles();
    const unsigned ny = bar.rows(), c = link.end == 0 ? 0 : bar.columns() - 1;
    const double rb = bar.radius(), t = model_.thickness();

    // the end column's disks where they are now
    std::vector<double> xb(ny), yb(ny);
    double x_lo = INFINITY, x_hi = -INFINITY;
    for (unsigned j = 0; j < ny; ++j)
      {
        const std::size_t i = bar.index(c, j);
        xb[j] = link.origin.x + bar.site_x(c) + bar.ux()[i];
        yb[j] = link.origin.y + bar.site_y(j) + bar.uy()[i];
        x_lo = std::min(x_lo, xb[j] - rb);
        x_hi = std::max(x_hi, xb[j] + rb);
      }

    std::map<std::pair<std::uint32_t, std::uint32_t>, Pair> pairs;
    std::map<std::uint32_t, Force3> on_dem, on_bar;
    for (std::size_t p = 0; p < P.size(); ++p)
      {
        const double R = P.radius[p];
        if (P.x[p] + R < x_lo || P.x[p] - R > x_hi)
          continue;
        const double row = (P.y[p] - link.origin.y - bar.site_y(0)) / (2 * rb);
        const double reach = (R + rb) / (2 * rb) + 1;
        const long j0 = std::max(0L, long(std::floor(row - reach))), j1 = std::min(long(ny) - 1, long(std::ceil(row + reach)));
        for (long jl = j0; jl <= j1; ++jl)
          {
            const unsigned j = unsigned(jl);
            const double dx = P.x[p] - xb[j], dy = P.y[p] - yb[j];
            const double d = std::sqrt(dx * dx + dy * dy), g = d - R - rb;
            if (g >= 0.0)
              continue;
            const std::size_t i = bar.index(c, j);
            const double nx = dx / d, ny_ = dy / d;
            const double di = rb + 0.5 * g, dj = R + 0.5 * g;
            const double dvx = P.vx[p] - bar.vx_half()[i], dvy = P.vy[p] - bar.vy_half()[i];
            const double vs = -dvx * ny_ + dvy * nx - (bar.omega_half()[i] * di + P.omega[p] * dj);
            const double kn = dem::pfc_normal_stiffness(law_.modulus, rb, R, t), ks = kn / law_.stiffness_ratio;
            const auto key = std::make_pair(std::uint32_t(p), std::uint32_t(j));
            const auto old = st.pairs.find(key);
            double fs = old == st.pairs.end() ? 0.0 : old->second.fs;
            const double fn = dem::linear_contact(kn, ks, law_.friction, g, vs * dt, fs, st.slip);
            pairs[key] = Pair{fs, kn, ks, g};
            // on the bar disk +(F_n n + F_s s), on the particle the opposite
            const double fx = fn * nx - fs * ny_, fy = fn * ny_ + fs * nx;
            Force3 &b = on_bar[j], &q = on_dem[std::uint32_t(p)];
            b[0] += fx, b[1] += fy, b[2] += di * fs;
            q[0] -= fx, q[1] -= fy, q[2] += dj * fs;
          }
      }
    // a contact that opened lets go of its shear spring (as linear_contact does)
    for (const auto &[key, pair] : st.pairs)
      if (pairs.find(key) == pairs.end() && pair.ks > 0)
        st.slip += 0.5 * pair.fs * pair.fs / pair.ks;
    st.pairs = std::move(pairs);

    double work_dem = 0, work_bar = 0, force_bar = 0, force_dem = 0;
    const Force3 zero{{0, 0, 0}};
    auto last_of = [&](const std::map<std::uint32_t, Force3> &m, std::uint32_t key) {
      const auto it = m.find(key);
      return it == m.end() ? zero : it->second;
    };
    for (const auto &[p, f] : on_dem)
      {
        model_.add_force(p, {f[0], f[1]}, f[2]);
        force_dem += f[0];
      }
    for (const auto &[j, f] : on_bar)
      {
        bar.add_end_force(bar.index(c, j), f[0], f[1], f[2]);
        force_bar += f[0];
      }
    // work over the step just made, on every point loaded now or at the last step
    for (auto *m : {&on_dem, &st.last_on_dem})
      for (const auto &[p, f] : *m)
        if (m == &on_dem || on_dem.find(p) == on_dem.end())
          work_dem += trapezoid(last_of(st.last_on_dem, p), last_of(on_dem, p), P.vx[p], P.vy[p], P.omega[p], dt);
    for (auto *m : {&on_bar, &st.last_on_bar})
      for (const auto &[j, f] : *m)
        if (m == &on_bar || on_bar.find(j) == on_bar.end())
          {
            const std::size_t i = bar.index(c, j);
            work_bar += trapezoid(last_of(st.last_on_bar, j), last_of(on_bar, j), bar.vx_half()[i], bar.vy_half()[i],
                                  bar.omega_half()[i], dt);
          }
    st.last_on_dem = std::move(on_dem);
    st.last_on_bar = std::move(on_bar);
    model_.add_external_work(work_dem);

    InterfaceRecord &r = records_[k];
    r.force = force_bar;
    r.impulse_on_bar += dt * force_bar;
    r.impulse_on_dem += dt * force_dem;
    r.work_bar_side += work_bar;
    r.work_dem_side += work_dem;
  }

  void ParticleBarSpecimenCoupling::step(double dt)
  {
    auto t0 = clock_type::now();
    model_.half_kick(dt);
    model_.drift(dt);
    model_.compute_forces();
    timing_.dem += seconds_since(t0);
    t0 = clock_type::now();
    for (std::size_t k = 0; k < links_.size(); ++k)
      {
        links_[k].bar->set_time_step_unchecked(dt);
        links_[k].bar->step([this, k, dt] { contact_forces(k, dt); });
      }
    timing_.bars += seconds_since(t0);
    t0 = clock_type::now();
    model_.half_kick(dt);
    timing_.dem += seconds_since(t0);
    time_ += dt;
  }

  ParticleBarSpecimenCoupling::Limit ParticleBarSpecimenCoupling::limit()
  {
    Limit best{model_.stable_time_step(), model_.stable_time_step_limiter()};
    const dem::Particles &P = model_.particles();
    const double safety = model_.options().safety, dt_dem = best.dt, t = model_.thickness();
    double r_min = INFINITY;
    for (std::size_t p = 0; p < P.size(); ++p)
      r_min = std::min(r_min, P.radius[p]);
    for (const ParticleFaceLink &link : links_)
      {
        const dem::ParticleBar &bar = *link.bar;
        const double rb = bar.radius();
        if (bar.stable_time_step() < best.dt)
          best = {bar.stable_time_step(), "the particle bar '" + link.name + "' (its lattice's largest frequency)"};
        // A contact adds (k_n + k_s) to a disk's translation and 2 k_s / m
        // (k_s d^2 / I) to its rotation; a specimen particle can touch
        // 2 + R / r_b bar disks, and a bar disk 2 + r_b / R_min particles.
        auto added = [&](double r1, double r2) {
          const double kn = dem::pfc_normal_stiffness(law_.modulus, r1, r2, t), ks = kn / law_.stiffness_ratio;
          return std::max(kn + ks, 2 * ks);
        };
        for (std::size_t p = 0; p < P.size(); ++p)
          {
            const double k = (2 + std::ceil(P.radius[p] / rb)) * added(P.radius[p], rb);
            const double dt = 1.0 / std::sqrt(1.0 / (dt_dem * dt_dem) + k / (safety * safety * P.mass[p]));
            if (dt < best.dt)
              best = {dt, "a specimen particle touching the " + link.name + " bar's end disks (radius " +
                            core::message_number(P.radius[p]) + " m)"};
          }
        if (P.size() > 0)
          {
            const double w = bar.lattice().largest_frequency();
            const double k = (2 + std::ceil(rb / r_min)) * added(rb, r_min);
            const double dt = bar.settings().safety_factor * 2.0 / std::sqrt(w * w + k / bar.particle_mass());
            if (dt < best.dt)
              best = {dt, "the " + link.name + " bar's end disks against the specimen's contacts"};
          }
      }
    return best;
  }

  double ParticleBarSpecimenCoupling::stable_time_step() { return limit().dt; }
  std::string ParticleBarSpecimenCoupling::stable_time_step_limiter() { return limit().what; }

  void ParticleBarSpecimenCoupling::check_time_step(double dt)
  {
    const Limit l = limit();
    if (!(dt > 0) || dt > l.dt)
      throw core::InputError("time step " + core::message_number(dt) + " s is above the coupled stable step " +
                             core::message_number(l.dt) + " s, limited by " + l.what);
  }

  namespace
  {
    // std::pair is not trivially copyable: its halves are written one by one.
    template <class T>
    void put(core::BinaryWriter &out, const T &v)
    {
      out.pod(v);
    }
    template <class A, class B>
    void put(core::BinaryWriter &out, const std::pair<A, B> &v)
    {
      out.pod(v.first), out.pod(v.second);
    }
    template <class T>
    void get(core::BinaryReader &in, T &v)
    {
      in.pod(v);
    }
    template <class A, class B>
    void get(core::BinaryReader &in, std::pair<A, B> &v)
    {
      in.pod(v.first), in.pod(v.second);
    }

    template <class K, class V>
    void write_map(core::BinaryWriter &out, const std::map<K, V> &m)
    {
      out.pod(std::uint64_t(m.size()));
      for (const auto &[key, value] : m)
        put(out, key), out.pod(value);
    }

    template <class K, class V>
    void read_map(core::BinaryReader &in, std::map<K, V> &m)
    {
      std::uint64_t n = 0;
      in.pod(n);
      m.clear();
      for (std::uint64_t k = 0; k < n; ++k)
        {
          K key{};
          V value{};
          get(in, key), in.pod(value);
          m.emplace_hint(m.end(), key, value);
        }
    }
  } // namespace

  void ParticleBarSpecimenCoupling::save_state(core::BinaryWriter &out) const
  {
    out.vec(records_), out.pod(time_);
    for (const LinkState &st : links_state_)
      {
        write_map(out, st.pairs), write_map(out, st.last_on_dem), write_map(out, st.last_on_bar);
        out.pod(st.slip);
      }
  }

  void ParticleBarSpecimenCoupling::restore_state(core::BinaryReader &in)
  {
    in.vec_of_size(records_), in.pod(time_);
    for (LinkState &st : links_state_)
      {
        read_map(in, st.pairs), read_map(in, st.last_on_dem), read_map(in, st.last_on_bar);
        in.pod(st.slip);
      }
  }
} // namespace kolsky::coupling
