// The contact kernels of contact_law.h on SIMD lanes against the same
// kernels on one double at a time, bit for bit, over random contacts.
#include <kolsky/dem/contact_law.h>
#include <kolsky/dem/lanes.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>

using namespace kolsky::dem;

namespace
{
  constexpr std::size_t N = 4;
  using L                 = Lanes<N>;

  std::uint64_t bits(double v)
  {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
  }

  // One random contact: the kernels' inputs.
  struct Sample
  {
    double kn, ks, mu, gap, dus, fs_old, held;                // linear part
    double kn_b, ks_b, krot, un, dom, dt, fsb_old, mb_old;    // bond part
    double inv_r, t, beta, tensile, cohesion, tan_phi, bonded;
    double zeta2, meff, vn, vs;                               // dashpots
  };

  Sample draw(std::mt19937_64 &rng)
  {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto pick = [&](double a, double b) { return a + (b - a) * u(rng); };
    Sample s;
    const double r = pick(0.5e-4, 2e-4), t = pick(1e-4, 4e-4);
    s.t     = t;
    s.inv_r = 1.0 / r;
    s.kn    = pfc_normal_stiffness(pick(1e9, 1e11), r, pick(0.5e-4, 2e-4), t);
    s.ks    = u(rng) < 0.05 ? 0.0 : s.kn / pick(1.0, 4.0);
    s.mu    = pick(0.1, 0.9);
    // overlaps and gaps of the order of a micro-strain of the radius, some exactly 0
    const double scale = 1e-6 * r;
    s.gap    = u(rng) < 0.02 ? 0.0 : pick(-3.0, 1.0) * scale;
    s.dus    = pick(-1.0, 1.0) * scale;
    s.fs_old = u(rng) < 0.1 ? 0.0 : pick(-1.0, 1.0) * s.mu * s.kn * scale;
    s.held   = u(rng) < 0.5 ? 1.0 : 0.0;
    // the bond: strengths so that about a third break, in tension or in shear
    s.bonded   = u(rng) < 0.7 ? 1.0 : 0.0;
    s.kn_b     = s.kn * pick(0.5, 2.0);
    s.ks_b     = s.kn_b / pick(1.0, 3.0);
    s.krot     = s.kn_b * r * r / 3.0;
    s.un       = pick(-3.0, 2.0) * scale;
    s.dom      = pick(-1.0, 1.0) * 1e-2;
    s.dt       = u(rng) < 0.1 ? 1.0 : pick(1e-9, 1e-7);
    s.fsb_old  = pick(-1.0, 1.0) * s.kn_b * scale;
    s.mb_old   = pick(-1.0, 1.0) * s.krot * 1e-6;
    s.beta     = u(rng) < 0.2 ? 0.0 : 1.0;
    const double stress = s.kn_b * scale * 0.5 * s.inv_r / t; // bond stress at one unit of `scale`
    s.tensile  = pick(0.3, 3.0) * stress;
    s.cohesion = pick(0.3, 3.0) * stress;
    s.tan_phi  = std::tan(pick(5.0, 40.0) * M_PI / 180.0);
    s.zeta2    = u(rng) < 0.5 ? 0.0 : pick(0.0, 0.4);
    s.meff     = pick(1e-9, 1e-7);
    s.vn       = pick(-1.0, 1.0);
    s.vs       = pick(-1.0, 1.0);
    return s;
  }

  // Every output of the kernels for one contact, on value type T.
  template <class T>
  struct Outputs
  {
    LinearContactForces<T> lin;
    BondForces<T> bond;
    T fn, fs, e_visc, peak, strength, k;
  };

  template <class T, class Get>
  Outputs<T> run(Get in)
  {
    Outputs<T> o;
    o.lin  = linear_contact_law<T>(in(&Sample::kn), in(&Sample::ks), in(&Sample::mu), in(&Sample::gap),
                                  in(&Sample::dus), in(&Sample::fs_old), in(&Sample::held));
    o.bond = parallel_bond_law<T>(in(&Sample::kn_b), in(&Sample::ks_b), in(&Sample::krot), in(&Sample::un),
                                  in(&Sample::dus), in(&Sample::dom), in(&Sample::dt), in(&Sample::fsb_old),
                                  in(&Sample::mb_old), in(&Sample::inv_r), in(&Sample::t), in(&Sample::beta),
                                  in(&Sample::tensile), in(&Sample::cohesion), in(&Sample::tan_phi),
                                  in(&Sample::bonded));
    o.fn = o.lin.fn + o.bond.keep * o.bond.fn;
    o.fs = o.lin.fs + o.bond.keep * o.bond.fs;
    o.e_visc = viscous_dashpots<T>(in(&Sample::zeta2), in(&Sample::meff), in(&Sample::kn), in(&Sample::ks),
                                   in(&Sample::vn), in(&Sample::vs), in(&Sample::dt), o.fn, o.fs);
    const T sigma_n = o.bond.fn * (0.5 * in(&Sample::inv_r) / in(&Sample::t));
    o.peak     = bond_peak_stress<T>(sigma_n, o.bond.m, in(&Sample::beta), in(&Sample::inv_r), in(&Sample::t));
    o.strength = bond_shear_strength<T>(sigma_n, in(&Sample::cohesion), in(&Sample::tan_phi));
    o.k        = pfc_area_over_length<T>(1.0 / in(&Sample::inv_r), in(&Sample::t), in(&Sample::inv_r)) * in(&Sample::kn);
    return o;
  }

