#include <kolsky/core/binary_record.h>
#include <kolsky/core/input_error.h>
#include <kolsky/dem/contact_law.h>
#include <kolsky/dem/particle_bar.h>

#include <algorithm>
#include <cmath>

namespace kolsky::dem
{
  namespace
  {
    using core::message_number;

    /// Forces of one lattice pair on its first disk (fx_i, fy_i, m_i) and on
    /// its second (fx_j, fy_j, m_j), from the linearised pair law of
    /// square_lattice.h. Horizontal pairs have n = (1, 0), s = (0, 1);
    /// vertical pairs n = (0, 1), s = (-1, 0).
    struct PairForces
    {
      double fx_i, fy_i, m_i, fx_j, fy_j, m_j;
    };

    struct PairLaw
    {
      double knb, knc, ksb, krot, r;

      double normal(double dn) const { return knb * dn + knc * min_of(dn, 0.0); }

      PairForces horizontal(double uxi, double uyi, double thi, double uxj, double uyj, double thj) const
      {
        const double dn = uxj - uxi, ds = uyj - uyi - r * (thi + thj);
        const double fn = normal(dn), fs = ksb * ds, m = krot * (thj - thi);
        return {fn, fs, r * fs + m, -fn, -fs, r * fs - m};
      }
      PairForces vertical(double uxi, double uyi, double thi, double uxj, double uyj, double thj) const
      {
        const double dn = uyj - uyi, ds = -(uxj - uxi) - r * (thi + thj);
        const double fn = normal(dn), fs = ksb * ds, m = krot * (thj - thi);
        return {-fs, fn, r * fs + m, fs, -fn, r * fs - m};
      }
      double energy(double dn, double ds, double dth) const
      {
        const double c = min_of(dn, 0.0);
        return 0.5 * (knb * dn * dn + knc * c * c + ksb * ds * ds + krot * dth * dth);
      }
    };

    PairLaw pair_law(const SquareLattice &l)
    {
      return {l.pair.kn_bond, l.pair.kn_contact, l.pair.ks_bond, l.pair.krot_bond, l.radius};
    }

    // A run of columns [first, last) one thread sweeps.
    struct Interval
    {
      std::size_t first, last;
    };
  } // namespace

  ParticleBarLayout particle_bar_layout(const ParticleBarSettings &s)
  {
    ParticleBarLayout l;
    const std::string bar = "particle bar '" + s.name + "': ";
    if (!(s.radius > 0.0) || !(s.width > 0.0) || !(s.length > 0.0) || !(s.thickness > 0.0))
      throw core::InputError(bar + "radius, width, length and thickness must be positive");
    const double rows = s.width / (2.0 * s.radius);
    const double whole_rows = std::max(1.0, std::round(rows));
    l.radius = s.width / (2.0 * whole_rows);
    const double columns = std::round(s.length / (2.0 * l.radius));
    if (columns < 3.0)
      throw core::InputError(bar + "a length of " + message_number(s.length) + " m holds fewer than 3 disks of radius " +
                             message_number(l.radius) + " m; give a smaller particle radius");
    if (whole_rows * columns > 5e8)
      throw core::InputError(bar + message_number(whole_rows * columns) + " disks of radius " +
                             message_number(l.radius) + " m is more than the 5e8 a bar may hold; give a larger radius");
    l.rows = unsigned(whole_rows);
    l.columns = unsigned(columns);
    l.length = 2.0 * l.radius * columns;
    if (std::abs(whole_rows - rows) > 1e-9 * whole_rows)
      l.note = bar + "a radius of " + message_number(s.radius) + " m does not fill the width " +
               message_number(s.width) + " m a whole number of times; " + std::to_string(l.rows) +
               " rows of radius " + message_number(l.radius) + " m are used";
    if (std::abs(l.length - s.length) > 1e-9 * s.length)
      l.note += std::string(l.note.empty() ? bar : "; ") + "the bar is " + message_number(l.length) + " m long (" +
                std::to_string(l.columns) + " columns) for the " + message_number(s.length) + " m asked";
    return l;
  }

