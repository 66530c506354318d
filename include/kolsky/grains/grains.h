#pragma once

#include <kolsky/grains/packing.h>

#include <cstdint>
#include <string>
#include <vector>

namespace kolsky::grains
{
  /// What the synthetic tessellation needs to know of one mineral (paper
  /// Table 3 and Table 1).
  struct MineralTarget
  {
    std::string name;
    double fraction  = 0; ///< area (volume) fraction, 0..1
    double mean_size = 0; ///< m, mean equivalent-circle diameter of its grains
    double spread    = 1; ///< d_max / d_min of its grain diameters
  };

  /// The grains of a specimen: every particle's grain, every grain's mineral.
  struct GrainMap
  {
    std::vector<std::string> minerals;         ///< mineral names, indexed by mineral id
    std::vector<std::uint32_t> particle_grain; ///< grain id of each particle
    std::vector<std::uint32_t> grain_mineral;  ///< mineral id of each grain
    std::size_t grains() const { return grain_mineral.size(); }
  };

  struct MineralStatistics
  {
    std::string name;
    double fraction      = 0; ///< by particle area
    std::size_t grains   = 0;
    double mean_size     = 0; ///< m, mean equivalent-circle diameter
    double max_size      = 0; ///< m
    double min_size      = 0; ///< m
    double particles_per_grain = 0; ///< mean
  };

  struct GrainStatistics
  {
    std::vector<MineralStatistics> minerals;
    std::size_t grains             = 0;
    double mean_size               = 0; ///< m, over all grains
    double particles_per_grain     = 0; ///< mean
    std::size_t min_particles      = 0;
    std::size_t max_particles      = 0;
  };

  /// Grain areas are the particle area of the grain divided by the packing's
  /// area fraction (the grain's share of the specimen), and sizes are the
  /// diameters of circles of that area.
  GrainStatistics grain_statistics(const Packing &packing, const GrainMap &map);

  struct TessellationParameters
  {
    std::vector<MineralTarget> minerals;
    std::uint64_t seed = 1;
    /// Largest accepted |achieved - target| fraction for every mineral.
    double fraction_tolerance = 0.01;
    unsigned max_iterations   = 200;
  };

  struct TessellationReport
  {
    unsigned iterations = 0;
    double worst_fraction_error = 0; ///< max |achieved - target|
  };

  /// Synthetic grains by a power diagram over seed points. Each grain draws a
  /// target diameter, uniform in [d_min, d_max] of its mineral (d_max/d_min =
  /// spread, mean = mean_size), and enough grains are drawn for each mineral to
  /// cover its area fraction. Seeds start at random, then alternate a Lloyd
  /// step (seed to the centroid of its cell) and power-weight updates that
  /// grow cells short of their target area and shrink the others, with cells
  /// measured on the particles, until every mineral's fraction is within
  /// tolerance. Throws std::runtime_error when it is not reached.
  GrainMap synthetic_grains(const Packing &packing, const TessellationParameters &parameters,
                            TessellationReport *report = nullptr);
} // namespace kolsky::grains
