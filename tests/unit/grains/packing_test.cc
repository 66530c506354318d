#include <kolsky/grains/packing.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <iostream>

using namespace kolsky::grains;

namespace
{
  struct Built
  {
    Packing packing;
    double seconds;
  };
  Built build(const PackingParameters &P)
  {
    const auto t0 = std::chrono::steady_clock::now();
    Built b{build_packing(P), 0};
    b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return b;
  }

  /// Area fraction of the particles whose centres lie in the inner disc of
  /// radius rho (centre counting: unbiased away from the edge).
  double inner_fraction(const Packing &p, double rho)
  {
    double a = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.centres[i].norm() < rho)
        a += M_PI * p.radii[i] * p.radii[i];
    return a / (M_PI * rho * rho);
  }

  void check_geometry(const Packing &p, const RadiusDistribution &D)
  {
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        ASSERT_GE(p.radii[i], D.r_min);
        ASSERT_LE(p.radii[i], D.r_max);
        ASSERT_TRUE(p.shape.holds(p.centres[i], p.radii[i] * (1 - 1e-9))) << "particle " << i << " leaves the shape";
      }
  }
} // namespace

// The paper's specimen: a 50 mm disc of 0.08..0.1328 mm discs (doc/model.md 2.1).
TEST(Packing, PaperDisc)
{
  PackingParameters P;
  const Built b = build(P);
  const double gap = 1e-3 * P.radii.r_min; // the bonding gap tolerance
  const double E = 95e9, t = 0.025;       // stiffest mineral (quartz), 25 mm thick
  const auto s = packing_statistics(b.packing, gap, E, t);
  std::cout << "packing.particles = " << s.particles << "\n"
            << "packing.area_fraction = " << s.area_fraction << "\n"
            << "packing.inner_area_fraction_r20mm = " << inner_fraction(b.packing, 0.020) << "\n"
            << "packing.coordination_number = " << s.coordination_number << "\n"
            << "packing.fabric_anisotropy = " << s.fabric_anisotropy << "\n"
            << "packing.max_overlap = " << s.max_overlap << " m\n"
            << "packing.max_overlap_force = " << s.max_overlap_force << " N\n"
            << "packing.relaxation_sweeps = " << b.packing.relaxation_sweeps << "\n"
            << "packing.build_time = " << b.seconds << " s\n";
  check_geometry(b.packing, P.radii);
  // The radii follow the law: pocket filling adds some smaller discs, which
  // may shift the mean radius by a few per cent at most.
  double mean_r = 0;
  for (const double r : b.packing.radii)
    mean_r += r / double(b.packing.size());
  std::cout << "packing.radius_mean = " << mean_r << " m (law " << P.radii.truncated_mean() << " m)\n";
  EXPECT_NEAR(mean_r, P.radii.truncated_mean(), 0.03 * P.radii.truncated_mean());
  EXPECT_GT(s.particles, 40000u);
  // doc/model.md 2.1: dense, area fraction at least 0.82.
  EXPECT_GE(s.area_fraction, 0.82);
  EXPECT_GE(inner_fraction(b.packing, 0.020), 0.82);
  EXPECT_LT(s.fabric_anisotropy, 0.05);
  // Every disc rests on at least two others: Z >= 4 minus the boundary layer.
  EXPECT_GT(s.coordination_number, 3.8);
  // Residual force bound: the overlap left is below the relaxation tolerance
  // (1e-6 r_min), so the force is below k_n * 1e-6 r_min with k_n <= E t.
  EXPECT_LE(s.max_overlap, P.overlap_tolerance * P.radii.r_min);
  EXPECT_LE(s.max_overlap_force, E * t * P.overlap_tolerance * P.radii.r_min);
}

TEST(Packing, RectangleIsotropicAndReproducible)
{
  PackingParameters P;
  P.shape.kind   = SpecimenShape::Kind::rectangle;
  P.shape.width  = 0.02;
  P.shape.height = 0.01;
  P.seed         = 7;
  const Built a = build(P), b = build(P);
  ASSERT_EQ(a.packing.size(), b.packing.size());
  for (std::size_t i = 0; i < a.packing.size(); ++i)
    {
      ASSERT_EQ(a.packing.radii[i], b.packing.radii[i]);
      ASSERT_EQ(a.packing.centres[i], b.packing.centres[i]);
    }
  P.seed = 8;
  const Built c = build(P);
  EXPECT_NE(a.packing.size() == c.packing.size() && a.packing.radii == c.packing.radii, true);
  check_geometry(a.packing, P.radii);
  const auto s = packing_statistics(a.packing, 1e-3 * P.radii.r_min, 95e9, 0.025);
  std::cout << "rectangle.particles = " << s.particles << "\nrectangle.area_fraction = " << s.area_fraction
            << "\nrectangle.fabric_anisotropy = " << s.fabric_anisotropy << "\n";
  EXPECT_GE(s.area_fraction, 0.80);
  EXPECT_LT(s.fabric_anisotropy, 0.05);
}