  ParticleBar::ParticleBar(const ParticleBarSettings &settings)
    : settings_(settings)
    , layout_(particle_bar_layout(settings))
  {
    lattice_.radius = layout_.radius;
    lattice_.mass = settings.density * M_PI * layout_.radius * layout_.radius * settings.thickness;
    lattice_.pair = lattice_pair(settings.contact_modulus, settings.bond_modulus, settings.bond_stiffness_ratio,
                                 layout_.radius, settings.thickness);
    const std::size_t n = particle_count();
    for (auto *a : {&ux_, &uy_, &th_, &vx_, &vy_, &om_})
      a->assign(n, 0.0);
    end_.assign(2, EndColumn(layout_.rows));
    critical_dt_ = 2.0 / lattice_.largest_frequency();
  }

  double ParticleBar::bulk_density() const
  {
    return lattice_.mass / (4.0 * layout_.radius * layout_.radius * settings_.thickness);
  }

  void ParticleBar::set_time_step(double dt)
  {
    if (!(dt > 0.0) || dt > stable_time_step())
      throw core::InputError("particle bar '" + name() + "': time step " + message_number(dt) +
                             " s is above its stable step " + message_number(stable_time_step()) +
                             " s (safety " + message_number(settings_.safety_factor) + " x 2/omega_max of the lattice)");
    retime(dt);
  }

  void ParticleBar::set_time_step_unchecked(double dt)
  {
    retime(dt);
  }

  void ParticleBar::retime(double dt)
  {
    const double old = dt_;
    dt_ = dt;
    if (!started_ || dt == old)
      return;
    // The half-step velocities hold v(n) + old/2 a(n): the next step's drift
    // needs v(n) + dt/2 a(n), as velocity Verlet with a step that changes.
    // End columns keep v(n) itself (with their dashpots and external forces
    // in a(n)); the others take a(n) from their lattice forces.
    const unsigned nx = layout_.columns, ny = layout_.rows;
    const double m = lattice_.mass, I = lattice_.inertia(), dh = 0.5 * (dt - old), scale = dt / old;
    for (unsigned c = 0; c < nx; ++c)
      {
        if (skip_quiet_ && c >= reach_[0] && c < nx - reach_[1])
          continue;
        const bool end_column = c == 0 || c + 1 == nx;
        for (unsigned j = 0; j < ny; ++j)
          {
            const std::size_t i = index(c, j);
            const Force f = lattice_force(c, j);
            if (end_column)
              {
                const EndColumn &e = end_[c == 0 ? 0 : 1];
                vx_[i] = e.vx[j] + scale * (vx_[i] - e.vx[j]);
                vy_[i] = e.vy[j] + scale * (vy_[i] - e.vy[j]);
                om_[i] += dh * (f.m + e.last_m[j]) / I;
              }
            else
              {
                vx_[i] += dh * f.fx / m;
                vy_[i] += dh * f.fy / m;
                om_[i] += dh * f.m / I;
              }
          }
      }
  }

  void ParticleBar::set_pulse(std::function<double(double, double)> mean_stress, double end_time)
  {
    pulse_ = std::move(mean_stress);
    pulse_end_ = end_time;
  }

  void ParticleBar::add_end_force(std::size_t particle, double fx, double fy, double moment)
  {
    const std::size_t ny = layout_.rows, last = particle_count() - ny;
    const bool left = particle < ny, right = particle >= last;
    if (!left && !right)
      throw std::invalid_argument("ParticleBar::add_end_force: disk " + std::to_string(particle) +
                                  " is not in an end column");
    EndColumn &e = end_[left ? 0 : 1];
    const std::size_t j = left ? particle : particle - last;
    e.fx[j] += fx;
    e.fy[j] += fy;
    e.m[j] += moment;
  }

  double ParticleBar::pulse_force(double t) const
  {
    if (!pulse_ || t - dt_ > pulse_end_)
      return 0.0;
    return pulse_(t - dt_, t + dt_) * 2.0 * layout_.radius * settings_.thickness;
  }

  bool ParticleBar::is_dashpot(unsigned end, double t) const
  {
    if (end == 1)
      return settings_.far_end_dashpot;
    return settings_.loaded_end_absorbs_after_pulse && pulse_ && t - dt_ > pulse_end_;
  }

