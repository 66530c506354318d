#pragma once

// The DEM engine: bonded rigid disks, walls, contact detection, velocity
// Verlet, crack log, energy account, checkpoints. SPEC 2.1, 2.3, 2.4.
//
// One explicit step is four public calls so that a coupling layer can put
// FEM work between them (SPEC 3.3):
//     model.half_kick(dt);     // v += dt/2 a
//     model.drift(dt);         // x += dt v, time += dt, prescribed walls move
//     ...set_wall_state() of externally driven walls (bar faces)...
//     model.compute_forces();  // contacts, bonds, cracks, wall forces
//     ...read wall_force() of the faces...
//     model.half_kick(dt);
// or model.step(dt) for the four at once (half_kick_and_drift(dt) does the
// first two in one pass). Call compute_forces() once before
// the first step (step() does it when needed).

#include <kolsky/dem/contact_law.h>
#include <kolsky/dem/particles.h>

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace kolsky::io
{
  class ResultsFile;
}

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
  };

  enum class WallDrive : std::uint8_t
  {
    prescribed, ///< moves with the velocity given by set_wall_velocity (a platen)
    external,   ///< position and velocity set from outside every step (a bar face)
  };

  /// A rigid straight segment that translates. Its contacts are linear
  /// unbonded contacts with k_n = A E / L, L = R (A = 2 R t), k_s = k_n / ratio.
  struct WallSpec
  {
    Vec2 a, b;                  ///< end points where the wall is defined
    WallDrive drive = WallDrive::prescribed;
    double modulus = 1e9;       ///< E of the wall contact [Pa]
    double stiffness_ratio = 1.0;
    double friction = 0.0;
    std::string name = "wall";
  };

  /// One bond failure (a micro-crack).
  struct CrackRecord
  {
    double time;        ///< [s]
    double x, y;        ///< contact point [m]
    double angle;       ///< orientation of the crack line (perpendicular to the
                        ///< bond axis) from the loading axis, in [0, 180) [deg]
    bool transgranular; ///< TG (else IG)
    bool shear;         ///< shear mode (else tension)
    double width;       ///< bond width 2 rbar [m]
    double radius;      ///< rbar, the radius of the damage measure [m]
    double energy;      ///< strain energy the bond held when it broke [J]
    std::uint32_t i, j; ///< the particles
  };

  /// The energy account [J]. Input work = initial energy + work of all walls
  /// + work of held dofs; the residual is input - (everything else).
  struct Energies
  {
    double kinetic_translational = 0;
    double kinetic_rotational    = 0;
    double strain_linear         = 0; ///< springs of the linear parts (contacts and walls)
    double strain_bond           = 0; ///< intact bonds
    double slip_work             = 0; ///< friction, particle-particle and particle-wall
    double local_damping_work    = 0;
    double viscous_damping_work  = 0;
    double broken_bond_energy    = 0; ///< strain energy released by broken bonds
    double initial_energy        = 0; ///< kinetic + strain energy when the account started
    double held_dof_work         = 0; ///< work done on particles through prescribed-velocity dofs
    std::vector<double> wall_work;    ///< work done on the particles by each wall
    double input_work() const;
    double residual() const;
  };

  struct ModelOptions
  {
    double thickness = 1.0;        ///< t [m]
    double skin = 0.0;             ///< Verlet skin [m]; 0 takes 0.2 R_max
    double local_damping = 0.0;    ///< PFC local damping alpha (0.7 quasi-static); 0 = off
    double viscous_damping = 0.0;  ///< critical damping ratio of every contact; 0 = off
    double safety = 0.8;           ///< dt_stable = safety x min sqrt(m/sum k), sqrt(I/sum k_rot)
    double loading_axis = 0.0;     ///< direction crack angles are measured from [deg from x]
    unsigned threads = 1;
    /// Loops of fewer blocks (2048 items each) than this run on one thread:
    /// a parallel region costs more than a small loop, and on a loaded
    /// machine much more. Results do not depend on it (fixed blocking).
    unsigned min_parallel_blocks = 6;
  };

  class Model
  {
  public:
    Model(const ModelOptions &options, const ContactParameters &parameters);

    // ---- building ------------------------------------------------------
    /// Adds a disk at rest; mass and inertia from density and thickness.
    std::size_t add_particle(double x, double y, double radius, double density,
                             std::uint8_t mineral = 0, std::int32_t grain = 0);
    /// Holds the dofs in `mask` (Fixity bits) at the given velocities.
    void fix_particle(std::size_t p, std::uint8_t mask, double vx = 0, double vy = 0, double omega = 0);
    Particles &particles() { return p_; }
    const Particles &particles() const { return p_; }
    const Contacts &contacts() const { return c_; }
    const ContactParameters &contact_parameters() const { return params_; }
    /// Replaces the parameter sets (before bonding).
    void set_contact_parameters(const ContactParameters &parameters);
    const ModelOptions &options() const { return opt_; }
    double thickness() const { return opt_.thickness; }

    /// Bonds every pair of particles whose gap is at most `gap_tolerance`
    /// [m] (overlaps included): intergranular (class IG) when their grain ids
    /// differ, transgranular with the parameters of their mineral otherwise.
    /// Each bond's tensile strength and cohesion are drawn from its class's
    /// Gaussian (mean, std), truncated to positive values, with a
    /// std::mt19937_64 seeded by `seed` in (i, j) order, so the result depends
    /// only on the particles and the seed. The bond's normal force is zero at
    /// the gap it is made at. Pairs already bonded are left alone. Call after
    /// the particles (with their mineral and grain ids) are in place. Returns
    /// the number of bonds made.
    std::size_t bond_touching_pairs(double gap_tolerance, const ContactParameters &parameters,
                                    std::uint64_t seed);
    std::size_t bond_touching_pairs(double gap_tolerance, std::uint64_t seed)
    {
      return bond_touching_pairs(gap_tolerance, params_, seed);
    }
    std::size_t bond_count() const;

    // ---- walls ---------------------------------------------------------
    std::size_t add_wall(const WallSpec &spec);
    std::size_t wall_count() const { return walls_.size(); }
    const WallSpec &wall_spec(std::size_t id) const { return walls_.at(id).spec; }
    /// Velocity of a prescribed wall [m/s]; it moves in drift().
    void set_wall_velocity(std::size_t id, Vec2 velocity);
    /// State of an externally driven wall, set after drift() and before
    /// compute_forces(): `offset` is its translation from where it was
    /// defined (WallSpec a, b) [m], `velocity` its velocity [m/s]. The work
    /// done through the wall is integrated from its offset increments.
    void set_wall_state(std::size_t id, Vec2 offset, Vec2 velocity);
    Vec2 wall_offset(std::size_t id) const { return walls_.at(id).offset; }
    Vec2 wall_velocity(std::size_t id) const { return walls_.at(id).velocity; }
    /// Total force the particles exert ON the wall at the last
    /// compute_forces() [N] (a bar face is loaded by this force).
    Vec2 wall_force(std::size_t id) const { return walls_.at(id).force; }
    /// Moment of that force about `point` [N m].
    double wall_moment(std::size_t id, Vec2 point) const;
    /// Work done BY the wall ON the particles since the account started [J]
    /// (trapezoidal in time; positive when the wall pushes the specimen).
    double wall_work(std::size_t id) const { return walls_.at(id).work; }
    /// Number of particles touching the wall.
    std::size_t wall_contact_count(std::size_t id) const;

    // ---- time stepping -------------------------------------------------
    /// safety x min over particles of sqrt(m / sum(k_n + k_s)) and
    /// sqrt(I / sum k_rot), over all present contacts, bonds and walls [s].
    double stable_time_step();
    /// A sentence naming the particle and the contact class (IG, TG mineral,
    /// wall) that limits the step.
    std::string stable_time_step_limiter();
    /// Throws core::InputError when dt exceeds stable_time_step().
    void check_time_step(double dt, const std::string &what = "time step");

    void half_kick(double dt);
    void drift(double dt);
    /// half_kick(dt) then drift(dt) in one pass over the particles, with the
    /// same result bits (the two calls touch the same arrays twice).
    void half_kick_and_drift(double dt);
    void compute_forces();
    void step(double dt);
    double time() const { return time_; }
    std::uint64_t step_count() const { return steps_; }
    void set_threads(unsigned threads);
    unsigned threads() const { return opt_.threads; }
    /// Number of contact-list rebuilds so far.
    std::uint64_t rebuild_count() const { return rebuilds_; }

    // ---- results -------------------------------------------------------
    /// The energy account now (kinetic and strain energies are summed on
    /// call, in a fixed blocking so that the sums do not depend on threads).
    Energies energies() const;
    /// Starts the account anew: the current kinetic + strain energy becomes
    /// the initial energy and all work counters are zeroed.
    void reset_energy_account();
    const std::vector<CrackRecord> &cracks() const { return cracks_; }
    /// Writes the crack log into `group` of run.h5 (one dataset a field,
    /// with units).
    void write_cracks(io::ResultsFile &file, const std::string &group = "/dem/cracks") const;
    /// Sum of the contact forces on particles with bit set (a quick
    /// reaction measurement for held rows).
    Vec2 held_force(std::uint8_t mask) const;

    /// Memory held by the particle, contact, neighbour and wall arrays [bytes].
    std::size_t bytes() const;

    // ---- checkpoints ---------------------------------------------------
    /// Everything the future of the run depends on, in a binary file.
    void save_checkpoint(const std::string &path) const;
    /// Restores a checkpoint written by save_checkpoint (threads are kept
    /// from this model's options). Throws core::InputError on a bad file.
    void load_checkpoint(const std::string &path);

  private:
    struct Wall
    {
      WallSpec spec;
      Vec2 offset, velocity;
      Vec2 force;               // on the wall, at the last compute_forces
      Vec2 offset_at_forces;    // offset at the last compute_forces
      double moment_origin = 0; // sum of x_c x f about the origin
      double work = 0;
      double travel = 0;        // distance moved since the last rebuild
    };
    struct ClassCoefficients
    {
      double e_lin, inv_ratio_lin, mu, e_bond, inv_ratio_bond, tan_phi;
    };

    struct Limit
    {
      double dt = std::numeric_limits<double>::infinity();
      std::size_t particle = 0;
      bool rotational      = false;
      int limiting_class   = -1; // -1: a wall (wall_id), else contact class
      std::size_t wall_id  = 0;
    };
    Limit compute_limit();
    template <class IO, class M>
    static void serialize(IO &io, M &m);
    void contact_stiffness(std::size_t c, double &kt, double &kr_i, double &kr_j) const;
    void update_coefficients();
    bool needs_rebuild() const;
    void rebuild(double search_extra = 0.0);
    void compute_contact_forces();
    template <bool Damped>
    void contact_block(std::size_t b, std::size_t lo, std::size_t hi);
    void compute_wall_forces();
    void gather();
    template <bool Drift>
    void kick_impl(double dt);
    // the rest of a drift once the particles moved: blow-up check, travel, walls, clock
    void finish_drift(double dt, double vmax2);
    void log_breaks();
    BondProperties bond_properties(std::size_t c) const;
    template <class F>
    void for_blocks(std::size_t n, F &&f) const;

    ModelOptions opt_;
    ContactParameters params_;
    std::vector<ClassCoefficients> coef_;
    Particles p_;
    Contacts c_;

    // CSR of contacts per particle: contacts with i == p are the range
    // [first_i_[p], first_i_[p+1]) (the list is sorted by i); those with
    // j == p are listed in by_j_[first_j_[p] .. first_j_[p+1]).
    std::vector<std::uint32_t> first_i_, first_j_, by_j_;

    // particle-wall contacts, sorted by (wall, particle)
    std::vector<std::uint32_t> wc_wall_, wc_particle_;
    std::vector<double> wc_fs_, wc_fx_, wc_fy_, wc_m_;

    std::vector<Wall> walls_;
    std::vector<CrackRecord> cracks_;
    std::mt19937_64 rng_;

    double time_ = 0;
    std::uint64_t steps_ = 0, rebuilds_ = 0;
    double travel_ = 0;          // bound on particle displacement since the last rebuild
    bool list_valid_ = false;
    bool forces_valid_ = false;
    double skin_ = 0;

    // energy counters
    double slip_ = 0, local_damp_ = 0, visc_damp_ = 0, broken_ = 0, initial_ = 0, held_work_ = 0;
    double last_dt_ = 0;
    bool account_started_ = false;
    // held (prescribed-velocity) particles and their force at the last compute_forces
    std::vector<std::uint32_t> held_;
    std::vector<double> held_fx_, held_fy_, held_m_;
    mutable std::vector<double> scratch_; // block partial sums
    std::vector<Vec2> wall_force_old_;    // compute_wall_forces' copy of the last wall forces
  };
} // namespace kolsky::dem
