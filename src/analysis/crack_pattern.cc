#include <kolsky/analysis/crack_pattern.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

  SplittingPattern measure_splitting(const std::vector<CrackPoint> &cracks, const SplittingGeometry &g)
  {
    if (!(g.radius > 0) || !(g.face_x > 0) || g.face_x > g.radius || !(g.contact_depth >= 0) ||
        g.contact_depth >= g.face_x || !(g.band_half_width > 0))
      throw std::invalid_argument("measure_splitting: expected 0 < face_x <= radius, 0 <= contact_depth < face_x "
                                  "and a positive band half-width");
    SplittingPattern p;
    const double inner = g.face_x - g.contact_depth; // |x| < inner is outside the contact zones
    std::vector<const CrackPoint *> outside;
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
            outside.push_back(&c);
            in_band += std::abs(c.y) < g.band_half_width;
          }
      }
    p.axial_band_area_share = disc_strip_area(g.radius, g.band_half_width, inner) /
                              disc_strip_area(g.radius, g.radius, inner);
    if (outside.empty())
      return p;
    p.axial_band_tension_share = double(in_band) / double(outside.size());
    std::stable_sort(outside.begin(), outside.end(), [](auto a, auto b) { return a->time < b->time; });
    p.initiation_found = true;
    p.initiation_time = outside.front()->time;
    p.initiation_x = outside.front()->x;
    p.initiation_y = outside.front()->y;
    p.early_count = std::min(outside.size(), std::max<std::size_t>(5, outside.size() / 10));
    std::vector<double> abs_x;
    for (std::size_t k = 0; k < p.early_count; ++k)
      abs_x.push_back(std::abs(outside[k]->x));
    std::nth_element(abs_x.begin(), abs_x.begin() + abs_x.size() / 2, abs_x.end());
    p.early_median_abs_x = abs_x[abs_x.size() / 2];
    return p;
  }
} // namespace kolsky::analysis