  std::array<double, 2> ParticleBar::dashpot_coefficients(unsigned end, unsigned row) const
  {
    // sqrt(k m) is the chain's impedance at low frequency; the axial k is
    // that of the end pair's state (the contact closed or open).
    const unsigned nx = layout_.columns;
    const std::size_t outer = index(end == 0 ? 0 : nx - 1, row), inner = index(end == 0 ? 1 : nx - 2, row);
    const double dn = end == 0 ? ux_[inner] - ux_[outer] : ux_[outer] - ux_[inner];
    const double k = lattice_.pair.kn_bond + (dn < 0.0 ? lattice_.pair.kn_contact : 0.0);
    return {{std::sqrt(k * lattice_.mass), std::sqrt(lattice_.pair.ks_bond * lattice_.mass)}};
  }

  ParticleBar::Force ParticleBar::lattice_force(unsigned c, unsigned j) const
  {
    const PairLaw law = pair_law(lattice_);
    const std::size_t i = index(c, j);
    Force f;
    auto add = [&](double fx, double fy, double m) {
      f.fx += fx;
      f.fy += fy;
      f.m += m;
    };
    if (c > 0)
      {
        const std::size_t k = index(c - 1, j);
        const PairForces p = law.horizontal(ux_[k], uy_[k], th_[k], ux_[i], uy_[i], th_[i]);
        add(p.fx_j, p.fy_j, p.m_j);
      }
    if (c + 1 < layout_.columns)
      {
        const std::size_t k = index(c + 1, j);
        const PairForces p = law.horizontal(ux_[i], uy_[i], th_[i], ux_[k], uy_[k], th_[k]);
        add(p.fx_i, p.fy_i, p.m_i);
      }
    if (j > 0)
      {
        const std::size_t k = i - 1;
        const PairForces p = law.vertical(ux_[k], uy_[k], th_[k], ux_[i], uy_[i], th_[i]);
        add(p.fx_j, p.fy_j, p.m_j);
      }
    if (j + 1 < layout_.rows)
      {
        const std::size_t k = i + 1;
        const PairForces p = law.vertical(ux_[i], uy_[i], th_[i], ux_[k], uy_[k], th_[k]);
        add(p.fx_i, p.fy_i, p.m_i);
      }
    return f;
  }

  void ParticleBar::initialize(double t)
  {
    time_ = t;
    started_ = true;
    const double m = lattice_.mass, I = lattice_.inertia(), h = 0.5 * dt_;
    const unsigned nx = layout_.columns, ny = layout_.rows;
    const double pulse = pulse_force(t);
    for (unsigned c = 0; c < nx; ++c)
      for (unsigned j = 0; j < ny; ++j)
        {
          Force f = lattice_force(c, j);
          const std::size_t i = index(c, j);
          for (unsigned end = 0; end < 2; ++end)
            if (c == (end == 0 ? 0u : nx - 1))
              {
                EndColumn &e = end_[end];
                if (end == 0)
                  e.fx[j] += pulse;
                f.fx += e.fx[j];
                f.fy += e.fy[j];
                f.m += e.m[j];
                e.last_fx[j] = e.fx[j];
                e.last_fy[j] = e.fy[j];
                e.last_m[j] = e.m[j];
                e.vx[j] = vx_[i];
                e.vy[j] = vy_[i];
                const auto cd = is_dashpot(end, t) ? dashpot_coefficients(end, j) : std::array<double, 2>{{0, 0}};
                e.dash_fx[j] = cd[0] * vx_[i];
                e.dash_fy[j] = cd[1] * vy_[i];
                f.fx -= e.dash_fx[j];
                f.fy -= e.dash_fy[j];
                e.fx[j] = e.fy[j] = e.m[j] = 0.0;
              }
          vx_[i] += h * f.fx / m;
          vy_[i] += h * f.fy / m;
          om_[i] += h * f.m / I;
        }
    // the columns up to the last one in motion are swept from the start
    reach_[0] = reach_[1] = 0;
    for (unsigned c = 0; c < nx; ++c)
      for (unsigned j = 0; j < ny; ++j)
        {
          const std::size_t i = index(c, j);
          if (ux_[i] != 0.0 || uy_[i] != 0.0 || th_[i] != 0.0 || vx_[i] != 0.0 || vy_[i] != 0.0 || om_[i] != 0.0)
            reach_[0] = c + 1;
        }
  }

