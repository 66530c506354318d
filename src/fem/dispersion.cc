#include <kolsky/fem/dispersion.h>

#include <cmath>
#include <stdexcept>

namespace kolsky::fem
{
  namespace
  {
    // Even functions of the wave number q with q² = s (q imaginary for s < 0):
    // J0(qa), q J1(qa), J1(qa)/q.
    double c0_fn(double s, double a)
    {
      return s >= 0.0 ? std::cyl_bessel_j(0.0, std::sqrt(s) * a)
                      : std::cyl_bessel_i(0.0, std::sqrt(-s) * a);
    }
    double a1_fn(double s, double a)
    {
      return s >= 0.0 ? std::sqrt(s) * std::cyl_bessel_j(1.0, std::sqrt(s) * a)
                      : -std::sqrt(-s) * std::cyl_bessel_i(1.0, std::sqrt(-s) * a);
    }
    double b1_fn(double s, double a)
    {
      const double q = std::sqrt(std::abs(s));
      if (q * a < 1e-8)
        return 0.5 * a;
      return s >= 0.0 ? std::cyl_bessel_j(1.0, q * a) / q : std::cyl_bessel_i(1.0, q * a) / q;
    }
    // cos(qb), q sin(qb), sin(qb)/q
    double cos_fn(double s, double b)
    {
      return s >= 0.0 ? std::cos(std::sqrt(s) * b) : std::cosh(std::sqrt(-s) * b);
    }
    double qsin_fn(double s, double b)
    {
      return s >= 0.0 ? std::sqrt(s) * std::sin(std::sqrt(s) * b)
                      : -std::sqrt(-s) * std::sinh(std::sqrt(-s) * b);
    }
    double sinq_fn(double s, double b)
    {
      const double q = std::sqrt(std::abs(s));
      if (q * b < 1e-8)
        return b;
      return s >= 0.0 ? std::sin(q * b) / q : std::sinh(q * b) / q;
    }
  } // namespace

  double pochhammer_function(double c, double omega, double a, double c_L, double c_T)
  {
    const double k = omega / c, k2 = k * k;
    const double al2 = omega * omega / (c_L * c_L) - k2;
    const double be2 = omega * omega / (c_T * c_T) - k2;
    const double A1 = a1_fn(al2, a), B1 = b1_fn(be2, a);
    return (2.0 / a) * (be2 + k2) * A1 * B1 - (be2 - k2) * (be2 - k2) * c0_fn(al2, a) * B1 -
           4.0 * k2 * A1 * c0_fn(be2, a);
  }

  double rayleigh_lamb_function(double c, double omega, double b, double c_L, double c_T)
  {
    const double k = omega / c, k2 = k * k;
    const double al2 = omega * omega / (c_L * c_L) - k2;
    const double be2 = omega * omega / (c_T * c_T) - k2;
    return (k2 - be2) * (k2 - be2) * cos_fn(al2, b) * sinq_fn(be2, b) +
           4.0 * k2 * qsin_fn(al2, b) * cos_fn(be2, b);
  }

  std::string to_string(DispersionRelation r)
  {
    switch (r)
    {
      case DispersionRelation::none:
        return "elementary rod (non-dispersive, c0)";
      case DispersionRelation::pochhammer_chree:
        return "Pochhammer-Chree first longitudinal mode (round bar)";
      case DispersionRelation::rayleigh_lamb_plane_stress:
        return "Rayleigh-Lamb first symmetric mode (plane-stress strip)";
    }
    return "";
  }

