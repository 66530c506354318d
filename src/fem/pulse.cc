#include <kolsky/core/csv_table.h>
#include <kolsky/core/input_error.h>
#include <kolsky/fem/pulse.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace kolsky::fem
{
  double Pulse::average(double t0, double t1) const
  {
    if (t1 - t0 <= 0.0)
      return value(t0);
    return (integral(t1) - integral(t0)) / (t1 - t0);
  }

  namespace
  {
    std::string num(double x)
    {
      std::ostringstream s;
      s.precision(6);
      s << x;
      return s.str();
    }

    class HalfSine : public Pulse
    {
    public:
      HalfSine(double a, double T, double d) : a_(a), T_(T), d_(d) {}
      double value(double t) const override
      {
        const double s = t - d_;
        return (s <= 0.0 || s >= T_) ? 0.0 : a_ * std::sin(M_PI * s / T_);
      }
      double integral(double t) const override
      {
        const double s = std::clamp(t - d_, 0.0, T_);
        return a_ * T_ / M_PI * (1.0 - std::cos(M_PI * s / T_));
      }
      double end_time() const override { return d_ + T_; }
      std::string describe() const override
      {
        return "half-sine, amplitude " + num(a_) + " Pa, duration " + num(T_) + " s, delay " +
               num(d_) + " s";
      }

    private:
      double a_, T_, d_;
    };

    // Rise, plateau, fall; `smooth` picks raised cosines instead of lines.
    class Ramp : public Pulse
    {
    public:
      Ramp(double a, double r, double p, double f, double d, bool smooth)
        : a_(a), r_(r), p_(p), f_(f), d_(d), smooth_(smooth)
      {}
      double value(double t) const override
      {
        const double s = t - d_;
        if (s <= 0.0 || s >= r_ + p_ + f_)
          return 0.0;
        if (s < r_)
          return a_ * shape(s / r_);
        if (s <= r_ + p_)
          return a_;
        return a_ * shape(1.0 - (s - r_ - p_) / f_);
      }
      double integral(double t) const override
      {
        const double s = std::clamp(t - d_, 0.0, r_ + p_ + f_);
        double sum = 0.0;
        sum += r_ * shape_integral(std::min(s, r_) / r_);
        if (s > r_)
          sum += std::min(s - r_, p_);
        if (s > r_ + p_)
        {
          const double x = (s - r_ - p_) / f_; // 0..1 through the fall
          sum += f_ * (shape_integral(1.0) - shape_integral(1.0 - x));
        }
        return a_ * sum;
      }
      double end_time() const override { return d_ + r_ + p_ + f_; }
      std::string describe() const override
      {
        return std::string(smooth_ ? "smooth ramp" : "trapezoid") + ", amplitude " + num(a_) +
               " Pa, rise " + num(r_) + " s, plateau " + num(p_) + " s, fall " + num(f_) +
               " s, delay " + num(d_) + " s";
      }

    private:
      // Shape on [0, 1] rising from 0 to 1, and its integral from 0.
      double shape(double x) const { return smooth_ ? 0.5 * (1.0 - std::cos(M_PI * x)) : x; }
      double shape_integral(double x) const
      {
        if (x <= 0.0)
          return 0.0;
        return smooth_ ? 0.5 * (x - std::sin(M_PI * x) / M_PI) : 0.5 * x * x;
      }
      double a_, r_, p_, f_, d_;
      bool smooth_;
    };

    class Table : public Pulse
    {
    public:
      Table(std::vector<double> t, std::vector<double> s, double d, std::string origin)
        : t_(std::move(t)), s_(std::move(s)), d_(d), origin_(std::move(origin))
      {
        cumulative_.assign(t_.size(), 0.0);
        for (std::size_t i = 1; i < t_.size(); ++i)
          cumulative_[i] = cumulative_[i - 1] + 0.5 * (s_[i] + s_[i - 1]) * (t_[i] - t_[i - 1]);
      }
      double value(double t) const override
      {
        const double s = t - d_;
        if (s < t_.front() || s > t_.back())
          return 0.0;
        const std::size_t i = segment(s);
        const double x = (s - t_[i]) / (t_[i + 1] - t_[i]);
        return s_[i] + x * (s_[i + 1] - s_[i]);
      }
      double integral(double t) const override
      {
        const double s = t - d_;
        if (s <= t_.front())
          return 0.0;
        if (s >= t_.back())
          return cumulative_.back();
        const std::size_t i = segment(s);
        const double h = s - t_[i];
        const double slope = (s_[i + 1] - s_[i]) / (t_[i + 1] - t_[i]);
        return cumulative_[i] + s_[i] * h + 0.5 * slope * h * h;
      }
      double end_time() const override { return d_ + t_.back(); }
      std::string describe() const override
      {
        return "table " + origin_ + " (" + std::to_string(t_.size()) + " rows from " +
               num(t_.front()) + " s to " + num(t_.back()) + " s), delay " + num(d_) + " s";
      }

    private:
      std::size_t segment(double s) const
      {
        const auto it = std::upper_bound(t_.begin(), t_.end(), s);
        const std::size_t i = std::size_t(it - t_.begin());
        return std::min(i == 0 ? 0 : i - 1, t_.size() - 2);
      }
      std::vector<double> t_, s_, cumulative_;
      double d_;
      std::string origin_;
    };

    void require_positive(double x, const char *what)
    {
      if (!(x > 0.0))
        throw std::invalid_argument(std::string("pulse ") + what + " must be positive");
    }
  } // namespace

  std::unique_ptr<Pulse> make_half_sine(double amplitude, double duration, double delay)
  {
    require_positive(duration, "duration");
    return std::make_unique<HalfSine>(amplitude, duration, delay);
  }

  std::unique_ptr<Pulse> make_trapezoid(double amplitude, double rise, double plateau, double fall,
                                        double delay)
  {
    require_positive(rise, "rise time");
    require_positive(fall, "fall time");
    return std::make_unique<Ramp>(amplitude, rise, std::max(0.0, plateau), fall, delay, false);
  }

  std::unique_ptr<Pulse> make_smooth_ramp(double amplitude, double rise, double plateau,
                                          double fall, double delay)
  {
    require_positive(rise, "rise time");
    require_positive(fall, "fall time");
    return std::make_unique<Ramp>(amplitude, rise, std::max(0.0, plateau), fall, delay, true);
  }

  std::unique_ptr<Pulse> make_table(std::vector<double> times, std::vector<double> stresses,
                                    double delay, std::string origin)
  {
    if (times.size() != stresses.size() || times.size() < 2)
      throw std::invalid_argument("a pulse table needs at least two (time, stress) rows");
    for (std::size_t i = 1; i < times.size(); ++i)
      if (!(times[i] > times[i - 1]))
        throw std::invalid_argument("pulse table times must increase strictly");
    return std::make_unique<Table>(std::move(times), std::move(stresses), delay, std::move(origin));
  }

  std::unique_ptr<Pulse> read_pulse_table(const std::string &path, double scale, double delay)
  {
    core::CsvLayout layout;
    layout.minimum_columns   = 2;
    layout.maximum_columns   = 2;
    layout.header_is_caption = true; // such as "time [s], stress [Pa]"
    layout.columns_meaning   = "a pulse table has two columns 'time [s], stress [Pa]'";
    const core::CsvFile table = core::CsvFile::read(path, layout);
    std::vector<double> t, s;
    for (std::size_t row = 0; row < table.rows(); ++row)
    {
      const double tv = table.number(row, 0), sv = table.number(row, 1);
      if (!t.empty() && !(tv > t.back()))
        throw core::InputError(table.where(row) + ": time " + num(tv) + " s does not increase (previous row has " +
                               num(t.back()) + " s); rows must be sorted by time");
      t.push_back(tv);
      s.push_back(sv * scale);
    }
    if (t.size() < 2)
      throw core::InputError(path + ": a pulse table needs at least two rows of 'time [s], stress [Pa]'");
    return make_table(std::move(t), std::move(s), delay, path);
  }
} // namespace kolsky::fem
