#pragma once

// The neighbour list of the particle-particle contacts: linked cells find
// the candidate pairs within a skin, a merge keeps the history of the
// contacts that stay (and of every intact bond), and a CSR layout lists
// each particle's contacts for the force gather. doc/model.md 2.4.

#include <kolsky/core/cell_grid.h>
#include <kolsky/dem/blocks.h>
#include <kolsky/dem/contacts.h>
#include <kolsky/dem/particles.h>

#include <cstdint>
#include <vector>

namespace kolsky::dem
{
  /// Key of the pair (a, b): a in the high word, so that keys sort by (a, b).
  inline std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) { return (std::uint64_t(a) << 32) | b; }

  /// Bins the n > 0 particles into a grid of cells of at least `min_cell`
  /// over their bounding box (larger cells when a far outlier would make the
  /// grid huge): the particles of cell c are items()[cell_start()[c] ..
  /// cell_start()[c+1]), in increasing index. Throws core::RunAborted when a
  /// position is not finite.
  core::CellGrid bin_particles(const Particles &p, double min_cell);

  /// Keys (pair_key, a < b) of the pairs whose gap is below `reach`, sorted.
  std::vector<std::uint64_t> candidate_pairs(const Particles &p, double reach);

  /// The new contact list: pairs in both keep their history, bonded pairs of
  /// `old` stay even when they drifted out of reach, new pairs start unbonded.
  Contacts merge_contacts(const Contacts &old, const std::vector<std::uint64_t> &keys, const Particles &p);

  class NeighbourList
  {
  public:
    /// Rebuilds `contacts` for particles whose largest radius is rmax, with
    /// the skin of the options (0: 0.2 rmax), searching pairs within
    /// max(skin, search_extra).
    void rebuild(Contacts &contacts, Particles &p, double skin_option, double search_extra);
    /// Whether a particle may have moved into a pair not listed: each of two
    /// particles moves up to travel(); a wall that moved `wall_travel` more.
    bool needs_rebuild(double max_wall_travel) const;
    double skin() const { return skin_; }
    /// Reach of the last rebuild (skin or the search_extra asked for) [m].
    double reach() const { return reach_; }
    /// Bound on particle displacement since the last rebuild [m].
    double travel() const { return travel_; }
    void add_travel(double distance) { travel_ += distance; }
    bool valid() const { return valid_; }
    void invalidate() { valid_ = false; }

    /// Sums the contact forces and moments on each particle of [lo, hi)
    /// (in contact order, so that the sums do not depend on threads).
    void gather(const Contacts &contacts, Particles &p, std::size_t lo, std::size_t hi) const;

    std::size_t bytes() const;

  private:
    void build_csr(const Contacts &contacts, std::size_t n);

    // CSR of contacts per particle: contacts with i == p are the range
    // [first_i_[p], first_i_[p+1]) (the list is sorted by i); those with
    // j == p are listed in by_j_[first_j_[p] .. first_j_[p+1]).
    std::vector<std::uint32_t> first_i_, first_j_, by_j_;
    double skin_ = 0, reach_ = 0, travel_ = 0;
    bool valid_ = false;

    friend class Model; // checkpoints
  };
} // namespace kolsky::dem
