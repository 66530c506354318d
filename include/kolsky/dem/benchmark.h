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

  /// Times the particle-bar step (particle_bar.h) on a bar of the paper's
  /// section (250 rows of R = 0.1 mm disks across 50 mm, 15 mm thick) long
  /// enough for `particles` disks, every column in motion (a small random
  /// state), and beside it a triad a[i] = b[i] + s c[i] over arrays of the
  /// same size: the machine's memory speed. Prints particle_steps_per_second,
  /// bytes_per_particle, sweep_bytes_per_second (the 96 B a disk and step the
  /// sweep must read and write: three displacements and three velocities),
  /// triad_bytes_per_second, threads, particles, columns, steps,
  /// time_step and wall_seconds.
  void run_particle_bar_benchmark(const BenchmarkOptions &options, std::ostream &out);
} // namespace kolsky::dem
