#include <kolsky/grains/grains.h>
#include <kolsky/grains/random.h>

#include <algorithm>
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
    /// Seeds binned on a square grid, for nearest-power-centre queries.
    struct SeedGrid
    {
      double origin, cell;
      int n;
      std::vector<std::vector<std::uint32_t>> bins;

      SeedGrid(double half, double cell_size)
        : origin(-half), cell(cell_size), n(std::max(1, int(std::ceil(2 * half / cell_size))))
        , bins(std::size_t(n) * n)
      {}
      int index(double v) const { return std::clamp(int((v - origin) / cell), 0, n - 1); }
      void fill(const std::vector<Eigen::Vector2d> &seeds)
      {
        for (auto &b : bins)
          b.clear();
        for (std::uint32_t i = 0; i < seeds.size(); ++i)
          bins[std::size_t(index(seeds[i].y())) * n + index(seeds[i].x())].push_back(i);
      }
      /// argmin |x - s|^2 - w over seeds; w >= 0 and w <= w_max. Rings of
      /// bins are searched outwards until no farther seed can win.
      std::uint32_t nearest(const Eigen::Vector2d &x, const std::vector<Eigen::Vector2d> &seeds,
                            const std::vector<double> &w, double w_max) const
      {
        const int cx = index(x.x()), cy = index(x.y());
        double best        = std::numeric_limits<double>::infinity();
        std::uint32_t arg  = 0;
        for (int k = 0; k <= n; ++k)
          {
            const double reach = (k - 1) * cell;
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
                      for (const std::uint32_t i : bins[std::size_t(y) * n + xx])
                        {
                          const double v = (x - seeds[i]).squaredNorm() - w[i];
                          if (v < best)
                            best = v, arg = i;
                        }
                    if (k == 0)
                      break;
                  }
              }
          }
        return arg;
      }
    };
  } // namespace

  GrainMap synthetic_grains(const Packing &packing, const TessellationParameters &P, TessellationReport *report)
  {
    if (P.minerals.empty())
      throw std::invalid_argument("synthetic_grains: no minerals");
    if (packing.size() == 0)
      throw std::invalid_argument("synthetic_grains: empty packing");
    SplitMix rng(P.seed);
    const std::size_t M = P.minerals.size();
    double fsum         = 0;
    for (const auto &m : P.minerals)
      {
        if (!(m.fraction >= 0 && m.mean_size > 0 && m.spread >= 1))
          throw std::invalid_argument("synthetic_grains: mineral '" + m.name +
                                      "' needs fraction >= 0, mean size > 0, spread >= 1");
        fsum += m.fraction;
      }
    const double A = packing.shape.area();

    // Target grains: diameters uniform in [d_min, d_max] with the given mean.
    std::vector<double> target_area;
    std::vector<std::uint32_t> grain_mineral;
    for (std::size_t m = 0; m < M; ++m)
      {
        const auto &T = P.minerals[m];
        const double Am = T.fraction / fsum * A;
        if (Am <= 0)
          continue;
        const double dmin = 2 * T.mean_size / (1 + T.spread), dmax = T.spread * dmin;
        double cum = 0;
        const std::size_t first = target_area.size();
        while (true)
          {
            const double d = rng.uniform(dmin, dmax), a = M_PI * d * d / 4;
            if (target_area.size() > first && cum + 0.5 * a > Am)
              break;
            target_area.push_back(a);
            grain_mineral.push_back(std::uint32_t(m));
            cum += a;
          }
        for (std::size_t g = first; g < target_area.size(); ++g)
          target_area[g] *= Am / cum;
      }
    const std::size_t G = target_area.size();

    // Random seeds inside the shape, minerals interleaved at random.
    const Eigen::Vector2d half = packing.shape.half_extent();
    std::vector<Eigen::Vector2d> seeds(G);
    for (auto &s : seeds)
      do
        s = Eigen::Vector2d(rng.uniform(-half.x(), half.x()), rng.uniform(-half.y(), half.y()));
      while (!packing.shape.holds(s, 0));
    std::vector<double> w(G, 0.0);
    for (std::size_t g = 0; g < G; ++g)
      w[g] = target_area[g] / M_PI; // a cell's weight like its squared radius

    const std::size_t N = packing.size();
    std::vector<double> pa(N);
    double total = 0;
    for (std::size_t p = 0; p < N; ++p)
      total += (pa[p] = M_PI * packing.radii[p] * packing.radii[p]);
    const double to_cell = A / total; // particle area -> share of the specimen

    double mean_target = A / double(G);
    SeedGrid grid(half.norm() + 1e-9, std::sqrt(mean_target));
    std::vector<std::uint32_t> owner(N);
    std::vector<double> cell_area(G);
    std::vector<Eigen::Vector2d> centroid(G);
    std::vector<double> fraction(M);
    TessellationReport rep;
    unsigned it = 0;
    for (; it < P.max_iterations; ++it)
      {
        const double wmin = *std::min_element(w.begin(), w.end());
        for (double &v : w)
          v -= wmin;
        const double wmax = *std::max_element(w.begin(), w.end());
        grid.fill(seeds);
        std::fill(cell_area.begin(), cell_area.end(), 0.0);
        std::fill(centroid.begin(), centroid.end(), Eigen::Vector2d::Zero());
        for (std::size_t p = 0; p < N; ++p)
          {
            const std::uint32_t g = grid.nearest(packing.centres[p], seeds, w, wmax);
            owner[p] = g;
            cell_area[g] += pa[p] * to_cell;
            centroid[g] += pa[p] * to_cell * packing.centres[p];
          }
        std::fill(fraction.begin(), fraction.end(), 0.0);
        double area_error = 0;
        for (std::size_t g = 0; g < G; ++g)
          {
            fraction[grain_mineral[g]] += cell_area[g] / A;
            area_error += std::abs(cell_area[g] - target_area[g]);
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
            w[g] += 0.8 * 2 * (target_area[g] - cell_area[g]) / M_PI;
          }
      }
    rep.iterations = it;
    if (report)
      *report = rep;
    if (rep.worst_fraction_error > P.fraction_tolerance)
      throw std::runtime_error("synthetic grains: mineral fractions missed their targets by " +
                               std::to_string(rep.worst_fraction_error) + " after " + std::to_string(it) +
                               " iterations");

    // Compact the grain ids to the cells that hold particles.
    std::vector<std::uint32_t> new_id(G, std::numeric_limits<std::uint32_t>::max());
    GrainMap map;
    for (const auto &m : P.minerals)
      map.minerals.push_back(m.name);
    map.particle_grain.resize(N);
    for (std::size_t p = 0; p < N; ++p)
      {
        const std::uint32_t g = owner[p];
        if (new_id[g] == std::numeric_limits<std::uint32_t>::max())
          {
            new_id[g] = std::uint32_t(map.grain_mineral.size());
            map.grain_mineral.push_back(grain_mineral[g]);
          }
        map.particle_grain[p] = new_id[g];
      }
    return map;
  }
} // namespace kolsky::grains