  void ParticleBar::drift_column(std::size_t c)
  {
    const std::size_t ny = layout_.rows, i0 = c * ny;
    const double dt = dt_;
    double *__restrict ux = ux_.data() + i0, *__restrict uy = uy_.data() + i0, *__restrict th = th_.data() + i0;
    const double *__restrict vx = vx_.data() + i0, *__restrict vy = vy_.data() + i0, *__restrict om = om_.data() + i0;
#pragma omp simd
    for (std::size_t j = 0; j < ny; ++j)
      {
        ux[j] += dt * vx[j];
        uy[j] += dt * vy[j];
        th[j] += dt * om[j];
      }
  }

  /// The forces of the horizontal pairs (c, c+1) of every row: the first
  /// disk's are added to (fx, fy, fm) when Add, the second's go to (cx, cy, cm).
  template <bool Add>
  void ParticleBar::horizontal_pairs(std::size_t c, double *__restrict fx, double *__restrict fy,
                                     double *__restrict fm, double *__restrict cx, double *__restrict cy,
                                     double *__restrict cm) const
  {
    const PairLaw law = pair_law(lattice_);
    const std::size_t ny = layout_.rows, a = c * ny, b = a + ny;
    const double *__restrict ux = ux_.data(), *__restrict uy = uy_.data(), *__restrict th = th_.data();
#pragma omp simd
    for (std::size_t j = 0; j < ny; ++j)
      {
        const PairForces p = law.horizontal(ux[a + j], uy[a + j], th[a + j], ux[b + j], uy[b + j], th[b + j]);
        if constexpr (Add)
          {
            fx[j] += p.fx_i;
            fy[j] += p.fy_i;
            fm[j] += p.m_i;
          }
        cx[j] = p.fx_j;
        cy[j] = p.fy_j;
        cm[j] = p.m_j;
      }
  }

  void ParticleBar::vertical_pairs(std::size_t c, VerticalBuffers &buf, double *__restrict fx, double *__restrict fy,
                                   double *__restrict fm) const
  {
    const PairLaw law = pair_law(lattice_);
    const std::size_t ny = layout_.rows, a = c * ny, pairs = ny - 1;
    const double *__restrict ux = ux_.data() + a, *__restrict uy = uy_.data() + a, *__restrict th = th_.data() + a;
    double *__restrict bx = buf.below_x, *__restrict by = buf.below_y, *__restrict bm = buf.below_m;
    double *__restrict px = buf.above_x, *__restrict py = buf.above_y, *__restrict pm = buf.above_m;
    // the pair (j, j+1) into slot j of the lower disk's and of the upper
    // disk's buffers, then summed in row order: the pair below first
#pragma omp simd
    for (std::size_t j = 0; j < pairs; ++j)
      {
        const PairForces p = law.vertical(ux[j], uy[j], th[j], ux[j + 1], uy[j + 1], th[j + 1]);
        bx[j] = p.fx_i;
        by[j] = p.fy_i;
        bm[j] = p.m_i;
        px[j] = p.fx_j;
        py[j] = p.fy_j;
        pm[j] = p.m_j;
      }
#pragma omp simd
    for (std::size_t j = 0; j < pairs; ++j)
      {
        fx[j + 1] += px[j];
        fy[j + 1] += py[j];
        fm[j + 1] += pm[j];
      }
#pragma omp simd
    for (std::size_t j = 0; j < pairs; ++j)
      {
        fx[j] += bx[j];
        fy[j] += by[j];
        fm[j] += bm[j];
      }
  }

