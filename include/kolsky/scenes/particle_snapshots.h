#pragma once

// The series of a DEM model in a run's snapshots: "particles" (stress,
// velocity, grain, mineral, fragment, damage) and "cracks" (every bond
// broken so far). The fields come from dem (stress), analysis (fragments,
// damage) and io writes them; doc/fields.md gives each with its unit.

#include <kolsky/dem/model.h>
#include <kolsky/io/vtu.h>
#include <kolsky/scenes/snapshots.h>

namespace kolsky::scenes
{
  /// The particles now: radius, grain, mineral, fragment (the connected
  /// sets of bonds intact now, numbered by decreasing size), damage (the
  /// share of its first bonds broken), broken_bonds, velocity, stress.
  io::PointCloud particle_cloud(const dem::Model &model);

  /// The cracks so far at their contact points: transgranular (1 TG, 0 IG),
  /// shear (1 shear, 0 tension), time (of breaking, on the scene's clock:
  /// the DEM's plus `clock_offset`), angle (deg from the loading axis),
  /// width (m) and energy (J).
  io::PointCloud crack_cloud(const dem::Model &model, double clock_offset);

  /// Adds the series "particles" and "cracks" of `model` to `snapshots`.
  void add_dem_series(Snapshots &snapshots, const dem::Model &model, double crack_clock_offset);
} // namespace kolsky::scenes