TEST(Packing, FabricOfKnownArrangements)
{
  // A square lattice: normals along x and y only, isotropic second-order fabric.
  Packing p;
  p.shape.kind = SpecimenShape::Kind::rectangle;
  p.shape.width = p.shape.height = 1;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      p.centres.emplace_back(-0.45 + 0.1 * i, -0.45 + 0.1 * j), p.radii.push_back(0.05);
  auto s = packing_statistics(p, 1e-9, 1e9, 1);
  EXPECT_EQ(s.contacts, 180u);
  EXPECT_NEAR(s.fabric_anisotropy, 0.0, 1e-12);
  // A chain along x: fully anisotropic, a = 2.
  Packing q;
  q.shape = p.shape;
  for (int i = 0; i < 5; ++i)
    q.centres.emplace_back(-0.2 + 0.1 * i, 0), q.radii.push_back(0.05);
  s = packing_statistics(q, 1e-9, 1e9, 1);
  EXPECT_NEAR(s.fabric_anisotropy, 2.0, 1e-12);
  EXPECT_NEAR(s.fabric_major_angle_deg, 0.0, 1e-9);
  // A pair overlapping by 1 um: F = k_n u with k_n = 2 rbar t E / (R1 + R2).
  Packing o;
  o.shape = p.shape;
  o.centres = {{0, 0}, {0.003 - 1e-6, 0}};
  o.radii   = {0.001, 0.002};
  s         = packing_statistics(o, 0, 10e9, 0.01);
  EXPECT_NEAR(s.max_overlap, 1e-6, 1e-15);
  EXPECT_NEAR(s.max_overlap_force, 2 * 0.001 * 0.01 * 10e9 / 0.003 * 1e-6, 1e-6);
}

// A flattened Brazilian disc (loading angle 2 alpha = 20 deg) packed to its
// own outline: dense and inside, and each flat a row of particles that all
// touch the flat plane, so a face laid on it bears on the whole flat at once.
TEST(Packing, FlattenedDiscFlatsAreRows)
{
  PackingParameters P;
  P.shape = SpecimenShape::flattened(0.010, 20);
  P.radii.r_min = 0.1e-3;
  P.radii.r_max = 0.166e-3;
  P.radii.mean  = 0.133e-3;
  P.radii.std   = 0.025e-3;
  P.seed        = 3;
  const double alpha = 10 * M_PI / 180;
  EXPECT_NEAR(P.shape.flat_x, 0.010 * std::cos(alpha), 1e-15);
  // The outline's area against a Monte Carlo count on a 2000 x 2000 grid.
  {
    const int n = 2000;
    long inside = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        inside += P.shape.holds({-0.010 + 0.020 * (i + 0.5) / n, -0.010 + 0.020 * (j + 0.5) / n}, 0);
    EXPECT_NEAR(P.shape.area(), 4e-4 * double(inside) / (double(n) * n), 1.5e-4 * P.shape.area());
  }
  const Built b = build(P), again = build(P);
  ASSERT_EQ(b.packing.size(), again.packing.size());
  EXPECT_EQ(b.packing.centres, again.packing.centres);
  check_geometry(b.packing, P.radii);
  const auto s = packing_statistics(b.packing, 1e-3 * P.radii.r_min, 95e9, 0.015);
  EXPECT_GE(s.area_fraction, 0.80);
  EXPECT_LE(s.max_overlap, P.overlap_tolerance * P.radii.r_min);
  const double half_width = 0.010 * std::sin(alpha); // 1.74 mm
  for (const double side : {-1.0, 1.0})
    {
      std::vector<double> touching_y;
      for (std::size_t i = 0; i < b.packing.size(); ++i)
        if (std::abs(side * b.packing.centres[i].x() + b.packing.radii[i] - P.shape.flat_x) < 1e-9 * P.radii.r_min)
          touching_y.push_back(b.packing.centres[i].y());
      std::sort(touching_y.begin(), touching_y.end());
      ASSERT_FALSE(touching_y.empty());
      std::cout << "flat " << side << ": " << touching_y.size() << " particles touch, y from "
                << touching_y.front() * 1e3 << " to " << touching_y.back() * 1e3 << " mm\n";
      // The arc row stops where its next disc would cross the flat, so the
      // first flat disc lies within one diameter of the spot where a disc
      // touches both arc and flat (y_c, just inside the corner); and the row
      // leaves no gap wider than one diameter.
      const double rho = P.radii.r_max;
      const double y_c = std::sqrt(std::pow(0.010 - rho, 2) - std::pow(P.shape.flat_x - rho, 2));
      EXPECT_LT(touching_y.front(), -y_c + 2 * P.radii.r_max);
      EXPECT_GT(touching_y.back(), y_c - 2 * P.radii.r_max);
      for (std::size_t k = 1; k < touching_y.size(); ++k)
        EXPECT_LE(touching_y[k] - touching_y[k - 1], 2 * P.radii.r_max * (1 + 1e-9));
      // Contiguous: about the flat's width over the mean diameter.
      EXPECT_GT(double(touching_y.size()), 2 * half_width / (2 * P.radii.r_max));
    }
}