  DispersionCurve::DispersionCurve(DispersionRelation relation, double E, double rho, double nu,
                                   double a, double max_F)
    : relation_(relation), a_(a)
  {
    c0_ = std::sqrt(E / rho);
    cT_ = std::sqrt(E / (2.0 * (1.0 + nu) * rho));
    cL_ = relation == DispersionRelation::rayleigh_lamb_plane_stress
            ? std::sqrt(E / (rho * (1.0 - nu * nu)))
            : std::sqrt(E * (1.0 - nu) / (rho * (1.0 + nu) * (1.0 - 2.0 * nu)));
    if (relation == DispersionRelation::none)
      return;
    dF_ = 0.002;
    const unsigned n = unsigned(std::ceil(max_F / dF_)) + 1;
    ratio_.assign(n, 1.0);
    for (unsigned j = 1; j < n; ++j)
    {
      const double f = j * dF_ * c0_ / a_;
      const double prev = ratio_[j - 1] * c0_;
      // scan down from just above the previous root for the first sign change
      double hi = prev * (1.0 + 1e-9), f_hi = frequency_function(hi, 2 * M_PI * f);
      const double step = prev * 2e-4;
      double lo = hi;
      bool found = false;
      for (unsigned s = 0; s < 5000 && lo > 0.3 * c0_; ++s)
      {
        lo = hi - step;
        const double f_lo = frequency_function(lo, 2 * M_PI * f);
        if ((f_lo <= 0.0) != (f_hi <= 0.0))
        {
          found = true;
          break;
        }
        hi = lo;
        f_hi = f_lo;
      }
      if (!found)
      {
        // cancellation among the exponentially large Bessel I terms hides the
        // root far up the branch: hold the last value (within ~3 % of the
        // Rayleigh limit there)
        ratio_.resize(j);
        break;
      }
      ratio_[j] = solve(f, lo, hi) / c0_;
    }
  }

  double DispersionCurve::frequency_function(double c, double omega) const
  {
    if (relation_ == DispersionRelation::pochhammer_chree)
      return pochhammer_function(c, omega, a_, cL_, cT_);
    return rayleigh_lamb_function(c, omega, a_, cL_, cT_);
  }

