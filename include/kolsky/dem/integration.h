#pragma once

// Velocity Verlet on the particles (doc/model.md 2.4), one block of
// particles at a time: the half kick with PFC local damping, and the drift.

#include <kolsky/dem/particles.h>

#include <cstddef>

namespace kolsky::dem
{
  struct KickSums
  {
    double damping_work = 0; ///< work of the local damping forces on the block [J]
    double vmax2        = 0; ///< largest |v|^2 after the kick (with the drift) [m^2/s^2]
  };

  /// v += dt/2 a on particles [lo, hi) (held dofs keep their velocity), with
  /// PFC local damping `alpha` (0 = off); then, when `drift`, x += dt v.
  KickSums kick_block(Particles &p, std::size_t lo, std::size_t hi, double dt, double alpha, bool drift);

  /// x += dt v on particles [lo, hi); returns the largest |v|^2.
  double drift_block(Particles &p, std::size_t lo, std::size_t hi, double dt);
} // namespace kolsky::dem
