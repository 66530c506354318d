#include <kolsky/dem/contact_law.h>
#include <kolsky/grains/packing.h>
#include <kolsky/grains/random.h>


#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>

namespace kolsky::grains
{
  SpecimenShape SpecimenShape::flattened(double radius, double loading_angle_deg)
  {
    SpecimenShape s;
    s.kind   = Kind::flattened_disc;
    s.radius = radius;
    s.flat_x = radius * std::cos(0.5 * loading_angle_deg * M_PI / 180);
    return s;
  }

  double SpecimenShape::area() const
  {
    switch (kind)
      {
        case Kind::disc:
          return M_PI * radius * radius;
        case Kind::rectangle:
          return width * height;
        case Kind::flattened_disc:
          {
            // Less two circular segments of half-angle alpha, R^2 (alpha - sin alpha cos alpha) each.
            const double alpha = std::acos(std::clamp(flat_x / radius, -1.0, 1.0));
            return M_PI * radius * radius - 2 * radius * radius * (alpha - std::sin(alpha) * std::cos(alpha));
          }
      }
    return 0;
  }

  bool SpecimenShape::holds(const Eigen::Vector2d &p, double r) const
  {
    switch (kind)
      {
        case Kind::disc:
          return p.norm() + r <= radius;
        case Kind::rectangle:
          return std::abs(p.x()) + r <= 0.5 * width && std::abs(p.y()) + r <= 0.5 * height;
        case Kind::flattened_disc:
          return p.norm() + r <= radius && std::abs(p.x()) + r <= flat_x;
      }
    return false;
  }

  Eigen::Vector2d SpecimenShape::half_extent() const
  {
    switch (kind)
      {
        case Kind::disc:
          return {radius, radius};
        case Kind::rectangle:
          return {0.5 * width, 0.5 * height};
        case Kind::flattened_disc:
          return {flat_x, radius};
      }
    return {0, 0};
  }

  namespace
  {
    double gauss_pdf(double x, double m, double s)
    {
      const double z = (x - m) / s;
      return std::exp(-0.5 * z * z);
    }

    /// Simpson's rule moment of the truncated Gaussian.
    double truncated_moment(const RadiusDistribution &d, int power)
    {
      const int n = 2000;
      const double h = (d.r_max - d.r_min) / n;
      double num = 0, den = 0;
      for (int i = 0; i <= n; ++i)
        {
          const double x = d.r_min + i * h;
          const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
          const double f = gauss_pdf(x, d.mean, d.std);
          num += w * f * std::pow(x, power);
          den += w * f;
        }
      return num / den;
    }

    /// Uniform bins of a square region; cell size at least the largest
    /// interaction distance, so a 3x3 block finds every neighbour.
    class CellGrid
    {
    public:
      CellGrid(double half_width, double cell)
        : origin_(-half_width), cell_(cell), n_(std::max(1, int(std::ceil(2 * half_width / cell))))
        , cells_(std::size_t(n_) * n_)
      {}
      int index(double v) const { return std::clamp(int((v - origin_) / cell_), 0, n_ - 1); }
      void insert(std::uint32_t id, const Eigen::Vector2d &p)
      {
        cells_[std::size_t(index(p.y())) * n_ + index(p.x())].push_back(id);
      }
      template <typename F>
      void for_neighbours(const Eigen::Vector2d &p, F &&f) const
      {
        const int cx = index(p.x()), cy = index(p.y());
        for (int y = std::max(0, cy - 1); y <= std::min(n_ - 1, cy + 1); ++y)
          for (int x = std::max(0, cx - 1); x <= std::min(n_ - 1, cx + 1); ++x)
            for (const std::uint32_t id : cells_[std::size_t(y) * n_ + x])
              f(id);
      }

    private:
      double origin_, cell_;
      int n_;
      std::vector<std::vector<std::uint32_t>> cells_;
    };