  void ParticleBar::kick_column(std::size_t c, double t, const double *fx, const double *fy, const double *fm)
  {
    const std::size_t ny = layout_.rows, i0 = c * ny, nx = layout_.columns;
    const double m = lattice_.mass, I = lattice_.inertia(), dt = dt_, h = 0.5 * dt;
    double *__restrict vx = vx_.data() + i0, *__restrict vy = vy_.data() + i0, *__restrict om = om_.data() + i0;
    const bool is_end = c == 0 || c + 1 == nx;
    if (!is_end)
      {
        const double dt_m = dt / m, dt_I = dt / I;
#pragma omp simd
        for (std::size_t j = 0; j < ny; ++j)
          {
            vx[j] += dt_m * fx[j];
            vy[j] += dt_m * fy[j];
            om[j] += dt_I * fm[j];
          }
        return;
      }
    // An end column: its external forces and dashpots, the integer-time
    // velocity, and the work done on it over the step (trapezoidal, on the
    // drift dt v_half of the step).
    for (unsigned end = 0; end < 2; ++end)
      {
        if (c != (end == 0 ? 0 : nx - 1))
          continue;
        EndColumn &e = end_[end];
        const bool dashpot = is_dashpot(end, t);
        const double pulse = end == 0 ? pulse_force(t) : 0.0;
        double work = 0.0, absorbed = 0.0;
        for (std::size_t j = 0; j < ny; ++j)
          {
            const double ex = e.fx[j] + pulse, ey = e.fy[j], em = e.m[j];
            const double Fx = fx[j] + ex, Fy = fy[j] + ey, Fm = fm[j] + em;
            const std::array<double, 2> cd = dashpot ? dashpot_coefficients(end, unsigned(j)) : std::array<double, 2>{{0, 0}};
            // m v = m v_half + dt/2 (F - c v): implicit in the dashpot
            const double wx = (vx[j] + h * Fx / m) / (1.0 + h * cd[0] / m);
            const double wy = (vy[j] + h * Fy / m) / (1.0 + h * cd[1] / m);
            const double wo = om[j] + h * Fm / I;
            const double dux = dt * vx[j], duy = dt * vy[j], dth = dt * om[j];
            work += 0.5 * ((e.last_fx[j] + ex) * dux + (e.last_fy[j] + ey) * duy + (e.last_m[j] + em) * dth);
            absorbed += 0.5 * ((e.dash_fx[j] + cd[0] * wx) * dux + (e.dash_fy[j] + cd[1] * wy) * duy);
            e.last_fx[j] = ex;
            e.last_fy[j] = ey;
            e.last_m[j] = em;
            e.dash_fx[j] = cd[0] * wx;
            e.dash_fy[j] = cd[1] * wy;
            e.vx[j] = wx;
            e.vy[j] = wy;
            vx[j] = 2.0 * wx - vx[j];
            vy[j] = 2.0 * wy - vy[j];
            om[j] = 2.0 * wo - om[j];
            e.fx[j] = e.fy[j] = e.m[j] = 0.0;
          }
        e.work += work;
        e.absorbed += absorbed;
      }
  }

  void ParticleBar::sweep(std::size_t first, std::size_t last, double t, std::vector<double> &scratch)
  {
    const std::size_t ny = layout_.rows, nx = layout_.columns;
    scratch.resize(12 * ny);
    double *fx = scratch.data(), *fy = fx + ny, *fm = fy + ny, *cx = fm + ny, *cy = cx + ny, *cm = cy + ny;
    VerticalBuffers buf{cm + ny, cm + 2 * ny, cm + 3 * ny, cm + 4 * ny, cm + 5 * ny, cm + 6 * ny};
    // the carry of the pair left of the run, by the same arithmetic as in
    // the run that holds its left column (zero at the bar's end)
    if (first > 0)
      horizontal_pairs<false>(first - 1, fx, fy, fm, cx, cy, cm);
    else
      std::fill(cx, cx + 3 * ny, 0.0);
    for (std::size_t c = first; c < last; ++c)
      {
        if (c + 1 < last && !drifted_[c + 1])
          drift_column(c + 1);
        std::copy(cx, cx + 3 * ny, fx); // fx, fy, fm from cx, cy, cm
        if (c + 1 < nx)
          horizontal_pairs<true>(c, fx, fy, fm, cx, cy, cm);
        vertical_pairs(c, buf, fx, fy, fm);
        kick_column(c, t, fx, fy, fm);
      }
  }

  namespace
  {
    /// The ranges cut into `threads` runs of about equal column counts.
    std::vector<std::vector<Interval>> split_runs(const std::vector<Interval> &ranges, std::size_t total,
                                                  unsigned threads)
    {
      std::vector<std::vector<Interval>> runs(threads);
      std::size_t offset = 0;
      for (const Interval &r : ranges)
        {
          const std::size_t len = r.last - r.first;
          for (unsigned k = 0; k < threads; ++k)
            {
              const std::size_t a = k * total / threads, b = (k + 1) * total / threads;
              const std::size_t lo = std::max(a, offset), hi = std::min(b, offset + len);
              if (lo < hi)
                runs[k].push_back({r.first + lo - offset, r.first + hi - offset});
            }
          offset += len;
        }
      return runs;
    }
  } // namespace

