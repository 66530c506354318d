#pragma once

#include <kolsky/scenes/scene.h>

#include <memory>

namespace kolsky::scenes
{
  /// `dem_lattice`: a bonded hexagonal or square lattice of equal disks loaded
  /// by platens (compression), by held rows (tension) or by a velocity pulse;
  /// writes energies, loads, crack counts, the crack log and checkpoints, and
  /// reports the measured modulus, peak stress and wave speed beside the
  /// lattice theory of its stiffnesses.
  std::unique_ptr<Scene> make_dem_lattice_scene();
} // namespace kolsky::scenes