    /// Both positions of a disc whose centre lies at distance da from a and
    /// dq from q (tangency to two circles).
    bool circle_circle(const Eigen::Vector2d &a, double da, const Eigen::Vector2d &q, double dq,
                       Eigen::Vector2d out[2])
    {
      const Eigen::Vector2d aq = q - a;
      const double d = aq.norm();
      if (d == 0 || d > da + dq || d < std::abs(da - dq))
        return false;
      const double x = (d * d + da * da - dq * dq) / (2 * d);
      const double h = std::sqrt(std::max(0.0, da * da - x * x));
      const Eigen::Vector2d u = aq / d, n(-u.y(), u.x());
      out[0] = a + x * u + h * n, out[1] = a + x * u - h * n;
      return true;
    }

    /// Positions of a disc of radius rho touching disc (a, ra) and the
    /// shape's boundary from inside.
    std::vector<Eigen::Vector2d> wall_positions(const SpecimenShape &shape, const Eigen::Vector2d &a, double ra,
                                                double rho)
    {
      std::vector<Eigen::Vector2d> out;
      Eigen::Vector2d cand[2];
      if (shape.is_disc_like())
        {
          if (circle_circle(a, ra + rho, Eigen::Vector2d::Zero(), shape.radius * (1 - 1e-12) - rho, cand))
            out.assign(cand, cand + 2);
          if (shape.kind == SpecimenShape::Kind::disc)
            return out;
        }
      // Straight walls: the rectangle's four, the flattened disc's two flats
      // (the callers drop positions outside the arcs).
      const bool flats_only = shape.kind == SpecimenShape::Kind::flattened_disc;
      for (int axis = 0; axis < (flats_only ? 1 : 2); ++axis)
        for (const double side : {-1.0, 1.0})
          {
            const double half = flats_only ? shape.flat_x : 0.5 * (axis == 0 ? shape.width : shape.height);
            const double wall = side * (half * (1 - 1e-12) - rho);
            const double off  = wall - a(axis);
            const double da   = ra + rho;
            if (std::abs(off) > da)
              continue;
            const double along = std::sqrt(da * da - off * off);
            for (const double sgn : {-1.0, 1.0})
              {
                Eigen::Vector2d p = a;
                p(axis) = wall;
                p(1 - axis) += sgn * along;
                out.push_back(p);
              }
          }
      return out;
    }

    double sample_radius(const RadiusDistribution &d, SplitMix &rng)
    {
      for (int attempt = 0; attempt < 100000; ++attempt)
        {
          const double r = d.mean + d.std * rng.normal();
          if (r >= d.r_min && r <= d.r_max)
            return r;
        }
      throw std::runtime_error("radius distribution puts almost no mass inside [r_min, r_max]");
    }
  } // namespace

  double RadiusDistribution::truncated_mean() const { return truncated_moment(*this, 1); }
  double RadiusDistribution::truncated_mean_square() const { return truncated_moment(*this, 2); }

