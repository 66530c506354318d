#include <kolsky/dem/contact_law.h>
#include <kolsky/dem/integration.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace kolsky::dem
{
  namespace
  {
    // Branch-free so that it vectorises: a held dof keeps its value by
    // selection (not by adding zero), exactly as if it were skipped; the
    // selection masks are made a chunk at a time.
    constexpr std::size_t chunk = 256;

    struct HeldMasks
    {
      double x[chunk], y[chunk], r[chunk];
    };

    void held_masks(const std::uint8_t *fix, std::size_t q0, std::size_t len, HeldMasks &h)
    {
      for (std::size_t u = 0; u < len; ++u)
        {
          const std::uint8_t f = fix[q0 + u];
          h.x[u] = (f & fix_x) ? 1.0 : 0.0;
          h.y[u] = (f & fix_y) ? 1.0 : 0.0;
          h.r[u] = (f & fix_rotation) ? 1.0 : 0.0;
        }
    }

    // One chunk of the kick (and, with Drift, the drift that follows it: the
    // arithmetic per particle is that of half_kick then drift). PFC local
    // damping: F_d = -alpha |F| sign(v) a component; its work is F_d times
    // the mean velocity of the kick, which is exactly the part of the
    // kinetic-energy change it causes. Without damping the step keeps its
    // own arithmetic (one division for h/m and h/I).
    template <bool Drift, bool Damped>
    void kick_chunk(Particles &p, std::size_t q0, std::size_t len, double dt, double alpha, const HeldMasks &held,
                    KickSums &sums)
    {
      const double h = 0.5 * dt;
      double *__restrict vx = p.vx.data(), *__restrict vy = p.vy.data(), *__restrict om = p.omega.data();
      double *__restrict x = p.x.data(), *__restrict y = p.y.data(), *__restrict rot = p.rotation.data();
      const double *__restrict fx = p.fx.data(), *__restrict fy = p.fy.data(), *__restrict mo = p.moment.data();
      const double *__restrict ma = p.mass.data(), *__restrict in = p.inertia.data();
      const double *__restrict hx = held.x, *__restrict hy = held.y, *__restrict hr = held.r;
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
              (void)alpha;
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
          else
            (void)x, (void)y, (void)rot;
        }
      sums.vmax2 = max_of(sums.vmax2, vm);
      sums.damping_work -= work;
    }

    template <bool Drift, bool Damped>
    KickSums kick_chunks(Particles &p, std::size_t lo, std::size_t hi, double dt, double alpha)
    {
      KickSums sums;
      HeldMasks held;
      for (std::size_t q0 = lo; q0 < hi; q0 += chunk)
        {
          const std::size_t len = std::min(chunk, hi - q0);
          held_masks(p.fixity.data(), q0, len, held);
          kick_chunk<Drift, Damped>(p, q0, len, dt, alpha, held, sums);
        }
      return sums;
    }
  } // namespace

  KickSums kick_block(Particles &p, std::size_t lo, std::size_t hi, double dt, double alpha, bool drift)
  {
    if (drift)
      return alpha == 0.0 ? kick_chunks<true, false>(p, lo, hi, dt, alpha) : kick_chunks<true, true>(p, lo, hi, dt, alpha);
    return alpha == 0.0 ? kick_chunks<false, false>(p, lo, hi, dt, alpha) : kick_chunks<false, true>(p, lo, hi, dt, alpha);
  }

  double drift_block(Particles &p, std::size_t lo, std::size_t hi, double dt)
  {
    double *__restrict x = p.x.data(), *__restrict y = p.y.data(), *__restrict rot = p.rotation.data();
    const double *__restrict vx = p.vx.data(), *__restrict vy = p.vy.data(), *__restrict om = p.omega.data();
    double vmax2 = 0; // max of |v|^2, exact in any order
#pragma omp simd reduction(max : vmax2)
    for (std::size_t q = lo; q < hi; ++q)
      {
        x[q] += dt * vx[q];
        y[q] += dt * vy[q];
        rot[q] += dt * om[q];
        vmax2 = max_of(vmax2, vx[q] * vx[q] + vy[q] * vy[q]);
      }
    return vmax2;
  }
} // namespace kolsky::dem
