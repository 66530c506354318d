#include <kolsky/core/input_error.h>
#include <kolsky/core/interrupt.h>
#include <kolsky/dem/neighbour_list.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace kolsky::dem
{
  core::CellGrid bin_particles(const Particles &p, double min_cell)
  {
    const std::size_t n = p.size();
    double x0 = p.x[0], x1 = p.x[0], y0 = p.y[0], y1 = p.y[0];
    for (std::size_t q = 0; q < n; ++q)
      {
        x0 = std::min(x0, p.x[q]);
        x1 = std::max(x1, p.x[q]);
        y0 = std::min(y0, p.y[q]);
        y1 = std::max(y1, p.y[q]);
      }
    if (!std::isfinite(x0 + x1 + y0 + y1))
      throw core::RunAborted("DEM: a particle position is not finite (the run became unstable)");
    double cell = min_cell;
    // A far outlier must not make the grid huge: grow the cells instead.
    while (((x1 - x0) / cell + 1) * ((y1 - y0) / cell + 1) > 4.0 * double(n) + 64.0)
      cell *= 1.5;
    core::CellGrid grid(x0, y0, cell, int((x1 - x0) / cell) + 1, int((y1 - y0) / cell) + 1);
    grid.build(n, [&](std::size_t q) { return std::pair(p.x[q], p.y[q]); });
    return grid;
  }

  namespace
  {
    // std::sort in chunks, then merged pairwise: the same order, with a stop
    // heeded between the pieces (sorting the pairs of millions of particles
    // at once takes seconds).
    void sort_keys(std::vector<std::uint64_t> &keys)
    {
      const std::size_t chunk = std::size_t(1) << 20, n = keys.size();
      for (std::size_t lo = 0; lo < n; lo += chunk)
        {
          core::throw_if_stop_requested("searching the particles' neighbours");
          std::sort(keys.begin() + long(lo), keys.begin() + long(std::min(n, lo + chunk)));
        }
      for (std::size_t width = chunk; width < n; width *= 2)
        for (std::size_t lo = 0; lo + width < n; lo += 2 * width)
          {
            core::throw_if_stop_requested("searching the particles' neighbours");
            std::inplace_merge(keys.begin() + long(lo), keys.begin() + long(lo + width),
                               keys.begin() + long(std::min(n, lo + 2 * width)));
          }
    }
  } // namespace

  std::vector<std::uint64_t> candidate_pairs(const Particles &p, double reach)
  {
    const std::size_t n = p.size();
    std::vector<std::uint64_t> keys;
    if (n == 0)
      return keys;
    double rmax = 0;
    for (double r : p.radius)
      rmax = std::max(rmax, r);
    const core::CellGrid grid = bin_particles(p, 2 * rmax + reach);
    keys.reserve(4 * n);
    auto test = [&](std::uint32_t a, std::uint32_t b) {
      const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
      const double r  = p.radius[a] + p.radius[b] + reach;
      if (dx * dx + dy * dy < r * r)
        keys.push_back(a < b ? pair_key(a, b) : pair_key(b, a));
    };
    // each pair of cells once: the cell itself and four of its eight neighbours
    const long offsets[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    const std::vector<std::uint32_t> &start = grid.cell_start(), &order = grid.items();
    const long ncx = grid.nx(), ncy = grid.ny();
    for (long cy = 0; cy < ncy; ++cy)
      {
        // a row of cells takes far less than a second, even in the largest specimens
        core::throw_if_stop_requested("searching the particles' neighbours");
        for (long cx = 0; cx < ncx; ++cx)
          {
            const std::size_t c = grid.cell_index(int(cx), int(cy));
            for (std::uint32_t u = start[c]; u < start[c + 1]; ++u)
              {
                for (std::uint32_t v = u + 1; v < start[c + 1]; ++v)
                  test(order[u], order[v]);
                for (const auto &o : offsets)
                  {
                    const long nx = cx + o[0], ny = cy + o[1];
                    if (nx < 0 || nx >= ncx || ny >= ncy)
                      continue;
                    const std::size_t d = grid.cell_index(int(nx), int(ny));
                    for (std::uint32_t v = start[d]; v < start[d + 1]; ++v)
                      test(order[u], order[v]);
                  }
              }
          }
      }
    sort_keys(keys);
    return keys;
  }

  namespace
  {
    // Walks the sorted old list and the sorted keys together: visit(from, to)
    // for an old contact that stays, fresh(key) for a new pair.
    template <class Keep, class Fresh>
    void walk_merge(const Contacts &old, const std::vector<std::uint64_t> &keys, Keep &&keep, Fresh &&fresh)
    {
      const std::size_t na = old.size(), nb = keys.size();
      std::size_t a = 0, b = 0;
      for (std::size_t seen = 0; a < na || b < nb; ++seen)
        {
          if (seen % 65536 == 0)
            core::throw_if_stop_requested("searching the particles' neighbours");
          const std::uint64_t ka = a < na ? pair_key(old.i[a], old.j[a]) : ~std::uint64_t(0);
          const std::uint64_t kb = b < nb ? keys[b] : ~std::uint64_t(0);
          if (ka == kb)
            keep(a), ++a, ++b;
          else if (ka < kb)
            {
              if (old.state[a] & contact_bonded)
                keep(a);
              ++a;
            }
          else
            fresh(kb), ++b;
        }
    }
  } // namespace

  Contacts merge_contacts(const Contacts &old, const std::vector<std::uint64_t> &keys, const Particles &p)
  {
    std::size_t count = 0;
    walk_merge(old, keys, [&](std::size_t) { ++count; }, [&](std::uint64_t) { ++count; });
    Contacts merged;
    merged.resize(count);
    std::size_t m = 0;
    walk_merge(
      old, keys, [&](std::size_t from) { merged.copy_from(old, from, m++); },
      [&](std::uint64_t key) {
        const std::uint32_t pi = std::uint32_t(key >> 32), pj = std::uint32_t(key & 0xffffffffu);
        merged.make_fresh(m++, pi, pj, contact_class_of(p, pi, pj));
      });
    return merged;
  }

  void NeighbourList::rebuild(Contacts &contacts, Particles &p, double skin_option, double search_extra)
  {
    const std::size_t n = p.size();
    if (p.x.capacity() > n + n / 8)
      p.shrink_to_fit();
    double rmax = 0;
    for (double r : p.radius)
      rmax = std::max(rmax, r);
    skin_  = skin_option > 0 ? skin_option : 0.2 * rmax;
    reach_ = std::max(skin_, search_extra);
    {
      const std::vector<std::uint64_t> keys = candidate_pairs(p, reach_);
      contacts = merge_contacts(contacts, keys, p);
    }
    build_csr(contacts, n);
    travel_ = 0;
    valid_  = true;
  }

  bool NeighbourList::needs_rebuild(double max_wall_travel) const
  {
    return 2.0 * travel_ > skin_ || travel_ + max_wall_travel > skin_;
  }

  void NeighbourList::build_csr(const Contacts &contacts, std::size_t n)
  {
    const std::size_t nc = contacts.size();
    first_i_.assign(n + 1, 0);
    first_j_.assign(n + 1, 0);
    for (std::size_t c = 0; c < nc; ++c)
      {
        ++first_i_[contacts.i[c] + 1];
        ++first_j_[contacts.j[c] + 1];
      }
    std::partial_sum(first_i_.begin(), first_i_.end(), first_i_.begin());
    std::partial_sum(first_j_.begin(), first_j_.end(), first_j_.begin());
    by_j_.resize(nc);
    std::vector<std::uint32_t> fill(first_j_.begin(), first_j_.end() - 1);
    for (std::size_t c = 0; c < nc; ++c)
      by_j_[fill[contacts.j[c]]++] = std::uint32_t(c);
  }

  void NeighbourList::gather(const Contacts &contacts, Particles &p, std::size_t lo, std::size_t hi) const
  {
    double *__restrict fx = p.fx.data(), *__restrict fy = p.fy.data(), *__restrict mo = p.moment.data();
    const double *__restrict cfx = contacts.fx.data(), *__restrict cfy = contacts.fy.data();
    const double *__restrict cmi = contacts.mi.data(), *__restrict cmj = contacts.mj.data();
    const std::uint32_t *__restrict fi = first_i_.data(), *__restrict fj = first_j_.data();
    const std::uint32_t *__restrict bj = by_j_.data();
    for (std::size_t q = lo; q < hi; ++q)
      {
        double sx = 0, sy = 0, sm = 0;
        for (std::uint32_t c = fi[q]; c < fi[q + 1]; ++c)
          {
            sx += cfx[c];
            sy += cfy[c];
            sm += cmi[c];
          }
        for (std::uint32_t e = fj[q]; e < fj[q + 1]; ++e)
          {
            const std::uint32_t c = bj[e];
            sx -= cfx[c];
            sy -= cfy[c];
            sm += cmj[c];
          }
        fx[q] = sx;
        fy[q] = sy;
        mo[q] = sm;
      }
  }

  std::size_t NeighbourList::bytes() const
  {
    return (first_i_.capacity() + first_j_.capacity() + by_j_.capacity()) * 4;
  }
} // namespace kolsky::dem
