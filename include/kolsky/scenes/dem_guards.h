#pragma once

// The guards every DEM scene keeps on its run: the state stays finite and
// its energy balanced while it runs, and before it runs, no wall or held
// particle is driven so fast that it passes through the particles in a few
// steps, and the step the file asks for is stable.

#include <kolsky/dem/model.h>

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
} // namespace kolsky::scenes