  double DispersionCurve::solve(double frequency, double lo, double hi) const
  {
    const double omega = 2 * M_PI * frequency;
    double f_lo = frequency_function(lo, omega);
    for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      const double f_mid = frequency_function(mid, omega);
      if ((f_mid <= 0.0) == (f_lo <= 0.0))
      {
        lo = mid;
        f_lo = f_mid;
      }
      else
        hi = mid;
    }
    return 0.5 * (lo + hi);
  }

  double DispersionCurve::phase_velocity(double frequency) const
  {
    if (relation_ == DispersionRelation::none)
      return c0_;
    const double F = std::abs(frequency) * a_ / c0_ / dF_;
    if (F >= ratio_.size() - 1)
      return ratio_.back() * c0_;
    const unsigned j = unsigned(F);
    const double x = F - j;
    return c0_ * (ratio_[j] * (1.0 - x) + ratio_[j + 1] * x);
  }

  void fft(std::vector<std::complex<double>> &x, bool inverse)
  {
    const std::size_t n = x.size();
    if (n == 0 || (n & (n - 1)) != 0)
      throw std::invalid_argument("fft: size must be a power of two");
    for (std::size_t i = 1, j = 0; i < n; ++i)
    {
      std::size_t bit = n >> 1;
      for (; j & bit; bit >>= 1)
        j ^= bit;
      j ^= bit;
      if (i < j)
        std::swap(x[i], x[j]);
    }
    for (std::size_t len = 2; len <= n; len <<= 1)
    {
      const double ang = 2 * M_PI / double(len) * (inverse ? 1.0 : -1.0);
      const std::complex<double> wl(std::cos(ang), std::sin(ang));
      for (std::size_t i = 0; i < n; i += len)
      {
        std::complex<double> w(1.0, 0.0);
        for (std::size_t j = 0; j < len / 2; ++j)
        {
          const std::complex<double> u = x[i + j], v = x[i + j + len / 2] * w;
          x[i + j] = u + v;
          x[i + j + len / 2] = u - v;
          w *= wl;
        }
      }
    }
    if (inverse)
      for (auto &v : x)
        v /= double(n);
  }

  namespace
  {
    // `speed` the phase velocity at f (Hz), `long_wave` its low-frequency
    // value, which sizes the padding
    template <class Speed>
    std::vector<double> propagate_with(const std::vector<double> &signal, double dt, double distance,
                                       double long_wave, const Speed &speed)
    {
      // the padding holds the slowest group arrivals of the returned window
      std::size_t n = 1;
      while (n < 4 * signal.size() + std::size_t(4.0 * std::abs(distance) / (long_wave * dt)))
        n <<= 1;
      std::vector<std::complex<double>> x(n, 0.0);
      for (std::size_t i = 0; i < signal.size(); ++i)
        x[i] = signal[i];
      fft(x, false);
      for (std::size_t k = 0; k < n; ++k)
        {
          const double kk = k <= n / 2 ? double(k) : double(k) - double(n);
          const double omega = 2 * M_PI * kk / (n * dt);
          if (k == 0)
            continue;
          const double phase = -omega * distance / speed(omega / (2 * M_PI));
          x[k] *= std::complex<double>(std::cos(phase), std::sin(phase));
        }
      if (n % 2 == 0)
        x[n / 2] = std::complex<double>(std::real(x[n / 2]) * std::cos(-M_PI / dt * distance / speed(0.5 / dt)), 0.0);
      fft(x, true);
      std::vector<double> out(signal.size());
      for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = std::real(x[i]);
      return out;
    }
  } // namespace

  std::vector<double> propagate(const std::vector<double> &signal, double dt, double distance,
                                const DispersionCurve &curve)
  {
    return propagate_with(signal, dt, distance, curve.c0(), [&](double f) { return curve.phase_velocity(f); });
  }

  std::vector<double> dispersive_shift(const std::vector<double> &signal, double dt, double distance,
                                       const DispersionCurve &curve)
  {
    // The speed whose delay is the phase velocity's less c0's; infinite (no
    // delay) where c_p = c0, as at f = 0. The padding is sized by the slowest
    // phase velocity's extra delay.
    const double c0 = curve.c0();
    const auto extra = [&](double f) {
      const double slowness = 1.0 / curve.phase_velocity(f) - 1.0 / c0;
      return slowness > 0 ? 1.0 / slowness : INFINITY;
    };
    return propagate_with(signal, dt, distance, extra(0.5 / dt),
                          [&](double f) { return extra(f); });
  }

  double DispersionCurve::surface_to_mean_ratio(double frequency) const
  {
    if (relation_ != DispersionRelation::pochhammer_chree || frequency <= 0.0)
      return 1.0;
    const double omega = 2 * M_PI * frequency, c = phase_velocity(frequency), k2 = omega * omega / (c * c);
    const double al2 = omega * omega / (cL_ * cL_) - k2, be2 = omega * omega / (cT_ * cT_) - k2;
    // both sides times k² − β², which passes through 0 where c = √2 c_T
    const double shear = k2 - be2;
    // βJ0(βa)/J1(βa) = J0(βa) / (J1(βa)/β), even in β
    const double beta_ratio = c0_fn(be2, a_) / b1_fn(be2, a_);
    const double surface = shear * c0_fn(al2, a_) + 2.0 * a1_fn(al2, a_) * beta_ratio;
    const double mean = (2.0 * shear * b1_fn(al2, a_) + 4.0 * a1_fn(al2, a_)) / a_;
    return surface / mean;
  }

  std::vector<double> surface_to_mean(const std::vector<double> &surface, double dt, const DispersionCurve &curve,
                                      double floor)
  {
    std::size_t n = 1;
    while (n < 2 * surface.size())
      n <<= 1;
    // zero-padded to twice its length, so that the filter's response to
    // one end does not wrap round onto the other
    std::vector<std::complex<double>> x(n, 0.0);
    for (std::size_t i = 0; i < surface.size(); ++i)
      x[i] = surface[i];
    fft(x, false);
    for (std::size_t k = 1; k <= n / 2; ++k)
      {
        const double r = curve.surface_to_mean_ratio(double(k) / (double(n) * dt));
        const double gain = r >= floor ? 1.0 / r : 0.0;
        x[k] *= gain;
        if (k != n / 2)
          x[n - k] *= gain;
      }
    fft(x, true);
    std::vector<double> out(surface.size());
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = std::real(x[i]);
    return out;
  }

  std::vector<double> propagate(const std::vector<double> &signal, double dt, double distance,
                                const std::function<double(double)> &phase_velocity)
  {
    return propagate_with(signal, dt, distance, phase_velocity(0.0), phase_velocity);
  }
} // namespace kolsky::fem
