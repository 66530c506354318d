#pragma once

// Stateless contact kernels (doc/model.md 2.3) and the parameter sets they read.
// Every kernel is a small inline function on plain numbers so that it can be
// unit-tested alone and inlined into the contact loop.
//
// Sign conventions, used throughout the DEM module:
// - a contact joins particle i and particle j (or wall i and particle j); the
//   unit normal n points from i to j, the tangent is s = (-n_y, n_x);
// - the gap g = |x_j - x_i| - R_i - R_j is negative when the disks overlap;
// - normal forces and stresses are positive in tension, negative in
//   compression (doc/model.md: "compression negative");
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
    /// Weight of the bending moment in the bond's normal stress (doc/model.md 2.3).
    double beta = 1.0;
    /// Whether the linear part of a bonded contact slides at mu |F_n| under
    /// its intact bond, as in PFC's linear parallel bond. The paper (eq. 9)
    /// and doc/model.md 2.3 make mu the residual friction of the unbonded contact:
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

  // ---- lane primitives ---------------------------------------------------
  // The kernels below are templates on the value type T: double in the
  // contact loop (which `#pragma omp simd` turns into SIMD lanes) and in
  // the scalar laws, or a lane type such as Lanes<N> (lanes.h) with the same
  // primitives (select, either, min_of, max_of, abs_of, sqrt_of). A kernel selects
  // instead of branching, so that one form serves both with the same bits.
  /// `c ? a : b` (a mask select on lanes).
  inline double select(bool c, double a, double b) { return c ? a : b; }
  // min and max by value: std::min / std::max by reference make the
  // vectoriser see loads from temporaries under a condition and give up.
  inline double min_of(double a, double b) { return b < a ? b : a; }
  inline double max_of(double a, double b) { return a < b ? b : a; }
  inline double abs_of(double a) { return std::fabs(a); }
  inline double sqrt_of(double a) { return std::sqrt(a); }
  /// `a || b` (a mask or on lanes).
  inline bool either(bool a, bool b) { return a || b; }

  /// PFC stiffness rule for a disk pair of thickness t: k_n = A E / L with
  /// A = 2 min(R1, R2) t and L = R1 + R2; a particle-wall contact passes
  /// r2 = 0 and gets L = R, A = 2 R t.
  inline double pfc_normal_stiffness(double modulus, double r1, double r2, double thickness)
  {
    const double rmin = r2 > 0.0 ? std::min(r1, r2) : r1;
    return 2.0 * rmin * thickness * modulus / (r1 + r2);
  }
  /// A / L of the same rule from the reciprocal 1/L, for the contact loop,
  /// which has 1/L at hand and multiplies instead of dividing (k_n = E A/L;
  /// the last bit may differ from pfc_normal_stiffness).
  template <class T>
  inline T pfc_area_over_length(T rmin, T thickness, T inv_length)
  {
    return 2.0 * rmin * thickness * inv_length;
  }
  /// Normal stiffness of `contacts` particle-wall contacts side by side:
  /// with L = R and A = 2 R t the rule gives k_n = 2 t E whatever the radius.
  inline double pfc_wall_stiffness(double modulus, double thickness, double contacts = 1.0)
  {
    return contacts * 2 * thickness * modulus;
  }

  /// Geometry of a parallel bond between disks (or disk and wall, r2 = 0).
  struct BondGeometry
  {
    double radius;    ///< rbar = min(R1, R2)
    double area;      ///< A = 2 rbar t
    double inertia;   ///< I_b = t (2 rbar)^3 / 12
    double thickness; ///< t
  };
  inline BondGeometry bond_geometry(double r1, double r2, double thickness)
  {
    const double rb = r2 > 0.0 ? std::min(r1, r2) : r1;
    return {rb, 2.0 * rb * thickness, thickness * 8.0 * rb * rb * rb / 12.0, thickness};
  }

  // ---- the linear contact -------------------------------------------------

  /// What linear_contact_law gives for one contact.
  template <class T>
  struct LinearContactForces
  {
    T fn;             ///< normal force, <= 0 (zero when the contact is open)
    T fs;             ///< new shear force (zero when the contact is open)
    T slipping;       ///< 1 when the contact slides this step with ks > 0, else 0
    T opened;         ///< 1 when the contact is open and had a shear force, else 0
    T slip_numerator; ///< slip work times ks of a sliding step: (fs + fs_new)(trial - fs_new)/2
  };

  /// Linear unbonded contact, branch-free: normal force from the overlap (no
  /// tension), incremental shear limited by Coulomb friction at mu |F_n|.
  /// `held` = 1 keeps the shear spring elastic (the linear part under an
  /// intact bond that does not slide), 0 lets it slide. The slip work is
  /// left to the caller (it divides, and is rare): a sliding contact
  /// dissipates slip_numerator / ks, one that opens the energy
  /// fs_old^2 / (2 ks) of its spring.
  template <class T>
  inline LinearContactForces<T> linear_contact_law(T kn, T ks, T mu, T gap, T dus, T fs_old, T held)
  {
    const T on     = select(gap < 0.0, T(1.0), T(0.0));
    const T fn     = kn * gap;
    const T trial  = fs_old + ks * dus;
    const T limit  = -mu * fn; // >= 0 while touching
    const T fs_new = held * trial + (1.0 - held) * max_of(-limit, min_of(limit, trial));
    const T slides = (1.0 - held) * select(abs_of(trial) > limit, T(1.0), T(0.0));
    const T has_ks = select(ks > 0.0, T(1.0), T(0.0));
    const T had_fs = select(fs_old != 0.0, T(1.0), T(0.0));
    // Selections by products with 1 or 0 are exact for finite values (up to
    // the sign of a zero, which no sum keeps).
    return {on * fn, on * fs_new, on * slides * has_ks, (1.0 - on) * had_fs,
            0.5 * (fs_old + fs_new) * (trial - fs_new)};
  }

  /// The scalar form for the walls: returns the normal force (<= 0), updates
  /// the shear force `fs` in place from the shear displacement increment
  /// `dus`, and adds the work dissipated by sliding (average force times
  /// slip increment, PFC's definition) to `slip_work`. A contact that opens
  /// drops its shear spring; the energy it held (at most that of a spring at
  /// mu |F_n| of the last touching step) counts as slip.
  inline double linear_contact(double kn, double ks, double mu, double gap, double dus, double &fs,
                               double &slip_work)
  {
    const LinearContactForces<double> r = linear_contact_law(kn, ks, mu, gap, dus, fs, 0.0);
    if (r.slipping != 0.0)
      slip_work += r.slip_numerator / ks;
    else if (r.opened != 0.0 && ks > 0.0)
      slip_work += 0.5 * fs * fs / ks;
    fs = r.fs;
    return r.fn;
  }

  // ---- the parallel bond --------------------------------------------------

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

  /// Peak normal stress of the bond section, sigma = F_n/A + beta |M| rbar / I_b,
  /// from sigma_n = F_n / A and 1 / rbar: rbar / I_b = 3 / (2 t rbar^2).
  template <class T>
  inline T bond_peak_stress(T sigma_n, T m, T beta, T inv_radius, T thickness)
  {
    return sigma_n + beta * abs_of(m) * 1.5 * inv_radius * inv_radius / thickness;
  }
  /// Shear strength tau_max = c - sigma_n tan(phi) in compression, c in tension.
  template <class T>
  inline T bond_shear_strength(T sigma_n, T cohesion, T tan_phi)
  {
    return select(sigma_n <= 0.0, cohesion - sigma_n * tan_phi, cohesion);
  }

  /// What parallel_bond_law gives for one contact.
  template <class T>
  struct BondForces
  {
    T fn, fs, m; ///< the bond's forces and moment this step (those that broke it, on failure)
    T keep;      ///< 1 when the bond is bonded and holds, else 0
    T outcome;   ///< 0 intact (or unbonded), 1 broken in tension, 2 in shear (BondOutcome)
  };

  /// Linear parallel bond, branch-free. The normal force is elastic on the
  /// bond's own reference gap (`un` = g - g_bond), the shear force and the
  /// moment are incremental: fs_old + ks dus and m_old + krot dom dt (dom
  /// the relative angular velocity, or the rotation increment with dt = 1).
  /// Tension is checked first: sigma (bond_peak_stress) >= sigma_t, then
  /// shear: |F_s| / A >= tau_max(F_n / A). `bonded` is 1 for a bond, 0 for a
  /// contact without one, whose outputs say intact and keep 0.
  template <class T>
  inline BondForces<T> parallel_bond_law(T kn, T ks, T krot, T un, T dus, T dom, T dt, T fs_old, T m_old,
                                  T inv_radius, T thickness, T beta, T tensile, T cohesion,
                                  T tan_phi, T bonded)
  {
    const T inv_area = 0.5 * inv_radius / thickness;
    const T fn       = kn * un;
    const T fs       = fs_old + ks * dus;
    const T m        = m_old + krot * dom * dt;
    const T sigma_n  = fn * inv_area;
    const auto tension = bond_peak_stress(sigma_n, m, beta, inv_radius, thickness) >= tensile;
    const auto shear   = abs_of(fs) * inv_area >= bond_shear_strength(sigma_n, cohesion, tan_phi);
    const T keep       = bonded * select(either(tension, shear), T(0.0), T(1.0));
    const T outcome    = bonded * select(tension, T(1.0), select(shear, T(2.0), T(0.0)));
    return {fn, fs, m, keep, outcome};
  }

  /// The scalar form: updates fn, fs and m of a bond from the normal
  /// displacement `un` on its reference gap and the increments `dus`,
  /// `dtheta`, and says whether it holds or how it broke.
  inline BondOutcome parallel_bond(const BondProperties &b, double un, double dus, double dtheta,
                                   double &fn, double &fs, double &m)
  {
    const BondForces<double> r =
      parallel_bond_law(b.kn, b.ks, b.krot, un, dus, dtheta, 1.0, fs, m, 1.0 / b.geometry.radius,
                        b.geometry.thickness, b.beta, b.tensile, b.cohesion, b.tan_phi, 1.0);
    fn = r.fn;
    fs = r.fs;
    m  = r.m;
    return BondOutcome(std::uint8_t(r.outcome));
  }

  // ---- viscous damping ------------------------------------------------------

  /// Dashpots in parallel with the springs at `zeta2` = 2 x the critical
  /// damping ratio: c = zeta2 sqrt(m_eff k) per direction. Adds their forces
  /// to fn and fs and returns the energy they dissipate over dt.
  template <class T>
  inline T viscous_dashpots(T zeta2, T meff, T kn, T ks, T vn, T vs, T dt, T &fn, T &fs)
  {
    const T cn = zeta2 * sqrt_of(meff * kn), cs = zeta2 * sqrt_of(meff * ks);
    fn += cn * vn;
    fs += cs * vs;
    return (cn * vn * vn + cs * vs * vs) * dt;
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