  void ParticleBar::step(const std::function<void()> &at_end_columns)
  {
    const std::size_t nx = layout_.columns;
    const double t = time_ + dt_;
    // The columns that can move this step: one beyond those that moved, from
    // each end; each end column always (it may be loaded).
    std::vector<Interval> ranges;
    const std::size_t left = std::min(nx, reach_[0] + 1), right = std::min(nx, reach_[1] + 1);
    if (!skip_quiet_ || left + right >= nx)
      ranges.push_back({0, nx});
    else
      {
        ranges.push_back({0, left});
        ranges.push_back({nx - right, nx});
      }
    std::size_t total = 0;
    for (const Interval &r : ranges)
      total += r.last - r.first;
    active_columns_ = total;
    particle_steps_ += std::uint64_t(total) * layout_.rows;

    // One run of columns a thread. The runs' first columns and the columns
    // before them move first, so that no thread reads a column that another
    // moves during the sweep (a quiet column moves by exactly nothing).
    const unsigned threads = unsigned(std::max<std::size_t>(1, std::min<std::size_t>(settings_.threads, total / 32)));
    const std::vector<std::vector<Interval>> runs = split_runs(ranges, total, threads);
    drifted_.assign(nx, 0);
    auto drift_first = [&](std::size_t c) {
      if (!drifted_[c])
        {
          drift_column(c);
          drifted_[c] = 1;
        }
    };
    for (const auto &run : runs)
      for (const Interval &iv : run)
        {
          drift_first(iv.first);
          if (iv.first > 0)
            drift_first(iv.first - 1);
        }
    drift_first(nx - 1);
    if (at_end_columns)
      at_end_columns();

    scratch_.resize(threads);
    if (threads == 1)
      for (const Interval &iv : runs[0])
        sweep(iv.first, iv.last, t, scratch_[0]);
    else
      {
#pragma omp parallel for schedule(static, 1) num_threads(int(threads))
        for (int k = 0; k < int(threads); ++k)
          for (const Interval &iv : runs[std::size_t(k)])
            sweep(iv.first, iv.last, t, scratch_[std::size_t(k)]);
      }

    for (unsigned end = 0; end < 2; ++end)
      {
        if (reach_[end] > 0)
          reach_[end] = end == 0 ? left : right;
        else
          {
            const std::size_t c = end == 0 ? 0 : nx - 1;
            for (unsigned j = 0; j < layout_.rows; ++j)
              {
                const std::size_t i = index(unsigned(c), j);
                if (vx_[i] != 0.0 || vy_[i] != 0.0 || om_[i] != 0.0)
                  reach_[end] = 1;
              }
          }
      }
    if (reach_[0] + reach_[1] >= nx)
      reach_[0] = reach_[1] = nx;
    time_ = t;
    ++steps_;
  }

  std::array<double, 2> ParticleBar::velocity(std::size_t p) const
  {
    const std::size_t ny = layout_.rows, nx = layout_.columns;
    const unsigned c = unsigned(p / ny), j = unsigned(p % ny);
    if (c == 0 || c + 1 == nx)
      {
        const EndColumn &e = end_[c == 0 ? 0 : 1];
        return {{e.vx[j], e.vy[j]}};
      }
    const Force f = lattice_force(c, j);
    const double h = 0.5 * dt_ / lattice_.mass;
    return {{vx_[p] - h * f.fx, vy_[p] - h * f.fy}};
  }

  unsigned ParticleBar::add_gauge(const std::string &gauge_name, double x, double y, double radius)
  {
    const std::string where = "particle bar '" + name() + "', gauge " + gauge_name + ": ";
    if (!(x >= 0.0 && x <= length() && std::abs(y) <= 0.5 * settings_.width))
      throw core::InputError(where + "its centre (" + message_number(x) + ", " + message_number(y) +
                             ") m lies outside the bar (0..." + message_number(length()) + " m by +-" +
                             message_number(0.5 * settings_.width) + " m)");
    ParticleBarGauge g{gauge_name, x, y, radius, {}};
    const double r = layout_.radius;
    const long c0 = std::max(0L, long(std::floor((x - radius) / (2 * r))) - 1);
    const long c1 = std::min(long(layout_.columns) - 1, long(std::ceil((x + radius) / (2 * r))) + 1);
    for (long c = c0; c <= c1; ++c)
      for (unsigned j = 0; j < layout_.rows; ++j)
        {
          const double dx = site_x(unsigned(c)) - x, dy = site_y(j) - y;
          if (dx * dx + dy * dy <= radius * radius)
            g.members.push_back(std::uint32_t(index(unsigned(c), j)));
        }
    if (g.members.size() < 3)
      throw core::InputError(where + "a circle of radius " + message_number(radius) + " m holds " +
                             std::to_string(g.members.size()) + " disks of radius " + message_number(r) +
                             " m; it needs at least 3 (give a larger gauge radius)");
    gauges_.push_back(std::move(g));
    return unsigned(gauges_.size() - 1);
  }

