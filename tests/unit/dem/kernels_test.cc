// The stateless contact kernels against the formulas of doc/model.md 2.3.
#include <kolsky/dem/contact_law.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace kolsky::dem;

namespace
{
  BondProperties quartz_like_bond(double r, double t)
  {
    BondProperties b;
    b.geometry = bond_geometry(r, r, t);
    b.kn       = pfc_normal_stiffness(95e9, r, r, t);
    b.ks       = b.kn / 1.5;
    b.krot     = 95e9 / (2 * r) * b.geometry.inertia;
    b.tensile  = 105e6;
    b.cohesion = 196e6;
    b.tan_phi  = std::tan(30.0 * M_PI / 180.0);
    b.beta     = 1.0;
    return b;
  }
} // namespace

TEST(DemKernels, PfcStiffnessRule)
{
  // k_n = A E / L, A = 2 min(R1,R2) t, L = R1 + R2; wall: L = R.
  EXPECT_DOUBLE_EQ(pfc_normal_stiffness(10e9, 1e-4, 2e-4, 1e-3), 2 * 1e-4 * 1e-3 * 10e9 / 3e-4);
  EXPECT_DOUBLE_EQ(pfc_normal_stiffness(10e9, 1e-4, 0.0, 1e-3), 2 * 1e-3 * 10e9);
  const BondGeometry g = bond_geometry(1e-4, 2e-4, 1e-3);
  EXPECT_DOUBLE_EQ(g.radius, 1e-4);
  EXPECT_DOUBLE_EQ(g.area, 2e-7);
  EXPECT_DOUBLE_EQ(g.inertia, 1e-3 * std::pow(2e-4, 3) / 12);
}

TEST(DemKernels, BondBreaksInSlowTensionAtTensileStrength)
{
  const BondProperties b = quartz_like_bond(1e-4, 1e-3);
  // strain in increments of 1e-4 of the failure opening
  const double u_fail = b.tensile * b.geometry.area / b.kn;
  double fn = 0, fs = 0, m = 0, un = 0;
  BondOutcome out = BondOutcome::intact;
  while (out == BondOutcome::intact && un < 2 * u_fail)
    {
      un += 1e-4 * u_fail;
      out = parallel_bond(b, un, 0.0, 0.0, fn, fs, m);
    }
  ASSERT_EQ(out, BondOutcome::tension);
  EXPECT_NEAR(fn / b.geometry.area, b.tensile, 2e-4 * b.tensile);
  // compression is unlimited
  fn = fs = m = 0;
  EXPECT_EQ(parallel_bond(b, -100 * u_fail, 0.0, 0.0, fn, fs, m), BondOutcome::intact);
}

TEST(DemKernels, BendingMomentEntersTheNormalStress)
{
  BondProperties b = quartz_like_bond(1e-4, 1e-3);
  // pure bending: sigma = beta |M| rbar / I_b reaches sigma_t at M = sigma_t I_b / rbar
  const double m_fail = b.tensile * b.geometry.inertia / b.geometry.radius;
  const double dth    = 1e-4 * m_fail / b.krot;
  double fn = 0, fs = 0, m = 0;
  BondOutcome out = BondOutcome::intact;
  for (int k = 0; k < 20000 && out == BondOutcome::intact; ++k)
    out = parallel_bond(b, 0.0, 0.0, dth, fn, fs, m);
  ASSERT_EQ(out, BondOutcome::tension);
  EXPECT_NEAR(m, m_fail, 2e-4 * m_fail);
  // beta = 0: the force-only equations of the paper, bending never breaks it
  b.beta = 0;
  fn = fs = m = 0;
  EXPECT_EQ(parallel_bond(b, 0.0, 0.0, 3 * m_fail / b.krot, fn, fs, m), BondOutcome::intact);
}

