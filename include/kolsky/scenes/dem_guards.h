#pragma once

// The guards every DEM scene keeps on its run: the state stays finite and
// its energy balanced while it runs, no particle leaves the domain or moves
// a large share of its radius in one step, the step stays stable as the
// contacts change, and before it runs, no wall or held particle is driven so
// fast that it passes through the particles in a few steps, and the step the
// file asks for is stable (doc/model.md 2.4, "Guards").

#include <kolsky/dem/model.h>
#include <kolsky/io/summary.h>
#include <kolsky/scenes/parameter_blocks.h>

#include <cstdint>
#include <functional>
#include <string>

namespace kolsky::scenes
{
  /// Throws core::RunAborted when the DEM state at time t is not finite
  /// (`finite` false, or a NaN energy) or the energy balance residual
  /// exceeds `energy_limit` of the input work, or of `energy_scale` while
  /// the input is smaller (a numerical blow-up). The scale keeps the first
  /// contacts, whose O(dt^2) share of a tiny input is large, from reading as
  /// a blow-up: a run that loads its specimen with a known energy passes a
  /// small share of it (the SHPB scene: 1e-3 of the incident wave's).
  void check_dem_state(const dem::Energies &energies, bool finite, double energy_limit, double t,
                       double energy_scale = 0.0);

  /// The share of the smallest particle radius that a driven wall or row
  /// may travel in one step. A contact's force grows with the overlap the
  /// steps resolve; a wall that moves a tenth of a radius a step already
  /// meets a particle at a tenth of its radius of overlap, and one that moves
  /// a radius a step passes through the particles between two force updates
  /// and "loads" nothing.
  inline constexpr double max_wall_travel_per_radius = 0.1;

  /// Throws core::InputError when a wall or held row driven at `speed`
  /// (m/s) moves more than max_wall_travel_per_radius of `smallest_radius`
  /// in one step `dt`. `setting` (core::ParameterSet::setting) names the
  /// entry that sets the speed; `what` is the thing driven ("each platen").
  void check_wall_travel(const std::string &setting, const std::string &what, double speed, double dt,
                         double smallest_radius);

  /// model.check_time_step(dt), its InputError led by `setting`, the entry
  /// that asked for the step.
  void check_dem_time_step(dem::Model &model, double dt, const std::string &setting);

  /// The smallest particle radius of the model, m.
  double smallest_radius(const dem::Model &model);

  /// The box the particles of a run stay in, m.
  struct Domain
  {
    double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  };

  /// The specimen's extent (its particles with their radii) grown on every
  /// side by `margin` times its larger side. Taken when the specimen is
  /// built, so that a restarted run keeps the box of the run it continues.
  Domain escape_domain(const dem::Model &model, double margin);

  /// The checks a DEM run makes every Integration/Guard interval steps, as
  /// a sampler of its time loop:
  /// - escape: a free particle outside the domain faster than
  ///   Integration/Escape speed (slower, a fragment flying off), or moving more than
  ///   Integration/Escape travel of its radius in one step (a speed no
  ///   finite physical case reaches: the contacts no longer resolve it);
  /// - the stable step, computed again whenever the contact list was
  ///   rebuilt since the last check (new contacts, wall contacts, particles
  ///   crowding in as the specimen crushes): a step in use above it stops
  ///   the run, or, when the scene takes the stable step itself, becomes it
  ///   (velocity Verlet takes a new step between two whole steps, and the
  ///   energy account integrates each step's work with that step's length).
  /// Each stop throws core::RunAborted with one line naming the particle or
  /// the step, and what changed.
  class RunGuard
  {
  public:
    /// Where the stable step comes from: the DEM model's, or a coupling's
    /// that includes it.
    struct StepSource
    {
      std::function<double()> stable;       ///< the stable step now, s
      std::function<std::string()> limiter; ///< the sentence naming what limits it
      /// true: the step in use follows the stable step down (Time step = 0);
      /// false: a step above it stops the run.
      bool follows_stable = false;
      /// What the step is ("the DEM step", "the coupled step"), and what to
      /// do about a stop, for the message.
      std::string what = "the time step", advice;
    };

    /// What the guard counts and keeps between its checks, held by the
    /// scene so that a checkpoint keeps it (a restarted run checks at the
    /// steps the uninterrupted one does, and reports the same counts).
    struct State
    {
      std::uint64_t started = 0; // a word, as every field, so that the checkpoint holds no padding
      std::uint64_t calls = 0, rebuilds_seen = 0, changes = 0, checks = 0;
      std::uint64_t contacts_at_start = 0, wall_contacts_at_start = 0;
      double step_at_start = 0, stable_at_start = 0, first_change = -1, smallest = 0;
    };

    /// `dt` is the scene's step in use, which the guard may lower; `state`
    /// starts at the run's first step (a default State) or is the one a
    /// checkpoint restored.
    RunGuard(const dem::Model &model, const Integration &settings, const Domain &domain, double &dt, State &state,
             StepSource step);

    /// The sampler: checks every Guard interval calls.
    void operator()(double t);

    /// time_step.changes, time_step.smallest_s, time_step.first_change_s,
    /// time_step.checks (the re-checks made),
    /// guards.escape_domain_m (x_min, x_max, y_min, y_max),
    /// guards.particles_outside_domain (fragments slower than Escape speed).
    void report(io::Summary &summary) const;
    /// The same from a state alone (a run restarted past its guarded phase).
    static void report(io::Summary &summary, const State &state, const Domain &domain);

  private:
    void check_escape(double t) const;
    std::size_t particles_outside_domain() const;
    void check_step(double t);

    const dem::Model &model_;
    const Integration &settings_;
    Domain domain_;
    double &dt_;
    State &state_;
    StepSource step_;
  };
} // namespace kolsky::scenes
