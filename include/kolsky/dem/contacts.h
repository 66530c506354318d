#pragma once

// The particle-particle contact set: its state (structure-of-arrays with the
// history every contact keeps) and the force kernel over it, which calls the
// laws of contact_law.h. doc/model.md 2.3.

#include <kolsky/dem/contact_law.h>
#include <kolsky/dem/particles.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace kolsky::dem
{
  /// Contact state bits.
  enum ContactState : std::uint8_t
  {
    contact_bonded      = 1, ///< the parallel bond is intact
    contact_was_bonded  = 2, ///< a bond existed and broke
    contact_broke_now   = 4, ///< broke in the current compute_forces (cleared after logging)
    contact_broke_shear = 8, ///< with contact_broke_now: shear mode (else tension)
  };

  /// Particle-particle contacts (and candidate pairs within the skin) as
  /// structure-of-arrays, sorted by (i, j) with i < j. History (shear forces,
  /// bond state and forces, strengths) survives every rebuild of the list.
  struct Contacts
  {
    std::vector<std::uint32_t> i, j;
    std::vector<std::uint8_t> state;   ///< ContactState bits
    std::vector<std::uint8_t> klass;   ///< 0 = IG, 1 + m = TG of mineral m
    std::vector<double> fs_linear;     ///< shear force of the linear part [N]
    std::vector<double> fs_bond;       ///< shear force of the bond [N]
    std::vector<double> m_bond;        ///< bending moment of the bond [N m]
    std::vector<float> gap_bond;       ///< gap when bonded (reference of the bond's normal force) [m]
    std::vector<float> tensile;        ///< drawn sigma_t [Pa]
    std::vector<float> cohesion;       ///< drawn c [Pa]
    // Output of the force kernel, gathered per particle afterwards.
    std::vector<double> fx, fy;        ///< force on i (j gets minus) [N]
    std::vector<double> mi, mj;        ///< moment on i and on j [N m]

    std::size_t size() const { return i.size(); }
    void resize(std::size_t n);
    std::size_t bytes() const;
    /// Copies contact `from` of `other` into slot `to`.
    void copy_from(const Contacts &other, std::size_t from, std::size_t to);
    /// Makes slot `to` a fresh unbonded contact of i and j in class `klass`.
    void make_fresh(std::size_t to, std::uint32_t pi, std::uint32_t pj, std::uint8_t contact_class);
  };

  /// Class index of the contact of particles a and b: 0 = IG (different
  /// grains), 1 + mineral = TG (one grain).
  inline std::uint8_t contact_class_of(const Particles &p, std::uint32_t a, std::uint32_t b)
  {
    return p.grain[a] == p.grain[b] ? std::uint8_t(1 + p.mineral[a]) : 0;
  }

  /// A contact class's parameters in the form the kernel reads.
  struct ClassCoefficients
  {
    double e_lin, inv_ratio_lin, mu, e_bond, inv_ratio_bond, tan_phi;
  };
  /// One entry a class, in class order (0 = IG, 1 + m = TG of mineral m).
  std::vector<ClassCoefficients> class_coefficients(const ContactParameters &parameters);

  /// Stiffness and strength of the bond of contact c.
  BondProperties bond_properties(const Contacts &contacts, const Particles &p, const ClassCoefficients &k,
                                 std::size_t c, double thickness, double beta);

  /// What the force kernel needs besides the contacts and particles.
  struct ContactKernelSettings
  {
    double dt;          ///< step the shear and moment increments are taken over [s]
    double thickness;   ///< t [m]
    double beta;        ///< moment weight of the bond stress
    double zeta2;       ///< 2 x critical damping ratio of the dashpots; 0 = none
    double hold_bonded; ///< 1: the linear part of an intact bond does not slide
  };

  /// Sums over a block of contacts, in contact order.
  struct ContactBlockSums
  {
    double slip = 0, viscous = 0, breaks = 0;
  };

  /// Contact forces of contacts [lo, hi): writes fx, fy, mi, mj and the
  /// shear and bond history of each, marks the bonds that break
  /// (contact_broke_now), and returns the block's slip and damping work and
  /// its number of breaks.
  ContactBlockSums contact_forces(Contacts &contacts, const Particles &p, const ClassCoefficients *coefficients,
                                  const ContactKernelSettings &settings, std::size_t lo, std::size_t hi);

  /// Strain energy of contacts [lo, hi) [J]: the linear springs of those
  /// touching and the intact bonds.
  struct ContactStrainEnergy
  {
    double linear = 0, bond = 0;
  };
  ContactStrainEnergy contact_strain_energy(const Contacts &contacts, const Particles &p,
                                            const ClassCoefficients *coefficients, double thickness,
                                            double beta, std::size_t lo, std::size_t hi);
} // namespace kolsky::dem
