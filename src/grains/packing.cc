#include <kolsky/core/cell_grid.h>
#include <kolsky/core/interrupt.h>
#include <kolsky/dem/contact_law.h>
#include <kolsky/grains/packing.h>
#include <kolsky/grains/random.h>

#include <algorithm>
#include <utility>
#include <cmath>
#include <queue>
#include <stdexcept>

namespace kolsky::grains
{
  namespace
  {
    /// What a stop during the packing says it interrupted.
    constexpr const char *packing_activity = "packing the specimen";
  }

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

  namespace
  {
    /// The constructive stage of build_packing: a rim row along the wall (disc
    /// specimens), a front grown from three discs at the front origin, then the
    /// cut to the shape and a pass that fills the pockets left. The discs are
    /// kept in the order they are made, which (with the seed) fixes the packing.
    class AdvancingFront
    {
    public:
      explicit AdvancingFront(const PackingParameters &parameters)
        : P_(parameters), D_(parameters.radii), rng_(parameters.seed)
      {
        if (!(D_.r_min > 0 && D_.r_max >= D_.r_min && D_.std > 0))
          throw std::invalid_argument("build_packing: need 0 < r_min <= r_max and std > 0");
        choose_growth_order();
        grid_ = core::CellGrid::square(half_, 2 * D_.r_max);
        const double expected = M_PI * half_ * half_ * 4 / (M_PI * D_.truncated_mean_square()) * 0.95;
        c_.reserve(std::size_t(expected));
        r_.reserve(std::size_t(expected));
        tol_ = std::max(1e-9, P_.placement_overlap) * D_.r_min;
      }

      /// The discs inside the shape, in the order they were made.
      Packing run()
      {
        if (P_.boundary_layer && P_.shape.kind == SpecimenShape::Kind::disc)
          lay_disc_rim();
        else if (P_.boundary_layer && P_.shape.kind == SpecimenShape::Kind::flattened_disc)
          lay_flattened_rim();
        seed_front();
        grow_front();
        cut_to_shape();
        fill_pockets();
        Packing packing;
        packing.shape = P_.shape;
        for (std::size_t i = 0; i < r_.size(); ++i)
          if (keep_[i])
            {
              packing.centres.push_back(c_[i]);
              packing.radii.push_back(r_[i]);
            }
        return packing;
      }

    private:
      static constexpr int search_steps = 40; ///< front discs searched on each side for an overlap

      /// Grow a little beyond the shape so that the cut leaves a full boundary
      /// layer. Growth order: by distance from the centre for a disc, and for a
      /// rectangle by the scaled norm max(|x|/hx, |y|/hy) hmax, so that the front
      /// is a rectangle like the specimen and meets all four walls together. A
      /// front grows its own fabric along its direction of travel; this way half
      /// the area grows along x and half along y, and the biases cancel (a round
      /// front in a rectangle would, once it touched the long walls, grow along x
      /// only).
      void choose_growth_order()
      {
        hext_   = P_.shape.half_extent();
        hmax_   = hext_.maxCoeff();
        round_  = P_.shape.is_disc_like();
        origin_ = P_.front_origin;
        // The front must pass the whole shape, however far from its start.
        limit_ = (round_ ? P_.shape.radius : hmax_) + 2 * D_.r_max * (round_ ? 1.0 : hmax_ / hext_.minCoeff()) +
                 (round_ ? origin_.norm() : origin_.cwiseAbs().cwiseQuotient(hext_).maxCoeff() * hmax_);
        half_ = limit_ + origin_.cwiseAbs().maxCoeff() + 4 * D_.r_max;
      }

      double depth(const Eigen::Vector2d &q) const
      {
        const Eigen::Vector2d d = q - origin_;
        if (round_)
          return d.norm();
        return std::max(std::abs(d.x()) / hext_.x(), std::abs(d.y()) / hext_.y()) * hmax_;
      }

      double sample_radius() { return grains::sample_radius(D_, rng_); }

      std::uint32_t add(const Eigen::Vector2d &p, double radius)
      {
        const auto id = std::uint32_t(r_.size());
        c_.push_back(p);
        r_.push_back(radius);
        next_.push_back(id);
        prev_.push_back(id);
        in_front_.push_back(1);
        failures_.push_back(0);
        grid_.insert(id, p.x(), p.y());
        return id;
      }

