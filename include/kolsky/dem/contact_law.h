#pragma once

// Stateless contact kernels (SPEC 2.3) and the parameter sets they read.
// Every kernel is a small inline function on plain numbers so that it can be
// unit-tested alone and inlined into the contact loop.
//
// Sign conventions, used throughout the DEM module:
// - a contact joins particle i and particle j (or wall i and particle j); the
//   unit normal n points from i to j, the tangent is s = (-n_y, n_x);
// - the gap g = |x_j - x_i| - R_i - R_j is negative when the disks overlap;
// - normal forces and stresses are positive in tension, negative in
//   compression (SPEC: "compression negative");
// - the relative displacement u of j with respect to i is resisted:
//   F = k u, the force on j is -(F_n n + F_s s), the force on i the opposite;
// - the bond moment M = k_rot (theta_j - theta_i) acts as -M on j and +M on i.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace kolsky::dem
{
  /// One contact class: the linear (contact) part and the parallel-bond part.
  /// Moduli in Pa, strengths in Pa, angles in degrees.
  struct ContactClassParameters
  {
    std::string name = "default";
    double linear_modulus = 1e9;       ///< E_c of k_n = A E_c / L
    double linear_stiffness_ratio = 1.0; ///< k_n / k_s
    double friction = 0.5;             ///< Coulomb coefficient mu
    double bond_modulus = 1e9;         ///< E_pb of the bond part
    double bond_stiffness_ratio = 1.0; ///< kbar_n / kbar_s
    double friction_angle = 30.0;      ///< phi of the shear envelope [deg]
    double cohesion_mean = 1e7;        ///< c
    double cohesion_std = 0.0;
    double tensile_mean = 1e7;         ///< sigma_t
    double tensile_std = 0.0;
  };

  /// Intergranular (IG) set and one transgranular (TG) set per mineral; the
  /// particle's `mineral` id indexes `transgranular`.
  struct ContactParameters
  {
    ContactClassParameters intergranular;
    std::vector<ContactClassParameters> transgranular{ContactClassParameters{}};
    /// Weight of the bending moment in the bond's normal stress (SPEC 2.3).
    double beta = 1.0;
    /// Whether the linear part of a bonded contact slides at mu |F_n| under
    /// its intact bond, as in PFC's linear parallel bond. The paper (eq. 9)
    /// and SPEC 2.3 make mu the residual friction of the unbonded contact:
    /// a bonded contact is elastic in shear until its bond breaks. The slip
    /// under the bond softens the granite's shear stiffness: with 30 GPa
    /// grain boundaries its Poisson's ratio in uniaxial compression goes
    /// from 0.22 to 0.42 and its modulus from 61 to 42 GPa.
    bool bonded_contacts_slide = false;

    /// Table 3 of the paper: quartz, alkali feldspar, biotite, others (mineral
    /// ids 0..3). The IG strengths have no spread in the table.
    static ContactParameters granite_table3();
    /// Class index used in the contact arrays: 0 = IG, 1 + m = TG of mineral m.
    std::size_t classes() const { return 1 + transgranular.size(); }
    const ContactClassParameters &of_class(std::size_t c) const
    {
      return c == 0 ? intergranular : transgranular.at(c - 1);
    }
  };

  /// PFC stiffness rule for a disk pair of thickness t: k_n = A E / L with
  /// A = 2 min(R1, R2) t and L = R1 + R2; a particle-wall contact passes
  /// r2 = 0 and gets L = R, A = 2 R t.
  inline double pfc_normal_stiffness(double modulus, double r1, double r2, double thickness)
  {
    const double rmin = r2 > 0.0 ? std::min(r1, r2) : r1;
    return 2.0 * rmin * thickness * modulus / (r1 + r2);
  }

  /// Geometry of a parallel bond between disks (or disk and wall, r2 = 0).
  struct BondGeometry
  {
    double radius;  ///< rbar = min(R1, R2)
    double area;    ///< A = 2 rbar t
    double inertia; ///< I_b = t (2 rbar)^3 / 12
  };
  inline BondGeometry bond_geometry(double r1, double r2, double thickness)
  {
    const double rb = r2 > 0.0 ? std::min(r1, r2) : r1;
    return {rb, 2.0 * rb * thickness, thickness * 8.0 * rb * rb * rb / 12.0};
  }

  /// Linear unbonded contact: normal force from the overlap (no tension),
  /// incremental shear limited by Coulomb friction. `fs` is the contact's
  /// shear force, updated in place; `dus` the shear displacement increment.
  /// Returns the normal force (<= 0) and adds the work dissipated by sliding
  /// (average force times slip increment, PFC's definition) to `slip_work`.
  /// A contact that opens drops its shear spring; the energy it held (at most
  /// that of a spring at mu |F_n| of the last touching step) counts as slip.
  inline double linear_contact(double kn, double ks, double mu, double gap, double dus, double &fs,
                               double &slip_work)
  {
    if (gap >= 0.0)
      {
        if (fs != 0.0 && ks > 0.0)
          slip_work += 0.5 * fs * fs / ks;
        fs = 0.0;
        return 0.0;
      }
    const double fn    = kn * gap;
    const double trial = fs + ks * dus;
    const double limit = -mu * fn;
    if (std::fabs(trial) > limit)
      {
        const double fnew = trial > 0.0 ? limit : -limit;
        if (ks > 0.0)
          slip_work += 0.5 * (fs + fnew) * (trial - fnew) / ks;
        fs = fnew;
      }
    else
      fs = trial;
    return fn;
  }

  enum class BondOutcome : std::uint8_t
  {
    intact  = 0,
    tension = 1,
    shear   = 2,
  };

  /// Stiffness and strength of one bond, ready for the kernel.
  struct BondProperties
  {
    double kn;        ///< normal stiffness [N/m]
    double ks;        ///< shear stiffness [N/m]
    double krot;      ///< bending stiffness kbar_n I_b = E I_b / L [N m/rad]
    BondGeometry geometry;
    double tensile;   ///< sigma_t [Pa]
    double cohesion;  ///< c [Pa]
    double tan_phi;   ///< tan(friction angle)
    double beta;      ///< moment weight in the normal stress
  };

  /// Peak normal stress of the bond section: sigma = F_n/A + beta |M| rbar / I_b.
  inline double bond_normal_stress(const BondProperties &b, double fn, double m)
  {
    return fn / b.geometry.area + b.beta * std::fabs(m) * b.geometry.radius / b.geometry.inertia;
  }
  /// Shear strength tau_max = c - sigma_n tan(phi) in compression, c in tension.
  inline double bond_shear_strength(const BondProperties &b, double sigma_n)
  {
    return sigma_n <= 0.0 ? b.cohesion - sigma_n * b.tan_phi : b.cohesion;
  }

  /// Linear parallel bond. The normal force is elastic on the bond's own
  /// reference gap (un = g - g_bond), the shear force and the moment are
  /// incremental (dus, dtheta over the step). On failure the bond forces are
  /// set to zero and the outcome says the mode; tension is checked first.
  inline BondOutcome parallel_bond(const BondProperties &b, double un, double dus, double dtheta,
                                   double &fn, double &fs, double &m)
  {
    fn = b.kn * un;
    fs += b.ks * dus;
    m += b.krot * dtheta;
    const double sigma = bond_normal_stress(b, fn, m);
    BondOutcome out    = BondOutcome::intact;
    if (sigma >= b.tensile)
      out = BondOutcome::tension;
    else if (std::fabs(fs) / b.geometry.area >= bond_shear_strength(b, fn / b.geometry.area))
      out = BondOutcome::shear;
    return out;
  }

  /// Strain energy held by a bond.
  inline double bond_energy(const BondProperties &b, double fn, double fs, double m)
  {
    double e = 0.5 * fn * fn / b.kn;
    if (b.ks > 0.0)
      e += 0.5 * fs * fs / b.ks;
    if (b.krot > 0.0)
      e += 0.5 * m * m / b.krot;
    return e;
  }

  /// Gaussian draws that give the same numbers on every platform: the 64-bit
  /// Mersenne twister (fully specified by the standard) and Box-Muller written
  /// out, instead of std::normal_distribution whose algorithm is up to the
  /// library.
  inline double uniform_open01(std::mt19937_64 &rng)
  {
    // 53 random bits, shifted by half a unit so that 0 never comes out.
    return (double(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  inline double standard_normal(std::mt19937_64 &rng)
  {
    const double u1 = uniform_open01(rng);
    const double u2 = uniform_open01(rng);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  /// mean + std z, redrawn while not positive (a strength must be > 0).
  inline double positive_gaussian(std::mt19937_64 &rng, double mean, double std_dev)
  {
    if (std_dev <= 0.0)
      return mean;
    for (int k = 0; k < 64; ++k)
      {
        const double v = mean + std_dev * standard_normal(rng);
        if (v > 0.0)
          return v;
      }
    return mean;
  }
} // namespace kolsky::dem
