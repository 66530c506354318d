#pragma once

// The theory of the bonded square lattice of equal disks that particle bars
// are made of (doc/model.md 3.2): the linearised pair law, the long-wave
// speeds, the dispersion relation of the axial branch, and the largest
// frequency of the lattice, which bounds the stable step of any strip cut
// from it.

#include <array>

namespace kolsky::dem
{
  /// Stiffnesses of one lattice pair, from the contact law of doc/model.md 2.3
  /// for two disks of radius r and thickness t: the bond part (k_n = A E/L =
  /// E t, k_s = k_n / ratio, k_rot = E I_b / L = E t r^2 / 3) acts in tension
  /// and compression; the contact part adds its normal stiffness in
  /// compression only, and no shear force without friction.
  struct LatticePair
  {
    double kn_bond = 0;    ///< N/m
    double ks_bond = 0;    ///< N/m
    double krot_bond = 0;  ///< N m/rad
    double kn_contact = 0; ///< N/m, compression only
  };

  /// The pair of PFC's rule for equal disks of radius r and thickness t.
  LatticePair lattice_pair(double contact_modulus, double bond_modulus, double bond_stiffness_ratio, double radius,
                           double thickness);

  /// A square lattice of disks of radius r (spacing a = 2r), mass m and
  /// moment of inertia I = m r^2 / 2, joined to their four neighbours by
  /// LatticePair.
  struct SquareLattice
  {
    LatticePair pair;
    double radius = 0;
    double mass = 0;
    double inertia() const { return 0.5 * mass * radius * radius; }

    /// Long-wave speed of the axial wave, 2r sqrt(k/m), m/s: with every
    /// contact closed (compression, k = kn_bond + kn_contact) or open
    /// (tension, k = kn_bond). Without Poisson coupling (a square lattice with
    /// nearest neighbours only has nu = 0) a wave uniform across a strip stays
    /// uniform, so these are the strip's bar speeds too.
    double axial_wave_speed(bool compression) const;
    /// Effective Young's modulus of the strip, k / t, Pa.
    double youngs_modulus(bool compression, double thickness) const;
    /// Angular frequency of the axial branch at wavenumber kappa (1/m):
    /// omega = 2 sqrt(k/m) |sin(kappa r)|, the chain's discrete dispersion.
    double axial_frequency(double kappa, bool compression) const;
    /// Largest angular frequency of the lattice with every contact closed,
    /// from the eigenvalues of the 3x3 dynamical matrix (u_x, u_y, theta)
    /// over the Brillouin zone, rad/s. A finite strip cut from the lattice has
    /// fewer springs and no higher frequency (its stiffness is the lattice's
    /// restricted, minus positive semidefinite terms).
    double largest_frequency() const;
    /// The three squared frequencies at wave vector (kx, ky), ascending.
    std::array<double, 3> squared_frequencies(double kx, double ky) const;
  };
} // namespace kolsky::dem