      /// A disc of the rim row, which never joins the front.
      std::uint32_t add_wall_disc(const Eigen::Vector2d &p, double rho)
      {
        const auto id = add(p, rho);
        in_front_[id] = 0;
        return id;
      }

      /// A boundary layer first: discs along the wall, each touching the wall
      /// and the one before. The front grows out to meet it, so the specimen's
      /// edge is as dense as a wall row can be instead of the ragged layer a cut
      /// would leave.
      void lay_disc_rim()
      {
        const double R = P_.shape.radius * (1 - 1e-12); // inside despite rounding
        double theta = 0, first_r = sample_radius(), prev_r = first_r;
        add_wall_disc(Eigen::Vector2d(R - first_r, 0), first_r);
        auto step = [&](double ri, double rj) {
          const double a = R - ri, b = R - rj, d = ri + rj;
          return std::acos(std::clamp((a * a + b * b - d * d) / (2 * a * b), -1.0, 1.0));
        };
        while (true)
          {
            core::throw_if_stop_requested(packing_activity);
            double rn         = sample_radius();
            double next_theta = theta + step(prev_r, rn);
            if (next_theta + step(rn, first_r) > 2 * M_PI)
              {
                rn         = D_.r_min;
                next_theta = theta + step(prev_r, rn);
                if (next_theta + step(rn, first_r) > 2 * M_PI)
                  break;
              }
            theta = next_theta;
            add_wall_disc((R - rn) * Eigen::Vector2d(std::cos(theta), std::sin(theta)), rn);
            prev_r = rn;
          }
      }

      /// Whether a disc (q, rho) overlaps no disc made so far.
      bool clear_of_all(const Eigen::Vector2d &q, double rho) const
      {
        bool ok = true;
        grid_.for_each_near(q.x(), q.y(), [&](std::uint32_t j) {
          if ((c_[j] - q).norm() < r_[j] + rho - 1e-12 * D_.r_min)
            ok = false;
        });
        return ok;
      }

      /// The rim row of a flattened disc, walked counter-clockwise from the top
      /// of the arc (where the gap that closes the row is away from the loaded
      /// flats): each disc touches the one before and the outline (arc or flat),
      /// at the smallest angular advance that keeps it inside, so at a corner
      /// the row turns from arc to flat without standing out.
      void lay_flattened_rim()
      {
        auto angle_of = [](const Eigen::Vector2d &q) { return std::atan2(q.y(), q.x()); };
        const double r0    = sample_radius();
        std::uint32_t last = add_wall_disc(Eigen::Vector2d(0, P_.shape.radius * (1 - 1e-12) - r0), r0);
        double travelled   = 0; // angle swept from the first disc, rad
        double rn          = sample_radius();
        while (true)
          {
            core::throw_if_stop_requested(packing_activity);
            bool placed = false;
            for (const double rho : {rn, D_.r_min})
              {
                double best = INFINITY;
                Eigen::Vector2d best_q;
                for (const auto &q : wall_positions(P_.shape, c_[last], r_[last], rho))
                  {
                    double advance = angle_of(q) - angle_of(c_[last]);
                    if (advance <= -M_PI)
                      advance += 2 * M_PI;
                    if (advance > 0 && advance < best && P_.shape.holds(q, rho * (1 - 1e-9)) && clear_of_all(q, rho))
                      best = advance, best_q = q;
                  }
                if (best < INFINITY && travelled + best < 2 * M_PI)
                  {
                    last = add_wall_disc(best_q, rho);
                    travelled += best;
                    placed = true;
                    if (rho == rn)
                      rn = sample_radius();
                    break;
                  }
              }
            if (!placed)
              break;
          }
      }

      /// Three mutually tangent discs, counter-clockwise, at the front origin: the first front.
      void seed_front()
      {
        const auto first = std::uint32_t(r_.size());
        const double r0 = sample_radius(), r1 = sample_radius(), r2 = sample_radius();
        const Eigen::Vector2d a(0, 0), b(r0 + r1, 0);
        const double d = r0 + r1, da = r0 + r2, db = r1 + r2;
        const double x = (d * d + da * da - db * db) / (2 * d);
        const Eigen::Vector2d p2(x, std::sqrt(std::max(0.0, da * da - x * x)));
        const Eigen::Vector2d shift = origin_ - (a + b + p2) / 3;
        const auto i0 = add(a + shift, r0), i1 = add(b + shift, r1), i2 = add(p2 + shift, r2);
        next_[i0] = i1, next_[i1] = i2, next_[i2] = i0;
        prev_[i1] = i0, prev_[i2] = i1, prev_[i0] = i2;
        for (std::uint32_t i = first; i < first + 3; ++i)
          queue_.push({depth(c_[i]), i});
        pending_radius_ = sample_radius();
        front_size_     = 3;
      }