  Packing build_packing(const PackingParameters &P)
  {
    const RadiusDistribution &D = P.radii;
    if (!(D.r_min > 0 && D.r_max >= D.r_min && D.std > 0))
      throw std::invalid_argument("build_packing: need 0 < r_min <= r_max and std > 0");
    SplitMix rng(P.seed);

    // Grow a little beyond the shape so that the cut leaves a full boundary layer.
    // Growth order: by distance from the centre for a disc, and for a
    // rectangle by the scaled norm max(|x|/hx, |y|/hy) hmax, so that the front
    // is a rectangle like the specimen and meets all four walls together. A
    // front grows its own fabric along its direction of travel; this way half
    // the area grows along x and half along y, and the biases cancel (a round
    // front in a rectangle would, once it touched the long walls, grow along x
    // only).
    const Eigen::Vector2d hext = P.shape.half_extent();
    const double hmax          = hext.maxCoeff();
    const bool round = P.shape.is_disc_like();
    const Eigen::Vector2d origin = P.front_origin;
    auto depth = [&](const Eigen::Vector2d &q) {
      const Eigen::Vector2d d = q - origin;
      if (round)
        return d.norm();
      return std::max(std::abs(d.x()) / hext.x(), std::abs(d.y()) / hext.y()) * hmax;
    };
    // The front must pass the whole shape, however far from its start.
    const double limit = (round ? P.shape.radius : hmax) + 2 * D.r_max * (round ? 1.0 : hmax / hext.minCoeff()) +
                         (round ? origin.norm() : origin.cwiseAbs().cwiseQuotient(hext).maxCoeff() * hmax);
    const double half  = limit + origin.cwiseAbs().maxCoeff() + 4 * D.r_max;
    CellGrid grid(half, 2 * D.r_max);

    std::vector<Eigen::Vector2d> c;
    std::vector<double> r;
    std::vector<std::uint32_t> next, prev;
    std::vector<char> in_front;
    std::vector<unsigned char> failures;
    const double expected = M_PI * half * half * 4 / (M_PI * D.truncated_mean_square()) * 0.95;
    c.reserve(std::size_t(expected));
    r.reserve(std::size_t(expected));

    auto add = [&](const Eigen::Vector2d &p, double radius) {
      const auto id = std::uint32_t(r.size());
      c.push_back(p);
      r.push_back(radius);
      next.push_back(id);
      prev.push_back(id);
      in_front.push_back(1);
      failures.push_back(0);
      grid.insert(id, p);
      return id;
    };

    // A boundary layer first: discs along the wall, each touching the wall
    // and the one before. The front grows out to meet it, so the specimen's
    // edge is as dense as a wall row can be instead of the ragged layer a cut
    // would leave. These discs never join the front.
    auto wall_disc = [&](const Eigen::Vector2d &p, double rho) {
      const auto id = add(p, rho);
      in_front[id] = 0;
      return id;
    };
    if (P.boundary_layer && P.shape.kind == SpecimenShape::Kind::disc)
      {
        const double R = P.shape.radius * (1 - 1e-12); // inside despite rounding
        double theta = 0, first_r = sample_radius(D, rng), prev_r = first_r;
        wall_disc(Eigen::Vector2d(R - first_r, 0), first_r);
        auto step = [&](double ri, double rj) {
          const double a = R - ri, b = R - rj, d = ri + rj;
          return std::acos(std::clamp((a * a + b * b - d * d) / (2 * a * b), -1.0, 1.0));
        };
        while (true)
          {
            double rn = sample_radius(D, rng);
            double next_theta = theta + step(prev_r, rn);
            if (next_theta + step(rn, first_r) > 2 * M_PI)
              {
                rn         = D.r_min;
                next_theta = theta + step(prev_r, rn);
                if (next_theta + step(rn, first_r) > 2 * M_PI)
                  break;
              }
            theta = next_theta;
            wall_disc((R - rn) * Eigen::Vector2d(std::cos(theta), std::sin(theta)), rn);
            prev_r = rn;
          }
      }
    else if (P.boundary_layer && P.shape.kind == SpecimenShape::Kind::flattened_disc)
      {
        // The same row, walked counter-clockwise from the top of the arc
        // (where the gap that closes the row is away from the loaded flats):
        // each disc touches the one before and the outline (arc or flat), at
        // the smallest angular advance that keeps it inside, so at a corner
        // the row turns from arc to flat without standing out.
        auto angle_of = [](const Eigen::Vector2d &q) { return std::atan2(q.y(), q.x()); };
        auto clear = [&](const Eigen::Vector2d &q, double rho) {
          bool ok = true;
          grid.for_neighbours(q, [&](std::uint32_t j) {
            if ((c[j] - q).norm() < r[j] + rho - 1e-12 * D.r_min)
              ok = false;
          });
          return ok;
        };
        const double r0 = sample_radius(D, rng);
        std::uint32_t last = wall_disc(Eigen::Vector2d(0, P.shape.radius * (1 - 1e-12) - r0), r0);
        double travelled = 0; // angle swept from the first disc, rad
        double rn = sample_radius(D, rng);
        while (true)
          {
            bool placed = false;
            for (const double rho : {rn, D.r_min})
              {
                double best = INFINITY;
                Eigen::Vector2d best_q;
                for (const auto &q : wall_positions(P.shape, c[last], r[last], rho))
                  {
                    double advance = angle_of(q) - angle_of(c[last]);
                    if (advance <= -M_PI)
                      advance += 2 * M_PI;
                    if (advance > 0 && advance < best && P.shape.holds(q, rho * (1 - 1e-9)) && clear(q, rho))
                      best = advance, best_q = q;
                  }
                if (best < INFINITY && travelled + best < 2 * M_PI)
                  {
                    last = wall_disc(best_q, rho);
                    travelled += best;
                    placed = true;
                    if (rho == rn)
                      rn = sample_radius(D, rng);
                    break;
                  }
              }
            if (!placed)
              break;
          }
      }
    const std::uint32_t first_front = std::uint32_t(r.size());

    // Three mutually tangent discs, counter-clockwise, at the front origin: the first front.
    {
      const double r0 = sample_radius(D, rng), r1 = sample_radius(D, rng), r2 = sample_radius(D, rng);
      const Eigen::Vector2d a(0, 0), b(r0 + r1, 0);
      const double d = r0 + r1, da = r0 + r2, db = r1 + r2;
      const double x = (d * d + da * da - db * db) / (2 * d);
      const Eigen::Vector2d p2(x, std::sqrt(std::max(0.0, da * da - x * x)));
      const Eigen::Vector2d shift = origin - (a + b + p2) / 3;
      const auto i0 = add(a + shift, r0), i1 = add(b + shift, r1), i2 = add(p2 + shift, r2);
      next[i0] = i1, next[i1] = i2, next[i2] = i0;
      prev[i1] = i0, prev[i2] = i1, prev[i0] = i2;
    }

    using Entry = std::pair<double, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    for (std::uint32_t i = first_front; i < first_front + 3; ++i)
      queue.push({depth(c[i]), i});

    const double tol         = std::max(1e-9, P.placement_overlap) * D.r_min;
    const int search_steps   = 40;
    double pending_radius    = sample_radius(D, rng);
    std::size_t front_size   = 3;
    std::vector<std::uint32_t> overlapping;

    while (!queue.empty())
      {
        const auto [priority, a0] = queue.top();
        queue.pop();
        if (!in_front[a0])
          continue;
        if (priority > limit)
          break;
        std::uint32_t a = a0, b = next[a0];
        const double rn = pending_radius;
        bool placed = false;
        // The position of a disc of radius rho tangent to a and b on the
        // outside of the front, and the discs it would overlap.
        auto position = [&](std::uint32_t ia, std::uint32_t ib, double rho, Eigen::Vector2d &p) {
          const Eigen::Vector2d ab = c[ib] - c[ia];
          const double d = ab.norm(), da = r[ia] + rho, db = r[ib] + rho;
          const double x = (d * d + da * da - db * db) / (2 * d);
          const double h2 = da * da - x * x;
          if (h2 <= 0)
            return false;
          const Eigen::Vector2d u = ab / d, n(u.y(), -u.x()); // outside is to the right
          p = c[ia] + x * u + std::sqrt(h2) * n;
          return true;
        };
        auto collect = [&](const Eigen::Vector2d &p, double rho) {
          overlapping.clear();
          grid.for_neighbours(p, [&](std::uint32_t j) {
            if ((c[j] - p).squaredNorm() < (r[j] + rho - tol) * (r[j] + rho - tol))
              overlapping.push_back(j);
          });
          return overlapping.empty();
        };
        auto place = [&](std::uint32_t ia, std::uint32_t ib, const Eigen::Vector2d &p, double rho) {
          const auto id = add(p, rho);
          next[ia] = id, prev[id] = ia, next[id] = ib, prev[ib] = id;
          ++front_size;
          queue.push({depth(p), id});
          queue.push({depth(c[ia]), ia});
        };
        // Pair the front disc with its successor or its predecessor at random:
        // always pairing with the successor gives the growth a handedness
        // that shows as a tilted fabric wherever the front is not a full circle.
        if (rng.next() & 1)
          a = prev[a0], b = a0;
        for (int retry = 0; retry < 4 * search_steps && front_size >= 3; ++retry)
          {
            Eigen::Vector2d p;
            if (!position(a, b, rn, p))
              break;
            if (!P.shape.holds(p, rn))
              {
                // The front has reached the boundary here: continue along the
                // wall with a disc touching a and the wall on the outer side of
                // the front, or close a for good.
                const Eigen::Vector2d ab = c[b] - c[a];
                const Eigen::Vector2d right(ab.y(), -ab.x());
                for (const double rho : {rn, D.r_min})
                  {
                    for (const auto &q : wall_positions(P.shape, c[a], r[a], rho))
                      if ((q - c[a]).dot(right) > 0 && P.shape.holds(q, rho) && collect(q, rho))
                        {
                          place(a, b, q, rho);
                          placed = true;
                          if (rho == rn)
                            pending_radius = sample_radius(D, rng);
                          break;
                        }
                    if (placed)
                      break;
                  }
                if (!placed)
                  failures[a0] = 4;
                break;
              }
            if (collect(p, rn))
              {
                place(a, b, p, rn);
                pending_radius = sample_radius(D, rng);
                placed = true;
                break;
              }
            // The drawn disc does not fit the pocket between a and b; a
            // smaller one may (down to r_min): take the largest that does, by
            // bisection, so that it touches a third disc and leaves no void.
            // The drawn radius stays pending for the next pocket.
            if (P.pocket_filling && rn > D.r_min)
              {
                Eigen::Vector2d q;
                if (position(a, b, D.r_min, q) && collect(q, D.r_min))
                  {
                    double lo = D.r_min, hi = rn;
                    for (int it = 0; it < 12; ++it)
                      {
                        const double mid = 0.5 * (lo + hi);
                        Eigen::Vector2d m;
                        if (position(a, b, mid, m) && collect(m, mid))
                          lo = mid, q = m;
                        else
                          hi = mid;
                      }
                    place(a, b, q, lo);
                    placed = true;
                    break;
                  }
                collect(p, rn);
              }
            // Find the nearest overlapped disc along the front on either side
            // and close the front over the discs between (they become interior).
            int best_steps = search_steps + 1;
            bool forward   = true;
            std::uint32_t hit = 0;
            auto overlaps = [&](std::uint32_t j) {
              return std::find(overlapping.begin(), overlapping.end(), j) != overlapping.end();
            };
            std::uint32_t f = next[b], g = prev[a];
            for (int k = 1; k <= search_steps && k < best_steps; ++k, f = next[f], g = prev[g])
              {
                if (f == a || g == b)
                  break;
                if (overlaps(f))
                  {
                    best_steps = k, forward = true, hit = f;
                    break;
                  }
                if (overlaps(g))
                  {
                    best_steps = k, forward = false, hit = g;
                    break;
                  }
              }
            if (best_steps > search_steps)
              break;
            if (forward)
              {
                for (std::uint32_t k = b; k != hit; k = next[k])
                  in_front[k] = 0, --front_size;
                next[a] = hit, prev[hit] = a;
                b = hit;
              }
            else
              {
                for (std::uint32_t k = a; k != hit; k = prev[k])
                  in_front[k] = 0, --front_size;
                next[hit] = b, prev[b] = hit;
                a = hit;
              }
          }
        if (!placed && in_front[a0] && failures[a0] < 4 && ++failures[a0] < 4)
          // A pinched front: try elsewhere first and come back later.
          queue.push({priority + 2 * D.r_max * failures[a0], a0});
        if (!placed && in_front[a] && a != a0)
          queue.push({depth(c[a]), a});
      }

    // Cut to the shape, then fill the pockets the front left behind and the
    // boundary layer the cut opened: every disc is tried against each of its
    // neighbours and against the wall, with a new disc tangent to both (two
    // closed-form positions each), first at a freshly drawn radius and then at
    // r_min; a candidate is kept when it overlaps nothing and lies inside.
    std::vector<char> keep(r.size(), 0);
    for (std::size_t i = 0; i < r.size(); ++i)
      keep[i] = P.shape.holds(c[i], r[i]);
    {
      CellGrid fill_grid(half, 2 * D.r_max);
      std::vector<std::uint32_t> alive;
      for (std::uint32_t i = 0; i < r.size(); ++i)
        if (keep[i])
          fill_grid.insert(i, c[i]), alive.push_back(i);
      auto fits = [&](const Eigen::Vector2d &p, double rn) {
        if (!P.shape.holds(p, rn))
          return false;
        bool ok = true;
        fill_grid.for_neighbours(p, [&](std::uint32_t j) {
          if (ok && (c[j] - p).squaredNorm() < (r[j] + rn - tol) * (r[j] + rn - tol))
            ok = false;
        });
        return ok;
      };
      auto insert = [&](const Eigen::Vector2d &p, double rn) {
        const auto id = std::uint32_t(r.size());
        c.push_back(p), r.push_back(rn), keep.push_back(1);
        fill_grid.insert(id, p);
        alive.push_back(id);
      };
      for (int pass = 0; pass < 2; ++pass)
        for (std::size_t k = 0; k < alive.size(); ++k)
          {
            const std::uint32_t i = alive[k];
            std::vector<std::uint32_t> near;
            fill_grid.for_neighbours(c[i], [&](std::uint32_t j) {
              if (j != i && (c[j] - c[i]).norm() < r[i] + r[j] + 2 * D.r_max)
                near.push_back(j);
            });
            const double radii_to_try[2] = {sample_radius(D, rng), D.r_min};
            for (const double rn : radii_to_try)
              {
                Eigen::Vector2d cand[2];
                for (const std::uint32_t j : near)
                  if (circle_circle(c[i], r[i] + rn, c[j], r[j] + rn, cand))
                    for (const auto &p : cand)
                      if (fits(p, rn))
                        insert(p, rn);
                // The wall: a disc touching disc i and the boundary from inside.
                for (const auto &p : wall_positions(P.shape, c[i], r[i], rn))
                  if (fits(p, rn))
                    insert(p, rn);
              }
          }
    }

    Packing packing;
    packing.shape = P.shape;
    for (std::size_t i = 0; i < r.size(); ++i)
      if (keep[i])
        {
          packing.centres.push_back(c[i]);
          packing.radii.push_back(r[i]);
        }

    // Relaxation: Gauss-Seidel sweeps of pairwise overlap removal on the
    // contact list: each overlapping pair is pushed apart along its normal by
    // its overlap, shared in inverse proportion to the particle areas (the
    // minimum of the linear-spring energy for that pair alone); a particle
    // that would leave the shape stays and its partner takes the whole push.
    double worst = 0;
    unsigned sweeps = 0;
    for (; sweeps < P.relaxation_sweeps; ++sweeps)
      {
        // Pairs a little apart too: a push in this sweep may close them.
        const auto contacts = find_contacts(packing, 0.1 * D.r_min);
        worst = 0;
        for (const auto &[i, j] : contacts)
          {
            Eigen::Vector2d &pi = packing.centres[i], &pj = packing.centres[j];
            const Eigen::Vector2d dij = pj - pi;
            const double dist = dij.norm();
            const double Ri = packing.radii[i], Rj = packing.radii[j];
            const double overlap = Ri + Rj - dist;
            if (overlap <= 0 || dist == 0)
              continue;
            worst = std::max(worst, overlap);
            const double wi = Rj * Rj / (Ri * Ri + Rj * Rj);
            const Eigen::Vector2d n = dij / dist;
            const Eigen::Vector2d qi = pi - wi * overlap * n, qj = pj + (1 - wi) * overlap * n;
            const bool move_i = P.shape.holds(qi, Ri), move_j = P.shape.holds(qj, Rj);
            if (move_i && move_j)
              pi = qi, pj = qj;
            else if (move_i || move_j)
              {
                // One is held by the wall: the other takes the whole overlap.
                const Eigen::Vector2d ri = pi - overlap * n, rj = pj + overlap * n;
                if (move_i && P.shape.holds(ri, Ri))
                  pi = ri;
                else if (move_j && P.shape.holds(rj, Rj))
                  pj = rj;
              }
          }
        if (worst <= P.overlap_tolerance * D.r_min)
          break;
      }
    packing.relaxation_sweeps = sweeps;
    return packing;
  }

