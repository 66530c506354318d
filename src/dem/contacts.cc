#include <kolsky/core/interrupt.h>
#include <kolsky/dem/contacts.h>

#include <cmath>

namespace kolsky::dem
{
  void Contacts::resize(std::size_t n)
  {
    // The arrays of a large specimen's contacts take a noticeable time each
    // to fill: a stop is heeded between them.
    auto grow = [n](auto &array) {
      array.resize(n);
      core::throw_if_stop_requested("making the contact list");
    };
    grow(i), grow(j), grow(state), grow(klass), grow(fs_linear), grow(fs_bond), grow(m_bond), grow(gap_bond);
    grow(tensile), grow(cohesion), grow(fx), grow(fy), grow(mi), grow(mj);
  }

  std::size_t Contacts::bytes() const
  {
    return (i.capacity() + j.capacity()) * 4 + state.capacity() + klass.capacity() +
           (fs_linear.capacity() + fs_bond.capacity() + m_bond.capacity() + fx.capacity() +
            fy.capacity() + mi.capacity() + mj.capacity()) * 8 +
           (gap_bond.capacity() + tensile.capacity() + cohesion.capacity()) * 4;
  }

  void Contacts::copy_from(const Contacts &o, std::size_t from, std::size_t to)
  {
    i[to]         = o.i[from];
    j[to]         = o.j[from];
    state[to]     = o.state[from];
    klass[to]     = o.klass[from];
    fs_linear[to] = o.fs_linear[from];
    fs_bond[to]   = o.fs_bond[from];
    m_bond[to]    = o.m_bond[from];
    gap_bond[to]  = o.gap_bond[from];
    tensile[to]   = o.tensile[from];
    cohesion[to]  = o.cohesion[from];
    fx[to]        = o.fx[from];
    fy[to]        = o.fy[from];
    mi[to]        = o.mi[from];
    mj[to]        = o.mj[from];
  }

  void Contacts::make_fresh(std::size_t to, std::uint32_t pi, std::uint32_t pj, std::uint8_t contact_class)
  {
    i[to]     = pi;
    j[to]     = pj;
    state[to] = 0;
    klass[to] = contact_class;
    fs_linear[to] = fs_bond[to] = m_bond[to] = 0;
    gap_bond[to] = tensile[to] = cohesion[to] = 0;
    fx[to] = fy[to] = mi[to] = mj[to] = 0;
  }

  std::vector<ClassCoefficients> class_coefficients(const ContactParameters &parameters)
  {
    std::vector<ClassCoefficients> coef;
    for (std::size_t k = 0; k < parameters.classes(); ++k)
      {
        const ContactClassParameters &c = parameters.of_class(k);
        coef.push_back({c.linear_modulus, 1.0 / c.linear_stiffness_ratio, c.friction, c.bond_modulus,
                        1.0 / c.bond_stiffness_ratio, std::tan(c.friction_angle * M_PI / 180.0)});
      }
    return coef;
  }

  BondProperties bond_properties(const Contacts &contacts, const Particles &p, const ClassCoefficients &k,
                                 std::size_t c, double thickness, double beta)
  {
    const double ri = p.radius[contacts.i[c]], rj = p.radius[contacts.j[c]];
    BondProperties b;
    b.geometry = bond_geometry(ri, rj, thickness);
    b.kn       = pfc_normal_stiffness(k.e_bond, ri, rj, thickness);
    b.ks       = b.kn * k.inv_ratio_bond;
    b.krot     = k.e_bond / (ri + rj) * b.geometry.inertia;
    b.tensile  = contacts.tensile[c];
    b.cohesion = contacts.cohesion[c];
    b.tan_phi  = k.tan_phi;
    b.beta     = beta;
    return b;
  }

  namespace
  {
    // What the vector loop cannot do in contact order goes through small
    // buffers of one chunk: the energy sums (so that they are summed in
    // contact order), the divisions of the rare slip terms, and the break
    // bookkeeping.
    constexpr std::size_t chunk = 128;
    constexpr double sliding = 1, opened_near = 2, opened_far = 3; // slip_kind, else 0

    struct ChunkBuffers
    {
      double slip_kind[chunk], slip_num[chunk], slip_fs[chunk], slip_ks[chunk];
      double e_visc[chunk], mode[chunk], bond_on[chunk];
      std::uint32_t cls[chunk];
    };

    // The byte arrays widened first: bytes in the vector loop would make it
    // 16 contacts wide and spill.
    void widen_bytes(const Contacts &cs, std::size_t c0, std::size_t len, ChunkBuffers &buf)
    {
      for (std::size_t u = 0; u < len; ++u)
        {
          buf.cls[u]     = cs.klass[c0 + u];
          buf.bond_on[u] = (cs.state[c0 + u] & contact_bonded) ? 1.0 : 0.0;
        }
    }