  double ParticleBar::gauge_strain(unsigned gi) const
  {
    // u_x = a + b (X - Xm) + c (Y - Ym) by least squares; b is du_x/dx
    const ParticleBarGauge &g = gauges_.at(gi);
    const std::size_t ny = layout_.rows;
    double xm = 0, ym = 0, um = 0;
    for (std::uint32_t p : g.members)
      {
        xm += site_x(unsigned(p / ny));
        ym += site_y(unsigned(p % ny));
        um += ux_[p];
      }
    const double n = double(g.members.size());
    xm /= n, ym /= n, um /= n;
    double sxx = 0, sxy = 0, syy = 0, sxu = 0, syu = 0;
    for (std::uint32_t p : g.members)
      {
        const double dx = site_x(unsigned(p / ny)) - xm, dy = site_y(unsigned(p % ny)) - ym, du = ux_[p] - um;
        sxx += dx * dx, sxy += dx * dy, syy += dy * dy, sxu += dx * du, syu += dy * du;
      }
    const double det = sxx * syy - sxy * sxy;
    return det > 0.0 ? (sxu * syy - syu * sxy) / det : sxu / sxx;
  }

  namespace
  {
    /// Branch (+-r, 0) times the axial force on disk p over r: the normal
    /// force of each horizontal pair it is in. The disk's axial stress is
    /// r / ((2r)^2 t) times this.
    double axial_pair_forces(const PairLaw &law, const std::vector<double> &ux, std::size_t p, std::size_t ny,
                             std::size_t nx)
    {
      const std::size_t c = p / ny;
      double sum = 0.0;
      if (c + 1 < nx)
        sum += law.normal(ux[p + ny] - ux[p]);
      if (c > 0)
        sum += law.normal(ux[p] - ux[p - ny]);
      return sum;
    }
  } // namespace

  std::vector<double> ParticleBar::axial_stress() const
  {
    const PairLaw law = pair_law(lattice_);
    const double r = layout_.radius;
    std::vector<double> stress(ux_.size());
    for (std::size_t p = 0; p < stress.size(); ++p)
      stress[p] = axial_pair_forces(law, ux_, p, layout_.rows, layout_.columns) * r / (4.0 * r * r * settings_.thickness);
    return stress;
  }

  io::PointCloud ParticleBar::field_cloud(double x0) const
  {
    io::PointCloud cloud;
    const std::size_t n = particle_count();
    std::vector<double> u(n), v(n), radius(n, layout_.radius);
    cloud.x.resize(n);
    cloud.y.resize(n);
    for (unsigned c = 0; c < columns(); ++c)
      for (unsigned j = 0; j < rows(); ++j)
        {
          const std::size_t i = index(c, j);
          cloud.x[i] = x0 + site_x(c) + ux_[i];
          cloud.y[i] = site_y(j) + uy_[i];
          u[i] = ux_[i];
          v[i] = velocity(i)[0];
        }
    cloud.scalars = {{"radius", radius}, {"axial_displacement", u}, {"axial_velocity", v}, {"axial_stress", axial_stress()}};
    return cloud;
  }

  double ParticleBar::gauge_stress(unsigned gi) const
  {
    const ParticleBarGauge &g = gauges_.at(gi);
    const PairLaw law = pair_law(lattice_);
    double sum = 0.0;
    for (std::uint32_t p : g.members)
      sum += axial_pair_forces(law, ux_, p, layout_.rows, layout_.columns);
    const double r = layout_.radius;
    return sum * r / (double(g.members.size()) * 4.0 * r * r * settings_.thickness);
  }

