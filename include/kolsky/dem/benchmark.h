#pragma once

#include <cstddef>
#include <iosfwd>

namespace kolsky::dem
{
  struct BenchmarkOptions
  {
    std::size_t particles = 70000;
    unsigned steps        = 2000;
    unsigned threads      = 1;
  };

  /// Times the DEM step on a single-layer bonded hexagonal lattice (R = 0.1
  /// mm, quartz TG parameters of Table 3, every touching pair bonded, the full
  /// bond law, small random velocities so that every kernel branch does real
  /// work) and prints one figure a line, `name = value unit`:
  /// particle_steps_per_second, contact_updates_per_second,
  /// bytes_per_particle (particle, contact and neighbour arrays), threads,
  /// particles, contacts, steps, wall_seconds, rebuilds.
  void run_benchmark(const BenchmarkOptions &options, std::ostream &out);
} // namespace kolsky::dem
