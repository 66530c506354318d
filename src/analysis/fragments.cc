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
    std::sort(f.sorted_size.begin(), f.sorted_size.end());
    const double total = std::accumulate(f.sorted_size.begin(), f.sorted_size.end(), 0.0);
    double passing = 0;
    for (const double s : f.sorted_size)
      f.passing_fraction.push_back((passing += s) / total);
    // d50: the fragment size at which half the volume lies in fragments no
    // larger, interpolated between the sorted sizes.
    for (std::size_t k = 0; k < f.sorted_size.size(); ++k)
      if (f.passing_fraction[k] >= 0.5)
        {
          if (k == 0)
            f.d50 = f.sorted_size[0];
          else
            {
              const double w = (0.5 - f.passing_fraction[k - 1]) / (f.passing_fraction[k] - f.passing_fraction[k - 1]);
              f.d50 = f.sorted_size[k - 1] + w * (f.sorted_size[k] - f.sorted_size[k - 1]);
            }
          break;
        }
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
} // namespace kolsky::analysis
