#pragma once

#include <cstdint>
#include <vector>

namespace kolsky::analysis
{
  /// Fragments: connected sets of particles joined by intact bonds.
  struct Fragments
  {
    std::vector<std::uint32_t> fragment_of; // per particle, fragments numbered by decreasing size
    std::vector<double> size;               // per fragment, sum of particle volumes (area x thickness), m^3
    /// Cumulative mass-passing distribution: sorted sizes and the volume
    /// fraction in fragments of at most that size.
    std::vector<double> sorted_size, passing_fraction;
    double d50 = 0; // m^3, the size at 50 % passing (linear interpolation)
  };

  /// Union-find over the intact bonds (pairs of particle indices).
  Fragments find_fragments(const std::vector<double> &particle_volume,
                           const std::vector<std::pair<std::uint32_t, std::uint32_t>> &intact_bonds);

  /// Fragments over time: at each of `times`, the fragments of the bonds
  /// intact then, which are those intact at the end and those `broken` after
  /// that time (`broken_time`, on the clock of `times`).
  struct FragmentHistory
  {
    std::vector<double> time, count, largest, d50; // s, 1, m^3, m^3
  };
  FragmentHistory fragment_history(const std::vector<double> &particle_volume,
                                   const std::vector<std::pair<std::uint32_t, std::uint32_t>> &intact_at_end,
                                   const std::vector<std::pair<std::uint32_t, std::uint32_t>> &broken,
                                   const std::vector<double> &broken_time, const std::vector<double> &times);

  /// The contacts (i[k], j[k]) whose state[k] has the `bonded` bit, as pairs.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> intact_bond_pairs(const std::vector<std::uint32_t> &i,
                                                                         const std::vector<std::uint32_t> &j,
                                                                         const std::vector<std::uint8_t> &state,
                                                                         std::uint8_t bonded);
  /// The volume pi r^2 t of each disc of radius r and thickness t.
  std::vector<double> disc_volumes(const std::vector<double> &radius, double thickness);

  /// The fragments of a bonded particle model given as its plain arrays:
  /// each particle a disc of volume pi r^2 t, the intact bonds the contacts
  /// (i[k], j[k]) whose state[k] has the `bonded` bit.
  Fragments find_fragments(const std::vector<double> &radius, double thickness, const std::vector<std::uint32_t> &i,
                           const std::vector<std::uint32_t> &j, const std::vector<std::uint8_t> &state,
                           std::uint8_t bonded);
} // namespace kolsky::analysis