      /// Always at the front disc nearest the start, until the front has passed the shape.
      void grow_front()
      {
        while (!queue_.empty())
          {
            core::throw_if_stop_requested(packing_activity);
            const auto [priority, a0] = queue_.top();
            queue_.pop();
            if (!in_front_[a0])
              continue;
            if (priority > limit_)
              break;
            advance_front(a0, priority);
          }
      }

      /// One disc next to front disc a0, or the front closed or a0 put back.
      void advance_front(std::uint32_t a0, double priority)
      {
        std::uint32_t a = a0, b = next_[a0];
        const double rn = pending_radius_;
        bool placed     = false;
        // Pair the front disc with its successor or its predecessor at random:
        // always pairing with the successor gives the growth a handedness
        // that shows as a tilted fabric wherever the front is not a full circle.
        if (rng_.next() & 1)
          a = prev_[a0], b = a0;
        for (int retry = 0; retry < 4 * search_steps && front_size_ >= 3; ++retry)
          {
            Eigen::Vector2d p;
            if (!position(a, b, rn, p))
              break;
            if (!P_.shape.holds(p, rn))
              {
                placed = continue_along_wall(a, b, rn);
                if (!placed)
                  failures_[a0] = 4;
                break;
              }
            if (collect_overlapping(p, rn))
              {
                place(a, b, p, rn);
                pending_radius_ = sample_radius();
                placed          = true;
                break;
              }
            if (P_.pocket_filling && rn > D_.r_min)
              {
                if (fill_pocket(a, b, rn))
                  {
                    placed = true;
                    break;
                  }
                collect_overlapping(p, rn);
              }
            if (!close_front(a, b))
              break;
          }
        if (!placed && in_front_[a0] && failures_[a0] < 4 && ++failures_[a0] < 4)
          // A pinched front: try elsewhere first and come back later.
          queue_.push({priority + 2 * D_.r_max * failures_[a0], a0});
        if (!placed && in_front_[a] && a != a0)
          queue_.push({depth(c_[a]), a});
      }

      /// The position of a disc of radius rho tangent to ia and ib on the
      /// outside of the front.
      bool position(std::uint32_t ia, std::uint32_t ib, double rho, Eigen::Vector2d &p) const
      {
        const Eigen::Vector2d ab = c_[ib] - c_[ia];
        const double d = ab.norm(), da = r_[ia] + rho, db = r_[ib] + rho;
        const double x  = (d * d + da * da - db * db) / (2 * d);
        const double h2 = da * da - x * x;
        if (h2 <= 0)
          return false;
        const Eigen::Vector2d u = ab / d, n(u.y(), -u.x()); // outside is to the right
        p = c_[ia] + x * u + std::sqrt(h2) * n;
        return true;
      }

      /// The discs a disc (p, rho) would overlap (beyond the tolerance) into
      /// overlapping_; true when there are none.
      bool collect_overlapping(const Eigen::Vector2d &p, double rho)
      {
        overlapping_.clear();
        grid_.for_each_near(p.x(), p.y(), [&](std::uint32_t j) {
          if ((c_[j] - p).squaredNorm() < (r_[j] + rho - tol_) * (r_[j] + rho - tol_))
            overlapping_.push_back(j);
        });
        return overlapping_.empty();
      }

      /// A new front disc between ia and ib.
      void place(std::uint32_t ia, std::uint32_t ib, const Eigen::Vector2d &p, double rho)
      {
        const auto id = add(p, rho);
        next_[ia] = id, prev_[id] = ia, next_[id] = ib, prev_[ib] = id;
        ++front_size_;
        queue_.push({depth(p), id});
        queue_.push({depth(c_[ia]), ia});
      }

