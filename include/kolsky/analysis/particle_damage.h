#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace kolsky::analysis
{
  /// Each particle's share of its bonds that have broken, from the bonds
  /// intact now and those broken so far (each broken bond once, as the crack
  /// log holds it): broken / (intact + broken), 0 for a particle that never
  /// had a bond. The bonds a particle started with are the two sets
  /// together, since a bond is made once and breaks once.
  struct ParticleDamage
  {
    std::vector<double> broken; ///< broken bonds of each particle
    std::vector<double> share;  ///< broken / initial, in [0, 1]
  };
  ParticleDamage particle_damage(std::size_t particles,
                                 const std::vector<std::pair<std::uint32_t, std::uint32_t>> &intact,
                                 const std::vector<std::pair<std::uint32_t, std::uint32_t>> &broken);
} // namespace kolsky::analysis
