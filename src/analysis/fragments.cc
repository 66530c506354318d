#include <kolsky/analysis/fragments.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace kolsky::analysis
{
  namespace
  {
    std::uint32_t root(std::vector<std::uint32_t> &parent, std::uint32_t i)
    {
      while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
      return i;
    }

    /// Sorts the sizes, fills their cumulative volume fraction and returns
    /// d50: the size at which half the volume lies in fragments no larger,
    /// interpolated between the sorted sizes.
    double mass_passing(std::vector<double> &sizes, std::vector<double> &passing_fraction)
    {
      std::sort(sizes.begin(), sizes.end());
      const double total = std::accumulate(sizes.begin(), sizes.end(), 0.0);
      double passing = 0;
      passing_fraction.clear();
      for (const double s : sizes)
        passing_fraction.push_back((passing += s) / total);
      for (std::size_t k = 0; k < sizes.size(); ++k)
        if (passing_fraction[k] >= 0.5)
          {
            if (k == 0)
              return sizes[0];
            const double w = (0.5 - passing_fraction[k - 1]) / (passing_fraction[k] - passing_fraction[k - 1]);
            return sizes[k - 1] + w * (sizes[k] - sizes[k - 1]);
          }
      return 0.0;
    }
  } // namespace

  Fragments find_fragments(const std::vector<double> &particle_volume,
                           const std::vector<std::pair<std::uint32_t, std::uint32_t>> &intact_bonds)
  {
    const std::size_t n = particle_volume.size();
    std::vector<std::uint32_t> parent(n);
    std::iota(parent.begin(), parent.end(), 0u);
    for (const auto &[i, j] : intact_bonds)
      {
        if (i >= n || j >= n)
          throw std::out_of_range("a bond names a particle beyond the particle count");
        const auto ri = root(parent, i), rj = root(parent, j);
        if (ri != rj)
          parent[std::max(ri, rj)] = std::min(ri, rj);
      }
    std::vector<double> volume_of_root(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      volume_of_root[root(parent, std::uint32_t(i))] += particle_volume[i];
    std::vector<std::uint32_t> roots;
    for (std::size_t i = 0; i < n; ++i)
      if (parent[i] == i)
        roots.push_back(std::uint32_t(i));
    // Largest first; ties by lowest particle index so numbering is stable.
    std::stable_sort(roots.begin(), roots.end(),
                     [&](auto a, auto b) { return volume_of_root[a] > volume_of_root[b]; });
    std::vector<std::uint32_t> number(n, 0);
    Fragments f;
    for (std::size_t k = 0; k < roots.size(); ++k)
      number[roots[k]] = std::uint32_t(k), f.size.push_back(volume_of_root[roots[k]]);
    f.fragment_of.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      f.fragment_of[i] = number[root(parent, std::uint32_t(i))];

    f.sorted_size = f.size;
    f.d50 = mass_passing(f.sorted_size, f.passing_fraction);
    return f;
  }

  std::vector<std::pair<std::uint32_t, std::uint32_t>> intact_bond_pairs(const std::vector<std::uint32_t> &i,
                                                                         const std::vector<std::uint32_t> &j,
                                                                         const std::vector<std::uint8_t> &state,
                                                                         std::uint8_t bonded)
  {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> bonds;
    for (std::size_t k = 0; k < i.size(); ++k)
      if (state[k] & bonded)
        bonds.emplace_back(i[k], j[k]);
    return bonds;
  }

  std::vector<double> disc_volumes(const std::vector<double> &radius, double thickness)
  {
    std::vector<double> volume(radius.size());
    for (std::size_t p = 0; p < radius.size(); ++p)
      volume[p] = M_PI * radius[p] * radius[p] * thickness;
    return volume;
  }

  Fragments find_fragments(const std::vector<double> &radius, double thickness, const std::vector<std::uint32_t> &i,
                           const std::vector<std::uint32_t> &j, const std::vector<std::uint8_t> &state,
                           std::uint8_t bonded)
  {
    return find_fragments(disc_volumes(radius, thickness), intact_bond_pairs(i, j, state, bonded));
  }

  FragmentHistory fragment_history(const std::vector<double> &particle_volume,
                                   const std::vector<std::pair<std::uint32_t, std::uint32_t>> &intact_at_end,
                                   const std::vector<std::pair<std::uint32_t, std::uint32_t>> &broken,
                                   const std::vector<double> &broken_time, const std::vector<double> &times)
  {
    if (broken.size() != broken_time.size())
      throw std::invalid_argument("fragment history: the broken bonds and their times differ in length");
    const std::size_t n = particle_volume.size();
    std::vector<std::uint32_t> parent(n);
    std::iota(parent.begin(), parent.end(), 0u);
    auto join = [&](std::uint32_t i, std::uint32_t j) {
      if (i >= n || j >= n)
        throw std::out_of_range("a bond names a particle beyond the particle count");
      const auto ri = root(parent, i), rj = root(parent, j);
      if (ri != rj)
        parent[std::max(ri, rj)] = std::min(ri, rj);
    };
    for (const auto &[i, j] : intact_at_end)
      join(i, j);
    // Back in time from the end: a bond broken after t was intact at t.
    std::vector<std::size_t> crack(broken.size()), query(times.size());
    std::iota(crack.begin(), crack.end(), 0);
    std::iota(query.begin(), query.end(), 0);
    std::sort(crack.begin(), crack.end(), [&](auto a, auto b) { return broken_time[a] > broken_time[b]; });
    std::sort(query.begin(), query.end(), [&](auto a, auto b) { return times[a] > times[b]; });
    FragmentHistory h;
    h.time = times;
    h.count.assign(times.size(), 0.0);
    h.largest.assign(times.size(), 0.0);
    h.d50.assign(times.size(), 0.0);
    std::size_t k = 0;
    std::vector<double> volume_of_root(n), sizes, passing;
    for (const std::size_t q : query)
      {
        for (; k < crack.size() && broken_time[crack[k]] > times[q]; ++k)
          join(broken[crack[k]].first, broken[crack[k]].second);
        std::fill(volume_of_root.begin(), volume_of_root.end(), 0.0);
        for (std::size_t i = 0; i < n; ++i)
          volume_of_root[root(parent, std::uint32_t(i))] += particle_volume[i];
        sizes.clear();
        for (std::size_t i = 0; i < n; ++i)
          if (parent[i] == i)
            sizes.push_back(volume_of_root[i]);
        h.d50[q] = mass_passing(sizes, passing);
        h.count[q] = double(sizes.size());
        h.largest[q] = sizes.empty() ? 0.0 : sizes.back();
      }
    return h;
  }
} // namespace kolsky::analysis
