#include <kolsky/analysis/crack_pattern.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace kolsky::analysis
{
  double disc_strip_area(double radius, double half_width, double half_length)
  {
    // Chord |x| < min(sqrt(R^2 - y^2), a): the flat a up to y* = sqrt(R^2 - a^2),
    // the circle beyond, whose integral is y sqrt(R^2 - y^2) + R^2 asin(y/R).
    const double R = radius, h = std::min(half_width, radius), a = std::min(half_length, radius);
    const double y_star = std::sqrt(R * R - a * a);
    const auto circle = [R](double y) { return y * std::sqrt(std::max(0.0, R * R - y * y)) + R * R * std::asin(y / R); };
    double upper_half = 2 * a * std::min(h, y_star);
    if (h > y_star)
      upper_half += circle(h) - circle(y_star);
    return 2 * upper_half;
  }

  namespace
  {
    /// {angle of the major axis from x in [0, 90] degrees, sqrt(lambda_max /
    /// lambda_min)} of the symmetric second-moment tensor [[sxx, sxy], [sxy, syy]].
    std::pair<double, double> principal_axis_of_moments(double sxx, double syy, double sxy)
    {
      const double mean = 0.5 * (sxx + syy), half_gap = std::hypot(0.5 * (sxx - syy), sxy);
      const double major = mean + half_gap, minor = mean - half_gap;
      // the major axis is at 0.5 atan2(2 sxy, sxx - syy) from x; folded into [0, 90]
      const double angle = std::abs(0.5 * std::atan2(2 * sxy, sxx - syy)) * 180.0 / M_PI;
      return {angle, minor > 0 ? std::sqrt(major / minor) : INFINITY};
    }

    /// {I_xx, I_yy} of the part |x| < a of a disc of radius R about its
    /// centre: with x = R sin(t), I_xx = R^4 / 4 (2 t - sin(4 t) / 2) and
    /// I_yy = 4 R^4 / 3 (3 t / 8 + sin(2 t) / 4 + sin(4 t) / 32), t = asin(a / R).
    std::pair<double, double> strip_second_moments(double radius, double half_length)
    {
      const double t = std::asin(std::min(1.0, half_length / radius)), r4 = std::pow(radius, 4);
      return {r4 / 4 * (2 * t - std::sin(4 * t) / 2),
              4 * r4 / 3 * (3 * t / 8 + std::sin(2 * t) / 4 + std::sin(4 * t) / 32)};
    }

    /// The upper median (the middle one of an odd count); reorders `values`.
    double upper_median(std::vector<double> &values)
    {
      std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
      return values[values.size() / 2];
    }
  } // namespace

  std::pair<double, std::size_t> median_of_earliest(const std::vector<double> &time, const std::vector<double> &value)
  {
    if (time.size() != value.size())
      throw std::invalid_argument("median_of_earliest: the time and value lists differ in length");
    if (time.empty())
      return {std::nan(""), 0};
    std::vector<std::size_t> order(time.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return time[a] < time[b]; });
    const std::size_t n = std::min(time.size(), std::max<std::size_t>(5, time.size() / 10));
    std::vector<double> earliest;
    for (std::size_t k = 0; k < n; ++k)
      earliest.push_back(value[order[k]]);
    return {upper_median(earliest), n};
  }

  std::pair<double, double> principal_axis(const std::vector<double> &x, const std::vector<double> &y)
  {
    if (x.size() != y.size())
      throw std::invalid_argument("principal_axis: the x and y lists differ in length");
    const std::size_t n = x.size();
    if (n < 3)
      return {std::nan(""), std::nan("")};
    double mx = 0, my = 0;
    for (std::size_t k = 0; k < n; ++k)
      mx += x[k], my += y[k];
    mx /= double(n), my /= double(n);
    double sxx = 0, syy = 0, sxy = 0;
    for (std::size_t k = 0; k < n; ++k)
      {
        const double dx = x[k] - mx, dy = y[k] - my;
        sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
      }
    return principal_axis_of_moments(sxx, syy, sxy);
  }

  SplittingPattern measure_splitting(const std::vector<CrackPoint> &cracks, const SplittingGeometry &g)
  {
    if (!(g.radius > 0) || !(g.face_x > 0) || g.face_x > g.radius || !(g.contact_depth >= 0) ||
        g.contact_depth >= g.face_x || !(g.band_half_width > 0))
      throw std::invalid_argument("measure_splitting: expected 0 < face_x <= radius, 0 <= contact_depth < face_x "
                                  "and a positive band half-width");
    SplittingPattern p;
    const double inner = g.face_x - g.contact_depth; // |x| < inner is outside the contact zones
    std::vector<double> outside_time, outside_x, outside_y;
    const CrackPoint *first = nullptr;
    std::size_t in_band = 0;
    for (const CrackPoint &c : cracks)
      {
        const bool in_zone = std::abs(c.x) >= inner;
        p.contact_zone_count += in_zone;
        if (c.shear)
          continue;
        ++p.tension_count;
        p.central_tension_count += std::hypot(c.x, c.y) < 0.5 * g.radius;
        if (!in_zone)
          {
            outside_time.push_back(c.time);
            outside_x.push_back(c.x);
            outside_y.push_back(c.y);
            in_band += std::abs(c.y) < g.band_half_width;
            if (!first || c.time < first->time)
              first = &c;
          }
      }
    p.axial_band_area_share = disc_strip_area(g.radius, g.band_half_width, inner) /
                              disc_strip_area(g.radius, g.radius, inner);
    const auto [ixx, iyy] = strip_second_moments(g.radius, inner);
    std::tie(p.uniform_axis_angle, p.uniform_axis_elongation) = principal_axis_of_moments(ixx, iyy, 0.0);
    if (!first)
      return p;
    p.axial_band_tension_share = double(in_band) / double(outside_time.size());
    p.initiation_found = true;
    p.initiation_time = first->time;
    p.initiation_x = first->x;
    p.initiation_y = first->y;
    std::vector<double> outside_abs_x(outside_x.size());
    std::transform(outside_x.begin(), outside_x.end(), outside_abs_x.begin(), [](double x) { return std::abs(x); });
    std::tie(p.early_median_abs_x, p.early_count) = median_of_earliest(outside_time, outside_abs_x);
    std::tie(p.axis_angle, p.axis_elongation) = principal_axis(outside_x, outside_y);
    return p;
  }

  MacroCrack measure_macro_crack(const std::vector<CrackPoint> &cracks, const std::vector<std::uint32_t> &first,
                                 const std::vector<std::uint32_t> &second,
                                 const std::vector<std::pair<std::uint32_t, std::uint32_t>> &intact_bonds,
                                 const std::vector<std::uint32_t> &fragment_of,
                                 const std::vector<double> &fragment_volume, unsigned band, double min_share)
  {
    if (first.size() != cracks.size() || second.size() != cracks.size())
      throw std::invalid_argument("measure_macro_crack: one particle pair is needed per crack");
    MacroCrack m;
    double total = 0;
    for (const double v : fragment_volume)
      total += v;
    if (fragment_volume.size() < 2 || !(fragment_volume[1] >= min_share * total))
      {
        m.why_not = "the disc did not split: its second-largest fragment holds less than " +
                    std::to_string(min_share) + " of its volume";
        return m;
      }

    // The original bond graph, and each particle's hops from either half
    // (counted up to band + 1: farther is "far").
    const std::size_t n = fragment_of.size();
    std::vector<std::vector<std::uint32_t>> neighbours(n);
    const auto link = [&](std::uint32_t a, std::uint32_t b) {
      if (a < n && b < n)
        neighbours[a].push_back(b), neighbours[b].push_back(a);
    };
    for (const auto &[a, b] : intact_bonds)
      link(a, b);
    for (std::size_t k = 0; k < cracks.size(); ++k)
      link(first[k], second[k]);
    const unsigned far = band + 1;
    const auto hops_from = [&](std::uint32_t fragment) {
      std::vector<unsigned> hops(n, far);
      std::vector<std::uint32_t> front;
      for (std::uint32_t p = 0; p < n; ++p)
        if (fragment_of[p] == fragment)
          hops[p] = 0, front.push_back(p);
      for (unsigned h = 1; h < far && !front.empty(); ++h)
        {
          std::vector<std::uint32_t> next;
          for (const std::uint32_t p : front)
            for (const std::uint32_t q : neighbours[p])
              if (hops[q] > h)
                hops[q] = h, next.push_back(q);
          front.swap(next);
        }
      return hops;
    };
    const auto h0 = hops_from(0), h1 = hops_from(1);

    std::vector<double> time, abs_x, abs_y;
    std::size_t tension = 0;
    const CrackPoint *earliest = nullptr;
    for (std::size_t k = 0; k < cracks.size(); ++k)
      {
        const std::uint32_t a = first[k], b = second[k];
        // One end on each side: a crack inside either half is a branch, and
        // one whose both ends sit beside the same half is not between them.
        if (a >= n || b >= n || fragment_of[a] == fragment_of[b] || std::min(h0[a] + h1[b], h1[a] + h0[b]) > band)
          continue;
        const CrackPoint &c = cracks[k];
        m.members.push_back(k);
        time.push_back(c.time);
        abs_x.push_back(std::abs(c.x));
        abs_y.push_back(std::abs(c.y));
        tension += !c.shear;
        if (!earliest || c.time < earliest->time)
          earliest = &c;
      }
    if (!earliest)
      {
        m.why_not = "no broken bond lies between the two largest fragments";
        return m;
      }
    m.found = true;
    m.count = time.size();
    m.tension_share = double(tension) / double(m.count);
    m.first_time = earliest->time;
    m.first_x = earliest->x;
    m.first_y = earliest->y;
    std::tie(m.nucleation_median_abs_x, m.nucleation_count) = median_of_earliest(time, abs_x);
    m.median_abs_y = upper_median(abs_y);
    return m;
  }
} // namespace kolsky::analysis