  // The outputs as a list, lane `k` of the lane outputs or the scalar ones.
  std::vector<double> flatten(const Outputs<double> &o)
  {
    return {o.lin.fn, o.lin.fs, o.lin.slipping, o.lin.opened, o.lin.slip_numerator, o.bond.fn, o.bond.fs,
            o.bond.m, o.bond.keep, o.bond.outcome, o.fn, o.fs, o.e_visc, o.peak, o.strength, o.k};
  }
  std::vector<double> flatten(const Outputs<L> &o, std::size_t k)
  {
    return {o.lin.fn.v[k], o.lin.fs.v[k], o.lin.slipping.v[k], o.lin.opened.v[k], o.lin.slip_numerator.v[k],
            o.bond.fn.v[k], o.bond.fs.v[k], o.bond.m.v[k], o.bond.keep.v[k], o.bond.outcome.v[k],
            o.fn.v[k], o.fs.v[k], o.e_visc.v[k], o.peak.v[k], o.strength.v[k], o.k.v[k]};
  }
} // namespace

TEST(DemKernelLanes, LanesAgreeWithScalarsBitForBit)
{
  std::mt19937_64 rng(20261218);
  std::size_t touching = 0, open = 0, sliding = 0, compressed_bonds = 0, intact = 0, tension = 0, shear = 0,
              unbonded = 0;
  for (int round = 0; round < 50000; ++round)
    {
      Sample s[N];
      for (auto &x : s)
        x = draw(rng);
      const Outputs<L> lanes = run<L>([&](double Sample::*f) { return L::map([&](std::size_t k) { return s[k].*f; }); });
      for (std::size_t k = 0; k < N; ++k)
        {
          const Outputs<double> one = run<double>([&](double Sample::*f) { return s[k].*f; });
          const std::vector<double> a = flatten(one), b = flatten(lanes, k);
          for (std::size_t q = 0; q < a.size(); ++q)
            ASSERT_EQ(bits(a[q]), bits(b[q])) << "output " << q << " of round " << round << " lane " << k;
          (s[k].gap < 0 ? touching : open) += 1;
          sliding += one.lin.slipping != 0.0;
          if (s[k].bonded == 0.0)
            ++unbonded;
          else
            {
              compressed_bonds += one.bond.fn < 0;
              (one.bond.outcome == 0.0 ? intact : one.bond.outcome == 1.0 ? tension : shear) += 1;
            }
        }
    }
  // the draws cover every branch of the laws
  EXPECT_GT(touching, 1000u);
  EXPECT_GT(open, 1000u);
  EXPECT_GT(sliding, 1000u);
  EXPECT_GT(compressed_bonds, 1000u);
  EXPECT_GT(intact, 1000u);
  EXPECT_GT(tension, 1000u);
  EXPECT_GT(shear, 1000u);
  EXPECT_GT(unbonded, 1000u);
}

TEST(DemKernelLanes, ScalarLawsAreTheKernel)
{
  // linear_contact and parallel_bond are the kernel on one double
  std::mt19937_64 rng(5);
  for (int k = 0; k < 20000; ++k)
    {
      const Sample s = draw(rng);
      double fs = s.fs_old, slip = 0;
      const double fn = linear_contact(s.kn, s.ks, s.mu, s.gap, s.dus, fs, slip);
      const LinearContactForces<double> r = linear_contact_law(s.kn, s.ks, s.mu, s.gap, s.dus, s.fs_old, 0.0);
      ASSERT_EQ(bits(fn), bits(r.fn));
      ASSERT_EQ(bits(fs), bits(r.fs));
      const double expected_slip = r.slipping != 0.0                  ? r.slip_numerator / s.ks
                                   : (r.opened != 0.0 && s.ks > 0.0) ? 0.5 * s.fs_old * s.fs_old / s.ks
                                                                      : 0.0;
      ASSERT_EQ(bits(slip), bits(expected_slip));

      BondProperties b;
      b.geometry = {1.0 / s.inv_r, 2.0 / s.inv_r * s.t, 0.0, s.t};
      b.kn = s.kn_b, b.ks = s.ks_b, b.krot = s.krot;
      b.tensile = s.tensile, b.cohesion = s.cohesion, b.tan_phi = s.tan_phi, b.beta = s.beta;
      double bfn = 0, bfs = s.fsb_old, bm = s.mb_old;
      const BondOutcome out = parallel_bond(b, s.un, s.dus, s.dom * s.dt, bfn, bfs, bm);
      const BondForces<double> q = parallel_bond_law(s.kn_b, s.ks_b, s.krot, s.un, s.dus, s.dom * s.dt, 1.0,
                                                     s.fsb_old, s.mb_old, 1.0 / b.geometry.radius, s.t, s.beta,
                                                     s.tensile, s.cohesion, s.tan_phi, 1.0);
      ASSERT_EQ(double(std::uint8_t(out)), q.outcome);
      ASSERT_EQ(bits(bfn), bits(q.fn));
      ASSERT_EQ(bits(bfs), bits(q.fs));
      ASSERT_EQ(bits(bm), bits(q.m));
    }
}