  std::vector<std::pair<std::uint32_t, std::uint32_t>> find_contacts(const Packing &packing, double gap)
  {
    double rmax = 0;
    for (double v : packing.radii)
      rmax = std::max(rmax, v);
    const double half = packing.shape.half_extent().norm() + 4 * rmax + gap;
    CellGrid grid(half, 2 * rmax + std::max(0.0, gap));
    for (std::uint32_t i = 0; i < packing.size(); ++i)
      grid.insert(i, packing.centres[i]);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (std::uint32_t i = 0; i < packing.size(); ++i)
      grid.for_neighbours(packing.centres[i], [&](std::uint32_t j) {
        if (j <= i)
          return;
        const double reach = packing.radii[i] + packing.radii[j] + gap;
        if ((packing.centres[j] - packing.centres[i]).squaredNorm() <= reach * reach)
          out.emplace_back(i, j);
      });
    return out;
  }

  PackingStatistics packing_statistics(const Packing &packing, double gap, double modulus, double thickness)
  {
    PackingStatistics s;
    s.particles = packing.size();
    double area = 0;
    for (double v : packing.radii)
      area += M_PI * v * v;
    s.area_fraction = area / packing.shape.area();
    const auto contacts = find_contacts(packing, gap);
    s.contacts = contacts.size();
    s.coordination_number = s.particles ? 2.0 * contacts.size() / s.particles : 0.0;
    Eigen::Matrix2d F = Eigen::Matrix2d::Zero();
    for (const auto &[i, j] : contacts)
      {
        const Eigen::Vector2d dij = packing.centres[j] - packing.centres[i];
        const double dist = dij.norm();
        const Eigen::Vector2d n = dij / dist;
        F += n * n.transpose();
        const double R1 = packing.radii[i], R2 = packing.radii[j];
        const double overlap = R1 + R2 - dist;
        if (overlap > s.max_overlap)
          {
            s.max_overlap = overlap;
            s.max_overlap_force = dem::pfc_normal_stiffness(modulus, R1, R2, thickness) * overlap;
          }
      }
    if (!contacts.empty())
      {
        F /= double(contacts.size());
        // Closed-form eigen-decomposition of the symmetric 2x2 fabric tensor.
        const double m = 0.5 * (F(0, 0) + F(1, 1));
        const double q = std::hypot(0.5 * (F(0, 0) - F(1, 1)), F(0, 1));
        const double l1 = m + q, l2 = m - q;
        s.fabric_anisotropy = 2 * (l1 - l2) / (l1 + l2);
        double angle = 0.5 * std::atan2(2 * F(0, 1), F(0, 0) - F(1, 1)) * 180 / M_PI;
        if (angle < 0)
          angle += 180;
        s.fabric_major_angle_deg = angle;
      }
    return s;
  }
} // namespace kolsky::grains