  double ParticleBar::gauge_velocity(unsigned gi) const
  {
    const ParticleBarGauge &g = gauges_.at(gi);
    double sum = 0.0;
    for (std::uint32_t p : g.members)
      sum += velocity(p)[0];
    return sum / double(g.members.size());
  }

  ParticleBarEnergy ParticleBar::energy() const
  {
    ParticleBarEnergy e;
    const PairLaw law = pair_law(lattice_);
    const unsigned nx = layout_.columns, ny = layout_.rows;
    const double m = lattice_.mass, I = lattice_.inertia(), h = 0.5 * dt_, r = layout_.radius;
    for (unsigned c = 0; c < nx; ++c)
      {
        const bool quiet = skip_quiet_ && c >= reach_[0] && c < nx - reach_[1];
        if (quiet)
          continue;
        for (unsigned j = 0; j < ny; ++j)
          {
            const std::size_t i = index(c, j);
            double vx, vy, om;
            const Force f = lattice_force(c, j);
            if (c == 0 || c + 1 == nx)
              {
                const EndColumn &end = end_[c == 0 ? 0 : 1];
                vx = end.vx[j], vy = end.vy[j];
                om = om_[i] - h * (f.m + end.last_m[j]) / I;
              }
            else
              vx = vx_[i] - h * f.fx / m, vy = vy_[i] - h * f.fy / m, om = om_[i] - h * f.m / I;
            // leapfrog's kinetic energy m v(n - 1/2).v(n + 1/2) / 2, v(n -+ 1/2) = 2 v(n) - v(n +- 1/2)
            e.kinetic += 0.5 * m * ((2 * vx - vx_[i]) * vx_[i] + (2 * vy - vy_[i]) * vy_[i]) +
                         0.5 * I * (2 * om - om_[i]) * om_[i];
            if (c + 1 < nx)
              {
                const std::size_t k = index(c + 1, j);
                e.strain += law.energy(ux_[k] - ux_[i], uy_[k] - uy_[i] - r * (th_[i] + th_[k]), th_[k] - th_[i]);
              }
            if (j + 1 < ny)
              {
                const std::size_t k = i + 1;
                e.strain += law.energy(uy_[k] - uy_[i], -(ux_[k] - ux_[i]) - r * (th_[i] + th_[k]), th_[k] - th_[i]);
              }
          }
      }
    e.dashpot_absorbed = end_[0].absorbed + end_[1].absorbed;
    e.external_work = end_[0].work + end_[1].work;
    return e;
  }

  std::size_t ParticleBar::bytes() const
  {
    return 6 * sizeof(double) * particle_count() + end_.size() * 12 * sizeof(double) * layout_.rows +
           drifted_.capacity();
  }

  void ParticleBar::save_state(core::BinaryWriter &out) const
  {
    for (const std::vector<double> *x : {&ux_, &uy_, &th_, &vx_, &vy_, &om_})
      out.vec(*x);
    for (const EndColumn &e : end_)
      {
        for (const std::vector<double> *x :
             {&e.fx, &e.fy, &e.m, &e.last_fx, &e.last_fy, &e.last_m, &e.dash_fx, &e.dash_fy, &e.vx, &e.vy})
          out.vec(*x);
        out.pod(e.work), out.pod(e.absorbed);
      }
    out.pod(dt_), out.pod(time_), out.pod(started_), out.pod(steps_), out.pod(particle_steps_);
    out.pod(reach_[0]), out.pod(reach_[1]), out.pod(active_columns_);
  }

  void ParticleBar::restore_state(core::BinaryReader &in)
  {
    for (std::vector<double> *x : {&ux_, &uy_, &th_, &vx_, &vy_, &om_})
      in.vec_of_size(*x);
    for (EndColumn &e : end_)
      {
        for (std::vector<double> *x :
             {&e.fx, &e.fy, &e.m, &e.last_fx, &e.last_fy, &e.last_m, &e.dash_fx, &e.dash_fy, &e.vx, &e.vy})
          in.vec_of_size(*x);
        in.pod(e.work), in.pod(e.absorbed);
      }
    in.pod(dt_), in.pod(time_), in.pod(started_), in.pod(steps_), in.pod(particle_steps_);
    in.pod(reach_[0]), in.pod(reach_[1]), in.pod(active_columns_);
  }
} // namespace kolsky::dem