namespace
{
  /// Mean |psi6| = |<exp(6 i theta)>| over the contacts of each particle whose
  /// centre lies within `radius` of `at`: 1 for a hexagonal patch, about 0.4
  /// for a random one.
  double bond_order_near(const Packing &p, const std::vector<std::pair<std::uint32_t, std::uint32_t>> &contacts,
                         const Eigen::Vector2d &at, double radius)
  {
    std::vector<std::complex<double>> sum(p.size());
    std::vector<int> count(p.size(), 0);
    for (const auto &[i, j] : contacts)
      {
        const Eigen::Vector2d d = p.centres[j] - p.centres[i];
        const std::complex<double> e = std::exp(std::complex<double>(0, 6 * std::atan2(d.y(), d.x())));
        sum[i] += e, sum[j] += e; // exp(6 i (theta + pi)) = exp(6 i theta)
        ++count[i], ++count[j];
      }
    double total = 0;
    int n = 0;
    for (std::size_t k = 0; k < p.size(); ++k)
      if ((p.centres[k] - at).norm() < radius && count[k] > 0)
        total += std::abs(sum[k]) / count[k], ++n;
    return total / n;
  }
} // namespace

TEST(Packing, FrontOriginMovesTheOrderedStart)
{
  // Near-equal discs (the main job's radius law) on a 24 mm disc: around the
  // front's start the discs are more ordered than elsewhere; moving the start
  // moves that patch, and leaves the packing as dense and isotropic.
  PackingParameters P;
  P.shape.radius = 0.012;
  P.radii.mean = 0.08e-3;
  P.radii.std = 0.008e-3;
  const Eigen::Vector2d off(0.006, 0.006);
  const Packing centred = build_packing(P);
  P.front_origin = off;
  const Packing moved = build_packing(P);
  check_geometry(moved, P.radii);
  const double gap = 1e-3 * P.radii.r_min, box = 2e-3;
  const auto cc = find_contacts(centred, gap), cm = find_contacts(moved, gap);
  const double centre_of_centred = bond_order_near(centred, cc, {0, 0}, box);
  const double off_of_centred = bond_order_near(centred, cc, off, box);
  const double centre_of_moved = bond_order_near(moved, cm, {0, 0}, box);
  const double off_of_moved = bond_order_near(moved, cm, off, box);
  std::cout << "psi6 near (0,0) / (6,6) mm: front from the centre " << centre_of_centred << " / " << off_of_centred
            << ", front from (6,6) mm " << centre_of_moved << " / " << off_of_moved << "\n";
  // The ordered patch is where the front started (the noise of a mean over
  // ~400 discs is about 0.01).
  EXPECT_GT(centre_of_centred, off_of_centred + 0.04);
  EXPECT_GT(off_of_moved, centre_of_moved + 0.04);
  const auto s = packing_statistics(moved, gap, 95e9, 0.025), s0 = packing_statistics(centred, gap, 95e9, 0.025);
  EXPECT_NEAR(s.area_fraction, s0.area_fraction, 0.005);
  EXPECT_LT(s.fabric_anisotropy, 0.05);
}