TEST(DemKernels, ShearFailureFollowsMohrCoulombEnvelopeWithTensionCap)
{
  const BondProperties b = quartz_like_bond(1e-4, 1e-3);
  // three normal stresses: two compressive, one tensile (below sigma_t)
  for (double sigma_n : {-150e6, -40e6, 50e6})
    {
      const double un       = sigma_n * b.geometry.area / b.kn;
      const double tau_max  = sigma_n <= 0 ? b.cohesion - sigma_n * b.tan_phi : b.cohesion;
      const double dus      = 1e-4 * tau_max * b.geometry.area / b.ks;
      double fn = 0, fs = 0, m = 0;
      BondOutcome out = BondOutcome::intact;
      for (int k = 0; k < 30000 && out == BondOutcome::intact; ++k)
        out = parallel_bond(b, un, dus, 0.0, fn, fs, m);
      ASSERT_EQ(out, BondOutcome::shear) << "sigma_n = " << sigma_n;
      EXPECT_NEAR(fn / b.geometry.area, sigma_n, 1e-9 * std::fabs(sigma_n));
      EXPECT_NEAR(std::fabs(fs) / b.geometry.area, tau_max, 2e-4 * tau_max) << "sigma_n = " << sigma_n;
    }
}

TEST(DemKernels, BrokenContactSlidesAtFriction)
{
  const double kn = 1e6, ks = 5e5, mu = 0.4, gap = -1e-6; // F_n = -1 N
  double fs = 0, slip = 0;
  double fn = 0;
  // elastic until mu |F_n|
  fn = linear_contact(kn, ks, mu, gap, 0.5e-6, fs, slip);
  EXPECT_DOUBLE_EQ(fn, -1.0);
  EXPECT_DOUBLE_EQ(fs, 0.25);
  EXPECT_EQ(slip, 0.0);
  // then sliding: the shear force stays at mu |F_n| and the slip work is force x slip
  for (int k = 0; k < 10; ++k)
    linear_contact(kn, ks, mu, gap, 1e-6, fs, slip);
  EXPECT_DOUBLE_EQ(fs, mu * 1.0);
  // slip work = mean force of the step x slip of the step: the first sliding
  // step goes 0.25 -> 0.4 N with 0.7e-6 m of slip, the nine others slip 1e-6 m at
  // 0.4 N. With this definition spring energy + slip work = <F> du exactly.
  EXPECT_NEAR(slip, 0.5 * (0.25 + 0.4) * 0.7e-6 + 9 * 0.4 * 1e-6, 1e-18);
  // no tension: separated contact carries nothing and forgets its shear
  EXPECT_EQ(linear_contact(kn, ks, mu, 1e-7, 1e-6, fs, slip), 0.0);
  EXPECT_EQ(fs, 0.0);
}

TEST(DemKernels, GaussianDrawsAreSeededAndHaveTheirMoments)
{
  std::mt19937_64 a(12345), b(12345);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int k = 0; k < n; ++k)
    {
      const double va = positive_gaussian(a, 105e6, 22e6);
      EXPECT_EQ(va, positive_gaussian(b, 105e6, 22e6));
      s += va;
      s2 += va * va;
    }
  const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 105e6, 3 * 22e6 / std::sqrt(double(n)) + 1e4);
  EXPECT_NEAR(sd, 22e6, 0.01 * 22e6);
  EXPECT_EQ(positive_gaussian(a, 23e6, 0.0), 23e6);
}

TEST(DemKernels, Table3Parameters)
{
  const ContactParameters p = ContactParameters::granite_table3();
  ASSERT_EQ(p.transgranular.size(), 4u);
  EXPECT_EQ(p.intergranular.bond_modulus, 0.2e9);
  EXPECT_EQ(p.intergranular.tensile_mean, 23e6);
  EXPECT_EQ(p.transgranular[0].linear_modulus, 95e9);
  EXPECT_EQ(p.transgranular[2].tensile_std, 14e6);
  EXPECT_EQ(p.of_class(2).name, "alkali feldspar");
}
