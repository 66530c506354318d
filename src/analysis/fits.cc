#include <kolsky/analysis/fits.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace kolsky::analysis
{
  namespace
  {
    struct LeastSquares
    {
      Eigen::VectorXd p;   // the parameters at the optimum
      Eigen::MatrixXd J;   // the residuals' Jacobian there
      double cost = 0;     // sum of squared residuals
      bool converged = false;
    };

    template <typename Model>
    Eigen::MatrixXd jacobian(const Model &residuals, const Eigen::VectorXd &p, const Eigen::VectorXd &r)
    {
      Eigen::MatrixXd J(r.size(), p.size());
      for (Eigen::Index k = 0; k < p.size(); ++k)
        {
          Eigen::VectorXd q = p;
          const double h = 1e-7 * std::max(1.0, std::abs(p[k]));
          q[k] += h;
          J.col(k) = (residuals(q) - r) / h;
        }
      return J;
    }

    /// Levenberg-Marquardt for a few parameters: minimises
    /// sum_i (model(x_i, p) - y_i)^2 with forward-difference Jacobians.
    template <typename Model>
    LeastSquares levenberg_marquardt(const Model &model, Eigen::VectorXd p, const std::vector<double> &x,
                                     const std::vector<double> &y)
    {
      const Eigen::Index m = Eigen::Index(x.size());
      auto residuals = [&](const Eigen::VectorXd &q) {
        Eigen::VectorXd r(m);
        for (Eigen::Index i = 0; i < m; ++i)
          r[i] = model(x[i], q) - y[i];
        return r;
      };
      Eigen::VectorXd r = residuals(p);
      double cost = r.squaredNorm(), lambda = 1e-3;
      bool converged = false;
      for (unsigned it = 0; it < 500 && !converged; ++it)
        {
          const Eigen::MatrixXd J = jacobian(residuals, p, r);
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
                  converged = cost - cq < 1e-15 * cost || step.norm() < 1e-12 * (1 + p.norm());
                  p = q, r = rq, cost = cq, lambda = std::max(lambda / 10, 1e-12), improved = true;
                }
              else
                lambda *= 10;
            }
          // No step lowers the cost: the optimum, up to the Jacobian's accuracy.
          if (!improved)
            converged = true;
        }
      return {p, jacobian(residuals, p, r), cost, converged || cost == 0};
    }

    /// The standard errors of the fitted parameters q (delta method: `scale`
    /// holds d(parameter)/dq for each) and what the data cannot support.
    /// `names` name the parameters in the caveat.
    std::vector<double> assess(const LeastSquares &fit, const std::vector<double> &value,
                               const std::vector<double> &scale, const std::vector<std::string> &names,
                               const char *what, FitQuality &quality)
    {
      const Eigen::Index m = fit.J.rows(), np = fit.J.cols();
      quality.points = std::size_t(m);
      quality.degrees_of_freedom = std::size_t(std::max<Eigen::Index>(0, m - np));
      quality.rms_residual = std::sqrt(fit.cost / double(m));
      quality.converged = fit.converged;
      std::vector<double> error(np, NAN);
      if (!fit.converged)
        {
          quality.caveat = std::string(what) + ": the least-squares search did not converge in 500 iterations";
          return error;
        }
      // Column scaling makes the rank test independent of the parameters' units.
      Eigen::VectorXd norm = fit.J.colwise().norm().transpose();
      if ((norm.array() == 0).any())
        {
          for (Eigen::Index k = 0; k < np; ++k)
            if (norm[k] == 0)
              quality.caveat = std::string(what) + ": the data do not depend on " + names[k] +
                               "; it is not determined (give data over a wider range)";
          return error;
        }
      const Eigen::MatrixXd Js = fit.J * norm.cwiseInverse().asDiagonal();
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
      const auto &sv = svd.singularValues();
      if (sv[np - 1] <= 1e-8 * sv[0])
        {
          quality.caveat = std::string(what) + ": the data cannot tell its parameters apart (their effects on the "
                           "fitted curve are the same within round-off); give data over a wider range";
          return error;
        }
      if (quality.degrees_of_freedom == 0)
        {
          quality.caveat = std::string(what) + ": " + std::to_string(m) + " points fit its " + std::to_string(np) +
                           " parameters exactly, so no uncertainty can be given; add points";
          return error;
        }
      const double s2 = fit.cost / double(quality.degrees_of_freedom);
      const Eigen::MatrixXd V = svd.matrixV();
      for (Eigen::Index k = 0; k < np; ++k)
        {
          double variance = 0; // of the scaled parameter: sum_j (V_kj / sv_j)^2
          for (Eigen::Index j = 0; j < np; ++j)
            variance += (V(k, j) / sv[j]) * (V(k, j) / sv[j]);
          error[k] = std::abs(scale[k]) * std::sqrt(s2 * variance) / norm[k];
        }
      for (Eigen::Index k = 0; k < np && quality.caveat.empty(); ++k)
        if (!(error[k] < std::abs(value[k])))
          quality.caveat = std::string(what) + ": " + names[k] + " is not determined by the data (" +
                           std::to_string(value[k]) + " with a standard error of " + std::to_string(error[k]) +
                           "); give more points or a wider range";
      return error;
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
    const LeastSquares ls = levenberg_marquardt(model, p, ft, fo);
    WeibullFit fit;
    fit.a = std::exp(ls.p[0]), fit.b = std::exp(ls.p[1]);
    const auto error = assess(ls, {fit.a, fit.b}, {fit.a, fit.b}, {"a", "b"}, "Weibull damage fit", fit.quality);
    fit.a_error = error[0], fit.b_error = error[1];
    fit.rms_residual = fit.quality.rms_residual;
    return fit;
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
    const LeastSquares ls = levenberg_marquardt(model, p, strain_rate, dif);
    DifFit fit;
    fit.reference_rate = std::exp(ls.p[0]), fit.alpha = ls.p[1];
    const auto error = assess(ls, {fit.reference_rate, fit.alpha}, {fit.reference_rate, 1.0},
                              {"the reference rate", "alpha"}, "DIF law fit", fit.quality);
    fit.reference_rate_error = error[0], fit.alpha_error = error[1];
    fit.rms_residual = fit.quality.rms_residual;
    return fit;
  }

  double FragmentSizeFit::evaluate(double rate) const
  {
    return 1 / (a + b * std::pow(rate, c));
  }

  FragmentSizeFit fit_fragment_size_law(const std::vector<double> &strain_rate, const std::vector<double> &d50)
  {
    check_sizes(strain_rate, d50, 3, "fragment size law fit");
    {
      std::vector<double> distinct = strain_rate;
      std::sort(distinct.begin(), distinct.end());
      if (std::unique(distinct.begin(), distinct.end()) - distinct.begin() < 3)
        throw std::invalid_argument("fragment size law fit: needs three distinct strain rates");
      for (const double d : d50)
        if (!(d > 0))
          throw std::invalid_argument("fragment size law fit: every d50 must be positive");
    }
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
    const LeastSquares ls = levenberg_marquardt(model, p, strain_rate, d50);
    FragmentSizeFit fit;
    fit.a = ls.p[0], fit.b = ls.p[1], fit.c = ls.p[2];
    const auto error =
      assess(ls, {fit.a, fit.b, fit.c}, {1.0, 1.0, 1.0}, {"a", "b", "c"}, "fragment size law fit", fit.quality);
    fit.a_error = error[0], fit.b_error = error[1], fit.c_error = error[2];
    fit.rms_residual = fit.quality.rms_residual;
    return fit;
  }

  double LogTrendFit::evaluate(double rate) const
  {
    return intercept + slope * std::log(rate);
  }

  LogTrendFit fit_log_trend(const std::vector<double> &strain_rate, const std::vector<double> &y)
  {
    check_sizes(strain_rate, y, 2, "rate trend fit");
    const std::size_t n = y.size();
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        if (!(strain_rate[i] > 0))
          throw std::invalid_argument("rate trend fit: every strain rate must be positive");
        x[i] = std::log(strain_rate[i]);
      }
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < n; ++i)
      mx += x[i] / double(n), my += y[i] / double(n);
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < n; ++i)
      sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
    LogTrendFit fit;
    fit.quality.points = n;
    fit.quality.degrees_of_freedom = n - 2;
    fit.quality.converged = true;
    // a spread of rates below round-off of their logarithms is one rate
    if (!(sxx > 1e-20 * (1 + mx * mx) * double(n)))
      {
        fit.intercept = my;
        fit.intercept_error = fit.slope_error = NAN;
        fit.quality.caveat = "rate trend fit: every point is at one strain rate, so no trend can be given; sweep "
                             "over several rates";
        return fit;
      }
    fit.slope = sxy / sxx;
    fit.intercept = my - fit.slope * mx;
    double cost = 0;
    for (std::size_t i = 0; i < n; ++i)
      cost += std::pow(y[i] - fit.evaluate(strain_rate[i]), 2);
    fit.quality.rms_residual = std::sqrt(cost / double(n));
    if (n == 2)
      {
        fit.intercept_error = fit.slope_error = NAN;
        fit.quality.caveat = "rate trend fit: two points fit a line exactly, so no uncertainty can be given; add "
                             "points";
        return fit;
      }
    const double s2 = cost / double(n - 2);
    fit.slope_error = std::sqrt(s2 / sxx);
    fit.intercept_error = std::sqrt(s2 * (1.0 / double(n) + mx * mx / sxx));
    return fit;
  }

} // namespace kolsky::analysis
