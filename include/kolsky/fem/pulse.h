#pragma once

#include <memory>
#include <string>
#include <vector>

namespace kolsky::fem
{
  /// A prescribed stress history σ(t) at the free end of a bar, positive in
  /// compression (it pushes the end face into the bar), in Pa.
  ///
  /// Besides point values a pulse gives its exact time integral, because the
  /// bar applies the load averaged over the step window [t - dt, t + dt]: that
  /// makes the p = 1 rod at Courant number 1 exact for any pulse (the discrete
  /// d'Alembert recursion then integrates the load exactly), and is second
  /// order otherwise.
  class Pulse
  {
  public:
    virtual ~Pulse() = default;
    /// σ(t) in Pa; zero before the start and after end_time().
    virtual double value(double t) const = 0;
    /// ∫_{-∞}^{t} σ(s) ds in Pa·s (exact).
    virtual double integral(double t) const = 0;
    /// Time after which σ is zero for good, s.
    virtual double end_time() const = 0;
    /// One line naming the shape and its numbers, for summaries and logs.
    virtual std::string describe() const = 0;

    /// Mean of σ over [t0, t1] (the value at t0 when t1 == t0).
    double average(double t0, double t1) const;
  };

  /// σ0 sin(π (t - t_s) / T) on [t_s, t_s + T].
  std::unique_ptr<Pulse> make_half_sine(double amplitude, double duration, double delay = 0.0);
  /// Linear rise, plateau, linear fall.
  std::unique_ptr<Pulse> make_trapezoid(double amplitude, double rise, double plateau, double fall,
                                        double delay = 0.0);
  /// Raised-cosine rise, plateau and raised-cosine fall: a smooth (C¹) pulse
  /// like the one a copper or brass pulse shaper gives. With no plateau and
  /// rise = fall = T/2 it is the sin² (Hann) pulse of duration T.
  std::unique_ptr<Pulse> make_smooth_ramp(double amplitude, double rise, double plateau,
                                          double fall, double delay = 0.0);
  /// Piecewise linear through (time, stress) rows; zero before the first and
  /// after the last row. Times strictly increasing.
  std::unique_ptr<Pulse> make_table(std::vector<double> times, std::vector<double> stresses,
                                    double delay = 0.0, std::string origin = "table");

  /// Reads a CSV table of two columns, time [s] and stress [Pa]. Lines that
  /// are empty or start with '#' are skipped, and so is one header line whose
  /// first field is not a number. core::InputError with "FILE:LINE: ..." for a
  /// missing column, a field that is not a number, times that do not increase,
  /// or fewer than two rows.
  std::unique_ptr<Pulse> read_pulse_table(const std::string &path, double scale = 1.0,
                                          double delay = 0.0);
} // namespace kolsky::fem
