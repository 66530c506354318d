#include <kolsky/analysis/disc_elasticity.h>

#include <cmath>
#include <stdexcept>

namespace kolsky::analysis
{
  namespace
  {
    std::array<double, 3> point_loaded_disc_stress(double x, double y, double diameter)
    {
      // Load along x at (+-R, 0): the textbook field with the axes swapped.
      // In units of P / (pi t) first.
      const double R = 0.5 * diameter;
      const double u1 = R - x, u2 = R + x; // distances to the loads along the load line
      const double d1_sq = u1 * u1 + y * y, d2_sq = u2 * u2 + y * y; // squared distances to the loads
      const double d1_4 = d1_sq * d1_sq, d2_4 = d2_sq * d2_sq;
      const double sxx = -2 * (u1 * u1 * u1 / d1_4 + u2 * u2 * u2 / d2_4 - 1 / (2 * R));
      const double syy = -2 * (u1 * y * y / d1_4 + u2 * y * y / d2_4 - 1 / (2 * R));
      const double sxy = 2 * (u1 * u1 * y / d1_4 - u2 * u2 * y / d2_4);
      // sigma_t = 2 P / (pi D t) = P / (pi R t): divide the P / (pi t) units by 1 / R.
      return {{sxx * R, syy * R, sxy * R}};
    }
  } // namespace

  std::array<double, 3> disc_stress(double x, double y, double diameter, double half_angle)
  {
    if (!(half_angle >= 0) || !(half_angle < 0.5 * M_PI))
      throw std::invalid_argument("disc_stress: the loaded half-angle must lie in [0, pi/2)");
    if (half_angle == 0)
      return point_loaded_disc_stress(x, y, diameter);
    // The pressure p on the arcs is P / (2 R t sin alpha); the diametral pair
    // at angle phi carries p R t dphi = P dphi / (2 sin alpha). Midpoint rule
    // over phi: the integrand is smooth away from the arcs themselves.
    const int n = 96;
    const double dphi = 2 * half_angle / n, weight = dphi / (2 * std::sin(half_angle));
    std::array<double, 3> total{{0, 0, 0}};
    for (int k = 0; k < n; ++k)
      {
        const double phi = -half_angle + (k + 0.5) * dphi, c = std::cos(phi), s = std::sin(phi);
        const auto l = point_loaded_disc_stress(c * x + s * y, -s * x + c * y, diameter);
        total[0] += weight * (c * c * l[0] - 2 * c * s * l[2] + s * s * l[1]);
        total[1] += weight * (s * s * l[0] + 2 * c * s * l[2] + c * c * l[1]);
        total[2] += weight * (c * s * (l[0] - l[1]) + (c * c - s * s) * l[2]);
      }
    return total;
  }

  std::array<double, 2> gauge_stress_ratios(double x, double y, double radius, double diameter, double half_angle)
  {
    if (!(diameter > 0) || !(radius > 0) || std::hypot(x, y) + radius >= 0.5 * diameter)
      throw std::invalid_argument("gauge_stress_ratios: the gauge circle must lie inside the disc");
    // Midpoint rule in polar coordinates about the gauge centre: the field is
    // smooth inside the disc, so 200 x 256 points are ample.
    const int nr = 200, nt = 256;
    double area = 0, mean_xx = 0, mean_yy = 0;
    for (int i = 0; i < nr; ++i)
      {
        const double rho = (i + 0.5) * radius / nr;
        for (int j = 0; j < nt; ++j)
          {
            const double phi = (j + 0.5) * 2 * M_PI / nt;
            const auto s = disc_stress(x + rho * std::cos(phi), y + rho * std::sin(phi), diameter, half_angle);
            mean_xx += s[0] * rho, mean_yy += s[1] * rho, area += rho;
          }
      }
    return {{mean_yy / area, -mean_xx / area}};
  }

  DiscElasticity fit_disc_elasticity(const std::vector<double> &sigma, const std::vector<double> &eps_xx,
                                     const std::vector<double> &eps_yy, std::array<double, 2> ratios)
  {
    if (sigma.size() != eps_xx.size() || sigma.size() != eps_yy.size())
      throw std::invalid_argument("fit_disc_elasticity: the stress and strain series differ in length");
    const double p = ratios[0], q = ratios[1];
    DiscElasticity r;
    r.samples = sigma.size();
    if (r.samples < 5)
      {
        r.why_not = "fewer than five samples in the fitting window";
        return r;
      }
    double ss = 0, sy = 0, sx = 0;
    for (std::size_t i = 0; i < sigma.size(); ++i)
      ss += sigma[i] * sigma[i], sy += sigma[i] * eps_yy[i], sx -= sigma[i] * eps_xx[i];
    const double a = sy / ss, b = sx / ss, det = b * q - a * p;
    if (!(det > 0) || !(q > std::abs(p)))
      {
        r.why_not = "the gauge's strains do not fit an elastic disc (b q - a p <= 0)";
        return r;
      }
    r.modulus = (q * q - p * p) / det;
    r.poisson = (a * q - b * p) / det;
    double misfit = 0, norm = 0;
    for (std::size_t i = 0; i < sigma.size(); ++i)
      {
        misfit += std::pow(eps_yy[i] - a * sigma[i], 2) + std::pow(eps_xx[i] + b * sigma[i], 2);
        norm += eps_yy[i] * eps_yy[i] + eps_xx[i] * eps_xx[i];
      }
    r.relative_rms = norm > 0 ? std::sqrt(misfit / norm) : 0;
    r.measured = true;
    return r;
  }
} // namespace kolsky::analysis