    // The kernel over one chunk. Free of branches so that it vectorises:
    // every part (linear contact, bond, damping) is evaluated for every
    // contact and the results are selected. In a touching packing the sign
    // of the gap is a coin toss, so branches on it would mispredict half the
    // time.
    template <bool Damped>
    void force_chunk(Contacts &cs, const Particles &p, const ClassCoefficients *__restrict coef,
                     const ContactKernelSettings &s, std::size_t c0, std::size_t len, ChunkBuffers &buf)
    {
      const double dt = s.dt, t = s.thickness, beta = s.beta, zeta2 = s.zeta2, hold_bonded = s.hold_bonded;
      const double *__restrict x = p.x.data(), *__restrict y = p.y.data();
      const double *__restrict vx = p.vx.data(), *__restrict vy = p.vy.data();
      const double *__restrict om = p.omega.data(), *__restrict rad = p.radius.data();
      const double *__restrict mass = p.mass.data();
      const std::uint32_t *__restrict ci = cs.i.data(), *__restrict cj = cs.j.data();
      double *__restrict fsl = cs.fs_linear.data(), *__restrict fsb = cs.fs_bond.data();
      double *__restrict mb = cs.m_bond.data();
      const float *__restrict g0 = cs.gap_bond.data(), *__restrict sig = cs.tensile.data();
      const float *__restrict coh = cs.cohesion.data();
      double *__restrict ofx = cs.fx.data(), *__restrict ofy = cs.fy.data();
      double *__restrict omi = cs.mi.data(), *__restrict omj = cs.mj.data();
      double *__restrict slip_kind = buf.slip_kind, *__restrict slip_num = buf.slip_num;
      double *__restrict slip_fs = buf.slip_fs, *__restrict slip_ks = buf.slip_ks;
      double *__restrict e_visc = buf.e_visc, *__restrict mode = buf.mode;
      const double *__restrict bond_on = buf.bond_on;
      const std::uint32_t *__restrict cls = buf.cls;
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
          // an unbonded pair apart has no force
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
          const double geo = pfc_area_over_length(rmin, t, inv_L);

          // linear part; an intact bond holds it elastic unless bonded
          // contacts slide (ContactParameters::bonded_contacts_slide)
          const double fs_old = fsl[c];
          const double kn = geo * k.e_lin, ks = kn * k.inv_ratio_lin;
          const LinearContactForces<double> lin =
            linear_contact_law(kn, ks, k.mu, g, dus, fs_old, bonded * hold_bonded);
          fsl[c] = lin.fs;
          // an open pair out of reach takes the stiffness of pfc_normal_stiffness (slip_kind opened_far)
          const double has_ks = ks > 0.0 ? 1.0 : 0.0;
          slip_kind[u] = lin.slipping * sliding + lin.opened * (active * has_ks * opened_near + (1.0 - active) * opened_far);
          slip_num[u]  = lin.slip_numerator;
          slip_fs[u]   = fs_old;
          slip_ks[u]   = ks;

          // bond part; an unbonded contact keeps its zero bond force and moment
          const double I_b  = t * 8.0 * rmin * rmin * rmin / 12.0;
          const double kn_b = geo * k.e_bond, ks_b = kn_b * k.inv_ratio_bond;
          const double fsb_old = fsb[c], mb_old = mb[c];
          const BondForces<double> bond =
            parallel_bond_law(kn_b, ks_b, k.e_bond * inv_L * I_b, g - double(g0[c]), dus, om[j] - om[i], dt,
                              fsb_old, mb_old, inv_r, t, beta, double(sig[c]), double(coh[c]), k.tan_phi, bonded);
          // fs_bond / m_bond of a bond that breaks keep their last values for the crack log
          fsb[c]  = bonded * bond.fs + (1.0 - bonded) * fsb_old;
          mb[c]   = bonded * bond.m + (1.0 - bonded) * mb_old;
          mode[u] = bond.outcome;

          const double keep = bond.keep;
          double Fn = lin.fn + keep * bond.fn, Fs = lin.fs + keep * bond.fs;
          const double M = keep * bond.m;
          if constexpr (Damped)
            {
              const double on     = g < 0 ? 1.0 : 0.0;
              const double kn_sum = on * kn + keep * kn_b, ks_sum = on * ks + keep * ks_b;
              const double meff   = mass[i] * mass[j] / (mass[i] + mass[j]);
              const double vn     = dvx * nx + dvy * ny;
              e_visc[u] = viscous_dashpots(zeta2, meff, kn_sum, ks_sum, vn, vs, dt, Fn, Fs);
            }
          else
            (void)mass, (void)zeta2, (void)e_visc;
          ofx[c] = Fn * nx - Fs * ny;
          ofy[c] = Fn * ny + Fs * nx;
          omi[c] = di * Fs + M;
          omj[c] = dj * Fs - M;
        }
    }

