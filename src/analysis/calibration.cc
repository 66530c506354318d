#include <kolsky/analysis/calibration.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kolsky::analysis
{
  void broyden_update(Matrix &jacobian, const std::vector<double> &dx, const std::vector<double> &dy)
  {
    double dx2 = 0;
    for (double v : dx)
      dx2 += v * v;
    if (dx2 <= 0)
      return;
    for (std::size_t i = 0; i < jacobian.size(); ++i)
      {
        double predicted = 0;
        for (std::size_t j = 0; j < dx.size(); ++j)
          predicted += jacobian[i][j] * dx[j];
        const double miss = dy[i] - predicted;
        for (std::size_t j = 0; j < dx.size(); ++j)
          jacobian[i][j] += miss * dx[j] / dx2;
      }
  }

  LogStep log_newton_step(const Matrix &jacobian, const std::vector<double> &values,
                          const std::vector<double> &measured, const std::vector<double> &targets,
                          const std::vector<double> &tolerances, const std::vector<double> &lower,
                          const std::vector<double> &upper, double largest_factor)
  {
    const std::size_t m = targets.size(), n = values.size();
    if (jacobian.size() != m || measured.size() != m || tolerances.size() != m || lower.size() != n ||
        upper.size() != n || !(largest_factor > 1))
      throw std::invalid_argument("log_newton_step: sizes or the largest factor do not fit");
    LogStep step;
    step.at_bound.assign(n, false);
    std::vector<bool> held(n, false);
    std::vector<double> x(n);
    for (std::size_t j = 0; j < n; ++j)
      x[j] = std::log(values[j]);
    const double largest = std::log(largest_factor);

    // Each pass solves for the parameters not held; one that the step takes
    // past its bound is held there and the others solved again with its
    // share of the residual removed.
    std::vector<double> next = x;
    for (std::size_t pass = 0; pass <= n; ++pass)
      {
        std::vector<std::size_t> unheld;
        for (std::size_t j = 0; j < n; ++j)
          if (!held[j])
            unheld.push_back(j);
        if (unheld.empty())
          break;
        Eigen::MatrixXd a(m, unheld.size());
        Eigen::VectorXd b(m);
        for (std::size_t i = 0; i < m; ++i)
          {
            const double w = 1.0 / std::log1p(tolerances[i]);
            double r = std::log(targets[i] / measured[i]);
            for (std::size_t j = 0; j < n; ++j)
              if (held[j])
                r -= jacobian[i][j] * (next[j] - x[j]);
            b(Eigen::Index(i)) = w * r;
            for (std::size_t k = 0; k < unheld.size(); ++k)
              a(Eigen::Index(i), Eigen::Index(k)) = w * jacobian[i][unheld[k]];
          }
        const Eigen::VectorXd dx = a.completeOrthogonalDecomposition().solve(b);
        double biggest = 0;
        for (Eigen::Index k = 0; k < dx.size(); ++k)
          biggest = std::max(biggest, std::abs(dx(k)));
        const double cut = biggest > largest ? largest / biggest : 1.0;
        step.shortened = cut < 1.0;
        bool clipped = false;
        for (std::size_t k = 0; k < unheld.size(); ++k)
          {
            const std::size_t j = unheld[k];
            next[j] = x[j] + cut * dx(Eigen::Index(k));
            if (next[j] < std::log(lower[j]) || next[j] > std::log(upper[j]))
              {
                next[j] = std::clamp(next[j], std::log(lower[j]), std::log(upper[j]));
                held[j] = step.at_bound[j] = clipped = true;
              }
          }
        if (!clipped)
          break;
      }
    step.values.resize(n);
    for (std::size_t j = 0; j < n; ++j)
      step.values[j] = std::exp(next[j]);
    return step;
  }
} // namespace kolsky::analysis