      /// The front has reached the boundary here: continue along the wall with
      /// a disc touching a and the wall on the outer side of the front (the
      /// drawn radius, else r_min). False when neither fits.
      bool continue_along_wall(std::uint32_t a, std::uint32_t b, double rn)
      {
        const Eigen::Vector2d ab = c_[b] - c_[a];
        const Eigen::Vector2d right(ab.y(), -ab.x());
        for (const double rho : {rn, D_.r_min})
          for (const auto &q : wall_positions(P_.shape, c_[a], r_[a], rho))
            if ((q - c_[a]).dot(right) > 0 && P_.shape.holds(q, rho) && collect_overlapping(q, rho))
              {
                place(a, b, q, rho);
                if (rho == rn)
                  pending_radius_ = sample_radius();
                return true;
              }
        return false;
      }

      /// The drawn disc does not fit the pocket between a and b; a smaller one
      /// may (down to r_min): take the largest that does, by bisection, so that
      /// it touches a third disc and leaves no void. The drawn radius stays
      /// pending for the next pocket.
      bool fill_pocket(std::uint32_t a, std::uint32_t b, double rn)
      {
        Eigen::Vector2d q;
        if (!(position(a, b, D_.r_min, q) && collect_overlapping(q, D_.r_min)))
          return false;
        double lo = D_.r_min, hi = rn;
        for (int it = 0; it < 12; ++it)
          {
            const double mid = 0.5 * (lo + hi);
            Eigen::Vector2d m;
            if (position(a, b, mid, m) && collect_overlapping(m, mid))
              lo = mid, q = m;
            else
              hi = mid;
          }
        place(a, b, q, lo);
        return true;
      }

      /// Finds the nearest disc of overlapping_ along the front on either side
      /// of the pair (a, b) and closes the front over the discs between (they
      /// become interior); a or b becomes that disc. False when none is within
      /// search_steps.
      bool close_front(std::uint32_t &a, std::uint32_t &b)
      {
        auto overlaps = [&](std::uint32_t j) {
          return std::find(overlapping_.begin(), overlapping_.end(), j) != overlapping_.end();
        };
        int best_steps    = search_steps + 1;
        bool forward      = true;
        std::uint32_t hit = 0;
        std::uint32_t f = next_[b], g = prev_[a];
        for (int k = 1; k <= search_steps && k < best_steps; ++k, f = next_[f], g = prev_[g])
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
          return false;
        if (forward)
          {
            for (std::uint32_t k = b; k != hit; k = next_[k])
              in_front_[k] = 0, --front_size_;
            next_[a] = hit, prev_[hit] = a;
            b = hit;
          }
        else
          {
            for (std::uint32_t k = a; k != hit; k = prev_[k])
              in_front_[k] = 0, --front_size_;
            next_[hit] = b, prev_[b] = hit;
            a = hit;
          }
        return true;
      }

      void cut_to_shape()
      {
        keep_.assign(r_.size(), 0);
        for (std::size_t i = 0; i < r_.size(); ++i)
          keep_[i] = P_.shape.holds(c_[i], r_[i]);
      }

      /// Fill the pockets the front left behind and the boundary layer the cut
      /// opened: every disc is tried against each of its neighbours and against
      /// the wall, with a new disc tangent to both (two closed-form positions
      /// each), first at a freshly drawn radius and then at r_min; a candidate
      /// is kept when it overlaps nothing and lies inside.
      void fill_pockets()
      {
        core::CellGrid fill_grid = core::CellGrid::square(half_, 2 * D_.r_max);
        std::vector<std::uint32_t> alive;
        for (std::uint32_t i = 0; i < r_.size(); ++i)
          if (keep_[i])
            fill_grid.insert(i, c_[i].x(), c_[i].y()), alive.push_back(i);
        auto fits = [&](const Eigen::Vector2d &p, double rn) {
          if (!P_.shape.holds(p, rn))
            return false;
          bool ok = true;
          fill_grid.for_each_near(p.x(), p.y(), [&](std::uint32_t j) {
            if (ok && (c_[j] - p).squaredNorm() < (r_[j] + rn - tol_) * (r_[j] + rn - tol_))
              ok = false;
          });
          return ok;
        };
        auto insert = [&](const Eigen::Vector2d &p, double rn) {
          const auto id = std::uint32_t(r_.size());
          c_.push_back(p), r_.push_back(rn), keep_.push_back(1);
          fill_grid.insert(id, p.x(), p.y());
          alive.push_back(id);
        };
        std::vector<std::uint32_t> near;
        for (int pass = 0; pass < 2; ++pass)
          for (std::size_t k = 0; k < alive.size(); ++k)
            {
              core::throw_if_stop_requested(packing_activity);
              const std::uint32_t i = alive[k];
              near.clear();
              fill_grid.for_each_near(c_[i].x(), c_[i].y(), [&](std::uint32_t j) {
                if (j != i && (c_[j] - c_[i]).norm() < r_[i] + r_[j] + 2 * D_.r_max)
                  near.push_back(j);
              });
              const double radii_to_try[2] = {sample_radius(), D_.r_min};
              for (const double rn : radii_to_try)
                {
                  Eigen::Vector2d cand[2];
                  for (const std::uint32_t j : near)
                    if (circle_circle(c_[i], r_[i] + rn, c_[j], r_[j] + rn, cand))
                      for (const auto &p : cand)
                        if (fits(p, rn))
                          insert(p, rn);
                  // The wall: a disc touching disc i and the boundary from inside.
                  for (const auto &p : wall_positions(P_.shape, c_[i], r_[i], rn))
                    if (fits(p, rn))
                      insert(p, rn);
                }
            }
      }

