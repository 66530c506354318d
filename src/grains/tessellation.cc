#include <kolsky/core/cell_grid.h>
#include <kolsky/core/interrupt.h>
#include <kolsky/grains/grains.h>
#include <kolsky/grains/random.h>

#include <algorithm>
#include <utility>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace kolsky::grains
{
  GrainStatistics grain_statistics(const Packing &packing, const GrainMap &map)
  {
    GrainStatistics s;
    const std::size_t G = map.grains();
    std::vector<double> area(G, 0.0);
    std::vector<std::size_t> count(G, 0);
    double total = 0;
    for (std::size_t p = 0; p < packing.size(); ++p)
      {
        const double a = M_PI * packing.radii[p] * packing.radii[p];
        area[map.particle_grain[p]] += a;
        ++count[map.particle_grain[p]];
        total += a;
      }
    const double phi = total / packing.shape.area();
    s.minerals.resize(map.minerals.size());
    for (std::size_t m = 0; m < map.minerals.size(); ++m)
      {
        s.minerals[m].name     = map.minerals[m];
        s.minerals[m].min_size = std::numeric_limits<double>::infinity();
      }
    std::size_t used = 0;
    double size_sum  = 0, count_sum = 0;
    s.min_particles  = std::numeric_limits<std::size_t>::max();
    for (std::size_t g = 0; g < G; ++g)
      {
        if (count[g] == 0)
          continue;
        auto &M = s.minerals[map.grain_mineral[g]];
        const double d = 2 * std::sqrt(area[g] / phi / M_PI);
        M.fraction += area[g] / total;
        ++M.grains;
        M.mean_size += d;
        M.max_size = std::max(M.max_size, d);
        M.min_size = std::min(M.min_size, d);
        M.particles_per_grain += double(count[g]);
        ++used;
        size_sum += d;
        count_sum += double(count[g]);
        s.min_particles = std::min(s.min_particles, count[g]);
        s.max_particles = std::max(s.max_particles, count[g]);
      }
    for (auto &M : s.minerals)
      {
        if (M.grains)
          M.mean_size /= double(M.grains), M.particles_per_grain /= double(M.grains);
        else
          M.min_size = 0;
      }
    s.grains              = used;
    s.mean_size           = used ? size_sum / double(used) : 0;
    s.particles_per_grain = used ? count_sum / double(used) : 0;
    if (!used)
      s.min_particles = 0;
    return s;
  }

  namespace
  {
    /// argmin |x - s|^2 - w over the seeds binned in `grid`; w >= 0 and
    /// w <= w_max. Rings of cells are searched outwards until no farther seed
    /// can win.
    std::uint32_t nearest_power_centre(const core::CellGrid &grid, const Eigen::Vector2d &x,
                                       const std::vector<Eigen::Vector2d> &seeds, const std::vector<double> &w,
                                       double w_max)
    {
      const int n = grid.nx(), cx = grid.column(x.x()), cy = grid.row(x.y());
      double best       = std::numeric_limits<double>::infinity();
      std::uint32_t arg = 0;
      auto consider     = [&](std::uint32_t i) {
        const double v = (x - seeds[i]).squaredNorm() - w[i];
        if (v < best)
          best = v, arg = i;
      };
      for (int k = 0; k <= n; ++k)
        {
          const double reach = (k - 1) * grid.cell_size();
          if (k > 1 && reach * reach - w_max > best)
            break;
          for (int y = cy - k; y <= cy + k; ++y)
            {
              if (y < 0 || y >= n)
                continue;
              const bool edge_row = (y == cy - k || y == cy + k);
              for (int xx = cx - k; xx <= cx + k; xx += (edge_row ? 1 : 2 * k))
                {
                  if (xx >= 0 && xx < n)
                    grid.for_each_in_cell(grid.cell_index(xx, y), consider);
                  if (k == 0)
                    break;
                }
            }
        }
      return arg;
    }

    /// The grains to make: target areas and minerals. Diameters uniform in
    /// [d_min, d_max] with the mineral's mean, drawn until they cover its
    /// share of `area`, then scaled to cover it exactly.
    struct GrainTargets
    {
      std::vector<double> area;
      std::vector<std::uint32_t> mineral;
    };

    GrainTargets draw_grain_targets(const TessellationParameters &P, double fsum, double A, SplitMix &rng)
    {
      GrainTargets t;
      for (std::size_t m = 0; m < P.minerals.size(); ++m)
        {
          const auto &T   = P.minerals[m];
          const double Am = T.fraction / fsum * A;
          if (Am <= 0)
            continue;
          const double dmin = 2 * T.mean_size / (1 + T.spread), dmax = T.spread * dmin;
          double cum              = 0;
          const std::size_t first = t.area.size();
          while (true)
            {
              const double d = rng.uniform(dmin, dmax), a = M_PI * d * d / 4;
              if (t.area.size() > first && cum + 0.5 * a > Am)
                break;
              t.area.push_back(a);
              t.mineral.push_back(std::uint32_t(m));
              cum += a;
            }
          for (std::size_t g = first; g < t.area.size(); ++g)
            t.area[g] *= Am / cum;
        }
      return t;
    }

    /// Random seeds inside the shape, minerals interleaved at random.
    std::vector<Eigen::Vector2d> random_seeds(const SpecimenShape &shape, std::size_t G, SplitMix &rng)
    {
      const Eigen::Vector2d half = shape.half_extent();
      std::vector<Eigen::Vector2d> seeds(G);
      for (auto &s : seeds)
        do
          s = Eigen::Vector2d(rng.uniform(-half.x(), half.x()), rng.uniform(-half.y(), half.y()));
        while (!shape.holds(s, 0));
      return seeds;
    }

    /// Lloyd steps and power-weight updates on the cells measured on the
    /// particles until the fractions are met (or the iterations run out);
    /// returns each particle's cell.
    std::vector<std::uint32_t> fit_power_diagram(const Packing &packing, const TessellationParameters &P,
                                                 const GrainTargets &targets, double fsum,
                                                 std::vector<Eigen::Vector2d> &seeds, SplitMix &rng,
                                                 TessellationReport &rep)
    {
      const double A      = packing.shape.area();
      const std::size_t G = targets.area.size(), M = P.minerals.size();
      std::vector<double> w(G, 0.0);
      for (std::size_t g = 0; g < G; ++g)
        w[g] = targets.area[g] / M_PI; // a cell's weight like its squared radius

      const std::size_t N = packing.size();
      std::vector<double> pa(N);
      double total = 0;
      for (std::size_t p = 0; p < N; ++p)
        total += (pa[p] = M_PI * packing.radii[p] * packing.radii[p]);
      const double to_cell = A / total; // particle area -> share of the specimen

      double mean_target = A / double(G);
      auto grid = core::CellGrid::square(packing.shape.half_extent().norm() + 1e-9, std::sqrt(mean_target));
      std::vector<std::uint32_t> owner(N);
      std::vector<double> cell_area(G);
      std::vector<Eigen::Vector2d> centroid(G);
      std::vector<double> fraction(M);
      unsigned it = 0;
      for (; it < P.max_iterations; ++it)
        {
          core::throw_if_stop_requested("building the grains");
          const double wmin = *std::min_element(w.begin(), w.end());
          for (double &v : w)
            v -= wmin;
          const double wmax = *std::max_element(w.begin(), w.end());
          grid.build(G, [&](std::size_t g) { return std::pair(seeds[g].x(), seeds[g].y()); });
          std::fill(cell_area.begin(), cell_area.end(), 0.0);
          std::fill(centroid.begin(), centroid.end(), Eigen::Vector2d::Zero());
          for (std::size_t p = 0; p < N; ++p)
            {
              const std::uint32_t g = nearest_power_centre(grid, packing.centres[p], seeds, w, wmax);
              owner[p]              = g;
              cell_area[g] += pa[p] * to_cell;
              centroid[g] += pa[p] * to_cell * packing.centres[p];
            }
          std::fill(fraction.begin(), fraction.end(), 0.0);
          double area_error = 0;
          for (std::size_t g = 0; g < G; ++g)
            {
              fraction[targets.mineral[g]] += cell_area[g] / A;
              area_error += std::abs(cell_area[g] - targets.area[g]);
            }
          rep.worst_fraction_error = 0;
          for (std::size_t m = 0; m < M; ++m)
            rep.worst_fraction_error =
              std::max(rep.worst_fraction_error, std::abs(fraction[m] - P.minerals[m].fraction / fsum));
          // Done when the fractions are met and the cells are near their sizes
          // (mean absolute area error below 10 %), or the fractions alone are
          // comfortably met late on.
          const bool sizes_ok = area_error / A < 0.10;
          if (rep.worst_fraction_error <= P.fraction_tolerance && (sizes_ok || it >= P.max_iterations / 2) && it >= 5)
            break;
          for (std::size_t g = 0; g < G; ++g)
            {
              if (cell_area[g] == 0)
                {
                  // An empty cell restarts at a random particle with an average weight.
                  seeds[g] = packing.centres[std::size_t(rng.uniform() * double(N)) % N];
                  w[g]     = 0.5 * wmax;
                  continue;
                }
              seeds[g] = centroid[g] / cell_area[g];
              // A cell's area grows by about pi/2 per unit of weight.
              w[g] += 0.8 * 2 * (targets.area[g] - cell_area[g]) / M_PI;
            }
        }
      rep.iterations = it;
      return owner;
    }

    /// The grain ids compacted to the cells that hold particles.
    GrainMap compact_grains(const TessellationParameters &P, const std::vector<std::uint32_t> &owner,
                            const GrainTargets &targets)
    {
      std::vector<std::uint32_t> new_id(targets.area.size(), std::numeric_limits<std::uint32_t>::max());
      GrainMap map;
      for (const auto &m : P.minerals)
        map.minerals.push_back(m.name);
      map.particle_grain.resize(owner.size());
      for (std::size_t p = 0; p < owner.size(); ++p)
        {
          const std::uint32_t g = owner[p];
          if (new_id[g] == std::numeric_limits<std::uint32_t>::max())
            {
              new_id[g] = std::uint32_t(map.grain_mineral.size());
              map.grain_mineral.push_back(targets.mineral[g]);
            }
          map.particle_grain[p] = new_id[g];
        }
      return map;
    }
  } // namespace

  GrainMap synthetic_grains(const Packing &packing, const TessellationParameters &P, TessellationReport *report)
  {
    if (P.minerals.empty())
      throw std::invalid_argument("synthetic_grains: no minerals");
    if (packing.size() == 0)
      throw std::invalid_argument("synthetic_grains: empty packing");
    SplitMix rng(P.seed);
    double fsum = 0;
    for (const auto &m : P.minerals)
      {
        if (!(m.fraction >= 0 && m.mean_size > 0 && m.spread >= 1))
          throw std::invalid_argument("synthetic_grains: mineral '" + m.name +
                                      "' needs fraction >= 0, mean size > 0, spread >= 1");
        fsum += m.fraction;
      }
    const GrainTargets targets = draw_grain_targets(P, fsum, packing.shape.area(), rng);
    std::vector<Eigen::Vector2d> seeds = random_seeds(packing.shape, targets.area.size(), rng);
    TessellationReport rep;
    const auto owner = fit_power_diagram(packing, P, targets, fsum, seeds, rng, rep);
    if (report)
      *report = rep;
    if (rep.worst_fraction_error > P.fraction_tolerance)
      throw std::runtime_error("synthetic grains: mineral fractions missed their targets by " +
                               std::to_string(rep.worst_fraction_error) + " after " + std::to_string(rep.iterations) +
                               " iterations");
    return compact_grains(P, owner, targets);
  }
} // namespace kolsky::grains
