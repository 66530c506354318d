#include <kolsky/analysis/fits.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace kolsky::analysis
{
  namespace
  {
    /// Levenberg-Marquardt for a few parameters: minimises
    /// sum_i (model(x_i, p) - y_i)^2 with forward-difference Jacobians.
    template <typename Model>
    std::pair<Eigen::VectorXd, double> levenberg_marquardt(const Model &model, Eigen::VectorXd p,
                                                           const std::vector<double> &x, const std::vector<double> &y)
    {
      const Eigen::Index m = Eigen::Index(x.size()), np = p.size();
      auto residuals = [&](const Eigen::VectorXd &q) {
        Eigen::VectorXd r(m);
        for (Eigen::Index i = 0; i < m; ++i)
          r[i] = model(x[i], q) - y[i];
        return r;
      };
      Eigen::VectorXd r = residuals(p);
      double cost = r.squaredNorm(), lambda = 1e-3;
      for (unsigned it = 0; it < 500; ++it)
        {
          Eigen::MatrixXd J(m, np);
          for (Eigen::Index k = 0; k < np; ++k)
            {
              Eigen::VectorXd q = p;
              const double h = 1e-7 * std::max(1.0, std::abs(p[k]));
              q[k] += h;
              J.col(k) = (residuals(q) - r) / h;
            }
          const Eigen::MatrixXd A = J.transpose() * J;
          const Eigen::VectorXd g = J.transpose() * r;
          bool improved = false;
          for (int tries = 0; tries < 30 && !improved; ++tries)
            {
              Eigen::MatrixXd D = A;
              D.diagonal() += lambda * A.diagonal().cwiseMax(1e-12);
              const Eigen::VectorXd step = D.ldlt().solve(-g);
              const Eigen::VectorXd q = p + step;
              const Eigen::VectorXd rq = residuals(q);
              const double cq = rq.squaredNorm();
              if (std::isfinite(cq) && cq < cost)
                {
                  const bool converged = cost - cq < 1e-15 * cost || step.norm() < 1e-12 * (1 + p.norm());
                  p = q, r = rq, cost = cq, lambda = std::max(lambda / 10, 1e-12), improved = true;
                  if (converged)
                    return {p, std::sqrt(cost / double(m))};
                }
              else
                lambda *= 10;
            }
          if (!improved)
            break;
        }
      return {p, std::sqrt(cost / double(m))};
    }

    void check_sizes(const std::vector<double> &x, const std::vector<double> &y, std::size_t minimum, const char *what)
    {
      if (x.size() != y.size())
        throw std::invalid_argument(std::string(what) + ": the two columns differ in length");
      if (x.size() < minimum)
        throw std::invalid_argument(std::string(what) + ": needs at least " + std::to_string(minimum) + " points");
    }
  } // namespace

  std::vector<double> damage_curve(const std::vector<double> &crack_times, const std::vector<double> &crack_radius,
                                   const std::vector<double> &crack_length, const std::vector<double> &times)
  {
    std::vector<std::size_t> order(crack_times.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return crack_times[a] < crack_times[b]; });
    std::vector<double> cumulative(order.size());
    double total = 0;
    for (std::size_t k = 0; k < order.size(); ++k)
      cumulative[k] = total += crack_radius[order[k]] * crack_length[order[k]];
    std::vector<double> omega(times.size(), 0.0);
    if (total <= 0)
      return omega;
    std::size_t k = 0;
    std::vector<std::size_t> by_time(times.size());
    std::iota(by_time.begin(), by_time.end(), 0);
    std::sort(by_time.begin(), by_time.end(), [&](auto a, auto b) { return times[a] < times[b]; });
    for (const std::size_t i : by_time)
      {
        while (k < order.size() && crack_times[order[k]] <= times[i])
          ++k;
        omega[i] = k == 0 ? 0.0 : cumulative[k - 1] / total;
      }
    return omega;
  }

  double WeibullFit::evaluate(double t) const
  {
    return t <= 0 ? 0.0 : 1 - std::exp(-(1 / b) * std::pow(t / a, b));
  }

  WeibullFit fit_weibull_damage(const std::vector<double> &t, const std::vector<double> &omega)
  {
    check_sizes(t, omega, 3, "Weibull damage fit");
    std::vector<double> lx, ly, ft, fo;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] > 0)
        {
          ft.push_back(t[i]), fo.push_back(omega[i]);
          if (omega[i] >= 0.02 && omega[i] <= 0.98)
            lx.push_back(std::log(t[i])), ly.push_back(std::log(-std::log(1 - omega[i])));
        }
    if (lx.size() < 3)
      throw std::invalid_argument("Weibull damage fit: fewer than three points with 2 % <= omega <= 98 %");
    // ln(-ln(1-w)) = b ln t - b ln a - ln b: the slope is b.
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < lx.size(); ++i)
      mx += lx[i] / double(lx.size()), my += ly[i] / double(lx.size());
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < lx.size(); ++i)
      sxx += (lx[i] - mx) * (lx[i] - mx), sxy += (lx[i] - mx) * (ly[i] - my);
    const double b0 = sxy / sxx, c0 = my - b0 * mx;
    const double a0 = std::exp(-(c0 + std::log(b0)) / b0);
    // Fitted in (ln a, ln b) so that both stay positive.
    auto model = [](double x, const Eigen::VectorXd &q) {
      const double a = std::exp(q[0]), b = std::exp(q[1]);
      return 1 - std::exp(-(1 / b) * std::pow(x / a, b));
    };
    Eigen::VectorXd p(2);
    p << std::log(a0), std::log(b0);
    const auto [q, rms] = levenberg_marquardt(model, p, ft, fo);
    return WeibullFit{std::exp(q[0]), std::exp(q[1]), rms};
  }

  double DifFit::evaluate(double rate) const
  {
    return 1 + std::pow(rate / reference_rate, alpha);
  }

  DifFit fit_dif_law(const std::vector<double> &strain_rate, const std::vector<double> &dif)
  {
    check_sizes(strain_rate, dif, 2, "DIF law fit");
    std::vector<double> lx, ly;
    for (std::size_t i = 0; i < dif.size(); ++i)
      if (dif[i] > 1 && strain_rate[i] > 0)
        lx.push_back(std::log(strain_rate[i])), ly.push_back(std::log(dif[i] - 1));
    if (lx.size() < 2)
      throw std::invalid_argument("DIF law fit: needs two points with DIF > 1");
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < lx.size(); ++i)
      mx += lx[i] / double(lx.size()), my += ly[i] / double(lx.size());
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < lx.size(); ++i)
      sxx += (lx[i] - mx) * (lx[i] - mx), sxy += (lx[i] - mx) * (ly[i] - my);
    const double alpha0 = sxx > 0 ? sxy / sxx : 1.0;
    const double rate0 = std::exp(mx - my / alpha0);
    auto model = [](double x, const Eigen::VectorXd &q) { return 1 + std::pow(x / std::exp(q[0]), q[1]); };
    Eigen::VectorXd p(2);
    p << std::log(rate0), alpha0;
    const auto [q, rms] = levenberg_marquardt(model, p, strain_rate, dif);
    return DifFit{std::exp(q[0]), q[1], rms};
  }

  double FragmentSizeFit::evaluate(double rate) const
  {
    return 1 / (a + b * std::pow(rate, c));
  }

  FragmentSizeFit fit_fragment_size_law(const std::vector<double> &strain_rate, const std::vector<double> &d50)
  {
    check_sizes(strain_rate, d50, 3, "fragment size law fit");
    // 1/d50 = a + b rate^c: for a trial c this is linear in (a, b); the best
    // c on a coarse scan starts the joint fit.
    double best_cost = INFINITY, a0 = 0, b0 = 0, c0 = 1;
    for (double c = 0.1; c <= 4.0; c += 0.05)
      {
        std::vector<double> x(d50.size()), y(d50.size());
        for (std::size_t i = 0; i < d50.size(); ++i)
          x[i] = std::pow(strain_rate[i], c), y[i] = 1 / d50[i];
        double mx = 0, my = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
          mx += x[i] / double(x.size()), my += y[i] / double(x.size());
        double sxx = 0, sxy = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
          sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
        if (sxx <= 0)
          continue;
        const double b = sxy / sxx, a = my - b * mx;
        double cost = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
          cost += std::pow(1 / (a + b * x[i]) - d50[i], 2);
        if (std::isfinite(cost) && cost < best_cost)
          best_cost = cost, a0 = a, b0 = b, c0 = c;
      }
    auto model = [](double x, const Eigen::VectorXd &q) { return 1 / (q[0] + q[1] * std::pow(x, q[2])); };
    Eigen::VectorXd p(3);
    p << a0, b0, c0;
    const auto [q, rms] = levenberg_marquardt(model, p, strain_rate, d50);
    return FragmentSizeFit{q[0], q[1], q[2], rms};
  }
} // namespace kolsky::analysis