      const PackingParameters &P_;
      const RadiusDistribution &D_;
      SplitMix rng_;
      Eigen::Vector2d hext_, origin_;
      double hmax_ = 0, limit_ = 0, half_ = 0, tol_ = 0;
      bool round_ = true;
      core::CellGrid grid_;
      // The discs made so far, and the front as a doubly linked ring through them.
      std::vector<Eigen::Vector2d> c_;
      std::vector<double> r_;
      std::vector<std::uint32_t> next_, prev_;
      std::vector<char> in_front_, keep_;
      std::vector<unsigned char> failures_;
      using Entry = std::pair<double, std::uint32_t>;
      std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue_;
      double pending_radius_  = 0;
      std::size_t front_size_ = 0;
      std::vector<std::uint32_t> overlapping_;
    };

    /// Gauss-Seidel sweeps of pairwise overlap removal on the contact list:
    /// each overlapping pair is pushed apart along its normal by its overlap,
    /// shared in inverse proportion to the particle areas (the minimum of the
    /// linear-spring energy for that pair alone); a particle that would leave
    /// the shape stays and its partner takes the whole push. Returns the
    /// sweeps made.
    unsigned relax(Packing &packing, const PackingParameters &P)
    {
      const RadiusDistribution &D = P.radii;
      unsigned sweeps = 0;
      for (; sweeps < P.relaxation_sweeps; ++sweeps)
        {
          // Pairs a little apart too: a push in this sweep may close them.
          const auto contacts = find_contacts(packing, 0.1 * D.r_min);
          double worst        = 0;
          core::throw_if_stop_requested(packing_activity);
          for (const auto &[i, j] : contacts)
            {
              Eigen::Vector2d &pi = packing.centres[i], &pj = packing.centres[j];
              const Eigen::Vector2d dij = pj - pi;
              const double dist         = dij.norm();
              const double Ri = packing.radii[i], Rj = packing.radii[j];
              const double overlap = Ri + Rj - dist;
              if (overlap <= 0 || dist == 0)
                continue;
              worst = std::max(worst, overlap);
              const double wi = Rj * Rj / (Ri * Ri + Rj * Rj);
              const Eigen::Vector2d n  = dij / dist;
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
      return sweeps;
    }
  } // namespace

  Packing build_packing(const PackingParameters &parameters)
  {
    Packing packing           = AdvancingFront(parameters).run();
    packing.relaxation_sweeps = relax(packing, parameters);
    return packing;
  }

  std::vector<std::pair<std::uint32_t, std::uint32_t>> find_contacts(const Packing &packing, double gap)
  {
    double rmax = 0;
    for (double v : packing.radii)
      rmax = std::max(rmax, v);
    const double half = packing.shape.half_extent().norm() + 4 * rmax + gap;
    auto grid = core::CellGrid::square(half, 2 * rmax + std::max(0.0, gap));
    grid.build(packing.size(), [&](std::size_t i) {
      return std::pair(packing.centres[i].x(), packing.centres[i].y());
    });
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (std::uint32_t i = 0; i < packing.size(); ++i)
      {
        core::throw_if_stop_requested(packing_activity);
        grid.for_each_near(packing.centres[i].x(), packing.centres[i].y(), [&](std::uint32_t j) {
          if (j <= i)
            return;
          const double reach = packing.radii[i] + packing.radii[j] + gap;
          if ((packing.centres[j] - packing.centres[i]).squaredNorm() <= reach * reach)
            out.emplace_back(i, j);
        });
      }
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
