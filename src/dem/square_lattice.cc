#include <kolsky/dem/contact_law.h>
#include <kolsky/dem/square_lattice.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>

namespace kolsky::dem
{
  LatticePair lattice_pair(double contact_modulus, double bond_modulus, double bond_stiffness_ratio, double radius,
                           double thickness)
  {
    LatticePair p;
    const BondGeometry g = bond_geometry(radius, radius, thickness);
    p.kn_bond = pfc_normal_stiffness(bond_modulus, radius, radius, thickness);
    p.ks_bond = p.kn_bond / bond_stiffness_ratio;
    p.krot_bond = bond_modulus / (2.0 * radius) * g.inertia;
    p.kn_contact = pfc_normal_stiffness(contact_modulus, radius, radius, thickness);
    return p;
  }

  double SquareLattice::axial_wave_speed(bool compression) const
  {
    const double k = pair.kn_bond + (compression ? pair.kn_contact : 0.0);
    return 2.0 * radius * std::sqrt(k / mass);
  }

  double SquareLattice::youngs_modulus(bool compression, double thickness) const
  {
    return (pair.kn_bond + (compression ? pair.kn_contact : 0.0)) / thickness;
  }

  double SquareLattice::axial_frequency(double kappa, bool compression) const
  {
    const double k = pair.kn_bond + (compression ? pair.kn_contact : 0.0);
    return 2.0 * std::sqrt(k / mass) * std::abs(std::sin(kappa * radius));
  }

  std::array<double, 3> SquareLattice::squared_frequencies(double kx, double ky) const
  {
    using Matrix3 = Eigen::Matrix3d;
    using Complex3 = Eigen::Matrix3cd;
    const double r = radius, a = 2.0 * r;
    const Eigen::Vector3d stiffness(pair.kn_bond + pair.kn_contact, pair.ks_bond, pair.krot_bond);
    Complex3 D = Complex3::Zero();
    // The pair energy is 1/2 (kn dn^2 + ks ds^2 + kr dtheta^2) with
    // dn = (u_j - u_i).n, ds = (u_j - u_i).s - r (theta_i + theta_j),
    // dtheta = theta_j - theta_i; B_i, B_j map (u_x, u_y, theta) to them.
    const double directions[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto &n : directions)
      {
        const double sx = -n[1], sy = n[0];
        Matrix3 Bi, Bj;
        Bi << -n[0], -n[1], 0, -sx, -sy, -r, 0, 0, -1;
        Bj << n[0], n[1], 0, sx, sy, -r, 0, 0, 1;
        const Matrix3 S = stiffness.asDiagonal();
        const std::complex<double> phase = std::exp(std::complex<double>(0.0, kx * a * n[0] + ky * a * n[1]));
        D += (Bi.transpose() * S * Bi).cast<std::complex<double>>() +
             phase * (Bi.transpose() * S * Bj).cast<std::complex<double>>();
      }
    const Eigen::Vector3d inv_sqrt_mass(1.0 / std::sqrt(mass), 1.0 / std::sqrt(mass), 1.0 / std::sqrt(inertia()));
    const Complex3 Dm = inv_sqrt_mass.asDiagonal() * D * inv_sqrt_mass.asDiagonal();
    const Complex3 H = 0.5 * (Dm + Dm.adjoint()); // Hermitian up to round-off
    Eigen::SelfAdjointEigenSolver<Complex3> solver(H, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d w2 = solver.eigenvalues();
    return {{w2(0), w2(1), w2(2)}};
  }

  double SquareLattice::largest_frequency() const
  {
    // The zone [0, pi/a]^2 suffices by the lattice's symmetry; the grid holds
    // the centre, the edges and the corner, where the extremes of the
    // branches lie, and the points between.
    const int n = 64;
    const double kmax = M_PI / (2.0 * radius);
    double w2 = 0.0;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        w2 = std::max(w2, squared_frequencies(kmax * i / n, kmax * j / n)[2]);
    return std::sqrt(w2);
  }
} // namespace kolsky::dem
