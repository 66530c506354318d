#pragma once

// The DEM engine: bonded rigid disks, walls, contact detection, velocity
// Verlet, crack log, energy account, checkpoints (doc/model.md 2.1, 2.3,
// 2.4). Model composes the parts, each in its own header: the neighbour
// list (neighbour_list.h), the contact set and its kernel (contacts.h, on
// the laws of contact_law.h), the walls (walls.h), the energy account
// (energy_account.h), the crack log (crack_log.h), the stable step
// (stable_step.h) and the Verlet update (integration.h).
//
// One explicit step is four public calls so that a coupling layer can put
// FEM work between them (doc/model.md 3.3):
//     model.half_kick(dt);     // v += dt/2 a
//     model.drift(dt);         // x += dt v, time += dt, prescribed walls move
//     ...set_wall_state() of externally driven walls (bar faces)...
//     model.compute_forces();  // contacts, bonds, cracks, wall forces
//     ...read wall_force() of the faces...
//     model.half_kick(dt);
// or model.step(dt) for the four at once (half_kick_and_drift(dt) does the
// first two in one pass). Call compute_forces() once before
// the first step (step() does it when needed).

#include <kolsky/core/checkpoint_file.h>
#include <kolsky/dem/blocks.h>
#include <kolsky/dem/contact_law.h>
#include <kolsky/dem/contacts.h>
#include <kolsky/dem/crack_log.h>
#include <kolsky/dem/energy_account.h>
#include <kolsky/dem/neighbour_list.h>
#include <kolsky/dem/particles.h>
#include <kolsky/dem/stable_step.h>
#include <kolsky/dem/walls.h>

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace kolsky::dem
{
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
    const WallSpec &wall_spec(std::size_t id) const { return walls_.spec(id); }
    /// Velocity of a prescribed wall [m/s]; it moves in drift().
    void set_wall_velocity(std::size_t id, Vec2 velocity);
    /// State of an externally driven wall, set after drift() and before
    /// compute_forces(): `offset` is its translation from where it was
    /// defined (WallSpec a, b) [m], `velocity` its velocity [m/s]. The work
    /// done through the wall is integrated from its offset increments.
    void set_wall_state(std::size_t id, Vec2 offset, Vec2 velocity);
    /// Makes an externally driven wall flexible (Walls::set_profile): a bar
    /// face that bends, its stations the face's nodes.
    void set_wall_profile(std::size_t id, std::vector<double> stations, Vec2 direction)
    {
      walls_.set_profile(id, std::move(stations), direction);
    }
    /// Displacements and velocities of a flexible wall at its stations, set
    /// where set_wall_state would be.
    void set_wall_profile_state(std::size_t id, const std::vector<double> &u, const std::vector<double> &v)
    {
      walls_.set_profile_state(id, u, v);
    }
    /// Force of the particles on a flexible wall at each station, along its
    /// direction, at the last compute_forces [N].
    const std::vector<double> &wall_profile_forces(std::size_t id) const { return walls_.profile_forces(id); }
    Vec2 wall_offset(std::size_t id) const { return walls_.offset(id); }
    Vec2 wall_velocity(std::size_t id) const { return walls_.velocity(id); }
    /// Total force the particles exert ON the wall at the last
    /// compute_forces() [N] (a bar face is loaded by this force).
    Vec2 wall_force(std::size_t id) const { return walls_.force(id); }
    /// Moment of that force about `point` [N m].
    double wall_moment(std::size_t id, Vec2 point) const;
    /// Work done BY the wall ON the particles since the account started [J]
    /// (trapezoidal in time; positive when the wall pushes the specimen).
    double wall_work(std::size_t id) const { return walls_.work(id); }
    /// Number of particles touching the wall.
    std::size_t wall_contact_count(std::size_t id) const;

    // ---- forces from outside ------------------------------------------
    /// Adds a force [N] and a moment [N m] on particle p to the resultant of
    /// the last compute_forces(), for the closing half kick: the contact
    /// forces of a coupling (coupling/particle_bar_coupling.h).
    void add_force(std::size_t p, Vec2 force, double moment = 0.0);
    /// Work [J] done on the particles by the forces given through add_force,
    /// as the coupling integrates it; the energy account counts it as input.
    void add_external_work(double work) { account_.external_work += work; }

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
    const std::vector<CrackRecord> &cracks() const { return cracks_.records(); }
    /// Writes the crack log into `group` of run.h5 (one dataset a field,
    /// with units).
    void write_cracks(io::ResultsFile &file, const std::string &group = "/dem/cracks") const;

    /// Memory held by the particle, contact, neighbour and wall arrays [bytes].
    std::size_t bytes() const;

    // ---- checkpoints ---------------------------------------------------
    /// Everything the future of the run depends on, as the bytes of a
    /// checkpoint section (core/checkpoint_file.h).
    std::string checkpoint_state() const;
    /// Restores checkpoint_state() bytes (threads are kept from this model's
    /// options). core::InputError "WHAT: ..." when they are not a DEM state.
    void restore_checkpoint_state(const std::string &bytes, const std::string &what);
    /// The header of a checkpoint of this model now, written by `scene`.
    core::CheckpointHeader checkpoint_header(const std::string &scene) const;
    /// core::InputError "WHAT: ..." unless the header's particle and contact
    /// counts are this model's (after restore_checkpoint_state).
    void check_checkpoint_counts(const core::CheckpointHeader &header, const std::string &what) const;
    /// The model alone in a checkpoint file (header scene "dem model").
    void save_checkpoint(const std::string &path) const;
    /// Restores a checkpoint written by save_checkpoint. Throws
    /// core::InputError on a file that is not one, is damaged or truncated.
    void load_checkpoint(const std::string &path);

  private:
    template <class IO, class M>
    static void serialize(IO &io, M &m);
    void update_coefficients();
    StepLimitInput step_limit_input() const;
    StepLimit compute_limit();
    void rebuild(double search_extra = 0.0);
    void compute_contact_forces();
    void gather();
    void kick(double dt, bool drift);
    // the rest of a drift once the particles moved: blow-up check, travel, walls, clock
    void finish_drift(double dt, double vmax2);
    BlockLoop block_loop() const { return {opt_.threads, opt_.min_parallel_blocks}; }

    ModelOptions opt_;
    ContactParameters params_;
    std::vector<ClassCoefficients> coef_;
    Particles p_;
    Contacts c_;
    NeighbourList list_;
    Walls walls_;
    EnergyAccount account_;
    CrackLog cracks_;
    std::mt19937_64 rng_;

    double time_ = 0;
    std::uint64_t steps_ = 0, rebuilds_ = 0;
    bool forces_valid_ = false;
    double last_dt_ = 0;
    std::vector<double> breaks_per_block_; // of the last contact-force pass, for the crack log
    mutable std::vector<double> scratch_;  // block partial sums
  };
} // namespace kolsky::dem