    // The chunk's slip and damping work in contact order, and its breaks.
    template <bool Damped>
    void settle_chunk(Contacts &cs, const Particles &p, const ClassCoefficients *coef, double thickness,
                      std::size_t c0, std::size_t len, const ChunkBuffers &buf, ContactBlockSums &sums)
    {
      for (std::size_t u = 0; u < len; ++u)
        {
          const std::size_t c = c0 + u;
          if (buf.slip_kind[u] == sliding)
            sums.slip += buf.slip_num[u] / buf.slip_ks[u];
          else if (buf.slip_kind[u] == opened_near)
            sums.slip += 0.5 * buf.slip_fs[u] * buf.slip_fs[u] / buf.slip_ks[u];
          else if (buf.slip_kind[u] == opened_far)
            {
              const ClassCoefficients &k = coef[buf.cls[u]];
              const double ks =
                pfc_normal_stiffness(k.e_lin, p.radius[cs.i[c]], p.radius[cs.j[c]], thickness) * k.inv_ratio_lin;
              if (ks > 0)
                sums.slip += 0.5 * buf.slip_fs[u] * buf.slip_fs[u] / ks;
            }
          if constexpr (Damped)
            sums.viscous += buf.e_visc[u];
          if (buf.mode[u] != 0.0)
            {
              cs.state[c] = std::uint8_t((cs.state[c] & ~contact_bonded) | contact_was_bonded | contact_broke_now |
                                         (buf.mode[u] == 2.0 ? contact_broke_shear : 0));
              sums.breaks += 1;
            }
        }
    }

    template <bool Damped>
    ContactBlockSums force_block(Contacts &cs, const Particles &p, const ClassCoefficients *coef,
                                 const ContactKernelSettings &s, std::size_t lo, std::size_t hi)
    {
      ChunkBuffers buf;
      ContactBlockSums sums;
      for (std::size_t c0 = lo; c0 < hi; c0 += chunk)
        {
          const std::size_t len = std::min(chunk, hi - c0);
          widen_bytes(cs, c0, len, buf);
          force_chunk<Damped>(cs, p, coef, s, c0, len, buf);
          settle_chunk<Damped>(cs, p, coef, s.thickness, c0, len, buf, sums);
        }
      return sums;
    }
  } // namespace

  ContactBlockSums contact_forces(Contacts &contacts, const Particles &p, const ClassCoefficients *coefficients,
                                  const ContactKernelSettings &settings, std::size_t lo, std::size_t hi)
  {
    if (settings.zeta2 > 0)
      return force_block<true>(contacts, p, coefficients, settings, lo, hi);
    return force_block<false>(contacts, p, coefficients, settings, lo, hi);
  }

  ContactStrainEnergy contact_strain_energy(const Contacts &cs, const Particles &p,
                                            const ClassCoefficients *coefficients, double thickness,
                                            double beta, std::size_t lo, std::size_t hi)
  {
    ContactStrainEnergy e;
    for (std::size_t c = lo; c < hi; ++c)
      {
        const std::uint32_t i = cs.i[c], j = cs.j[c];
        const double ri = p.radius[i], rj = p.radius[j];
        const double g  = std::sqrt((p.x[j] - p.x[i]) * (p.x[j] - p.x[i]) +
                                   (p.y[j] - p.y[i]) * (p.y[j] - p.y[i])) - ri - rj;
        const ClassCoefficients &k = coefficients[cs.klass[c]];
        if (g < 0)
          {
            const double kn = pfc_normal_stiffness(k.e_lin, ri, rj, thickness);
            const double ks = kn * k.inv_ratio_lin;
            e.linear += 0.5 * kn * g * g + (ks > 0 ? 0.5 * cs.fs_linear[c] * cs.fs_linear[c] / ks : 0.0);
          }
        if (cs.state[c] & contact_bonded)
          {
            const BondProperties bp = bond_properties(cs, p, k, c, thickness, beta);
            e.bond += bond_energy(bp, bp.kn * (g - double(cs.gap_bond[c])), cs.fs_bond[c], cs.m_bond[c]);
          }
      }
    return e;
  }
} // namespace kolsky::dem
