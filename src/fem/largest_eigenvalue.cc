#include <kolsky/fem/largest_eigenvalue.h>
#include <kolsky/fem/sums.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

namespace kolsky::fem
{
  namespace
  {
    // Largest eigenvalue of the symmetric tridiagonal matrix (alpha, beta) by
    // Sturm-sequence bisection, and the last component of its eigenvector.
    std::pair<double, double> tridiagonal_top(const std::vector<double> &alpha,
                                              const std::vector<double> &beta)
    {
      const std::size_t m = alpha.size();
      double lo = alpha[0], hi = alpha[0];
      for (std::size_t i = 0; i < m; ++i)
      {
        const double r = (i > 0 ? std::abs(beta[i - 1]) : 0.0) + (i + 1 < m ? std::abs(beta[i]) : 0.0);
        lo = std::min(lo, alpha[i] - r);
        hi = std::max(hi, alpha[i] + r);
      }
      auto count_above = [&](double x) { // eigenvalues greater than x
        unsigned count = 0;
        double d = 1.0;
        for (std::size_t i = 0; i < m; ++i)
        {
          const double b2 = i > 0 ? beta[i - 1] * beta[i - 1] : 0.0;
          d = alpha[i] - x - (i > 0 ? b2 / d : 0.0);
          if (d == 0.0)
            d = 1e-300;
          if (d > 0.0)
            ++count;
        }
        return count;
      };
      for (int it = 0; it < 200 && hi - lo > 1e-15 * std::abs(hi); ++it)
      {
        const double mid = 0.5 * (lo + hi);
        (count_above(mid) >= 1 ? lo : hi) = mid;
      }
      const double theta = hi;
      // eigenvector by inverse iteration with a slightly shifted matrix
      std::vector<double> y(m, 1.0), c(m), d(m), z(m);
      const double shift = theta * (1.0 + 1e-10) + 1e-300;
      for (int it = 0; it < 3; ++it)
      {
        // Thomas algorithm on (T - shift I) z = y
        for (std::size_t i = 0; i < m; ++i)
        {
          const double diag = alpha[i] - shift - (i > 0 ? beta[i - 1] * c[i - 1] : 0.0);
          const double dd = diag == 0.0 ? 1e-300 : diag;
          c[i] = i + 1 < m ? beta[i] / dd : 0.0;
          d[i] = (y[i] - (i > 0 ? beta[i - 1] * d[i - 1] : 0.0)) / dd;
        }
        for (std::size_t i = m; i-- > 0;)
          z[i] = d[i] - (i + 1 < m ? c[i] * z[i + 1] : 0.0);
        double norm = 0.0;
        for (double zi : z)
          norm += zi * zi;
        norm = std::sqrt(norm);
        for (std::size_t i = 0; i < m; ++i)
          y[i] = z[i] / norm;
      }
      return {theta, y[m - 1]};
    }
  } // namespace

  double largest_eigenvalue_estimate(const StiffnessProduct &apply_stiffness, const dealii::Vector<double> &mass,
                                     const std::vector<bool> &constrained)
  {
    using dealii::Vector;
    const unsigned n = mass.size();
    std::vector<unsigned> active;
    for (unsigned i = 0; i < n; ++i)
      if (!constrained[i])
        active.push_back(i);
    const unsigned m_max = std::min<unsigned>(active.size(), 120);
    Vector<double> q(n), q_old(n), w(n), tmp(n);
    std::vector<double> s(n); // M^{-1/2}
    for (unsigned i = 0; i < n; ++i)
      s[i] = constrained[i] ? 0.0 : 1.0 / std::sqrt(mass[i]);
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (unsigned i : active)
      q[i] = uni(rng);
    q /= l2_norm(q);
    std::vector<double> alpha, beta;
    double beta_prev = 0.0;
    for (unsigned j = 0; j < m_max; ++j)
    {
      for (unsigned i = 0; i < n; ++i)
        tmp[i] = s[i] * q[i];
      apply_stiffness(tmp, w);
      for (unsigned i = 0; i < n; ++i)
        w[i] *= s[i];
      const double al = dot(q, w);
      alpha.push_back(al);
      for (unsigned i = 0; i < n; ++i)
        w[i] -= al * q[i] + beta_prev * q_old[i];
      const double be = l2_norm(w);
      beta.push_back(be);
      if (be <= 1e-12 * std::abs(al))
        break;
      q_old = q;
      for (unsigned i = 0; i < n; ++i)
        q[i] = w[i] / be;
      beta_prev = be;
    }
    const double last_beta = beta.back();
    beta.pop_back();
    const auto [theta, y_last] = tridiagonal_top(alpha, beta);
    return theta + std::abs(last_beta * y_last);
  }
} // namespace kolsky::fem
