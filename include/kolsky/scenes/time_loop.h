#pragma once

// The time loop every scene runs: a stepping process advanced through named
// phases, each with its own step and end condition, the samplers called
// after every step, the stop request checked, and the progress line kept.
// What a scene records, and when, is in its samplers; the loop itself
// computes nothing, so the order of the floating-point work is the scene's.

#include <kolsky/io/results_file.h>
#include <kolsky/scenes/progress.h>
#include <kolsky/scenes/scene.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace kolsky::core
{
  class BinaryWriter;
  class BinaryReader;
} // namespace kolsky::core

namespace kolsky::scenes
{
  /// Called after a step with the simulated time reached.
  using Sampler = std::function<void(double t)>;

  /// One stretch of a run: "bars alone until the front nears the specimen",
  /// "coupled", "platens closing".
  struct Phase
  {
    std::string name; ///< shown on the progress line
    /// Checked before every step with the time reached: the phase goes on
    /// while it returns true.
    std::function<bool(double t)> goes_on;
    /// The simulated time the phase plans to end at, for the progress
    /// line's estimate of the time left in it; NaN when only the run's end
    /// is known (the estimate then covers the rest of the run).
    double planned_end = std::numeric_limits<double>::quiet_NaN();
    /// Advances the process by one step; returns the time reached.
    std::function<double()> step;
    /// After every step, after the loop's own samplers, in this order. A
    /// sampler may throw core::RunAborted (a guard on the state).
    std::vector<Sampler> samplers;
    /// Called before a core::RunAborted leaves the phase, to keep what the
    /// run has so far beside the flushed series (optional).
    std::function<void()> on_abort;
  };

  /// Wall time of a phase [s], the part of it spent in the samplers, and
  /// its steps.
  struct PhaseTiming
  {
    double wall = 0, sampling = 0;
    std::uint64_t steps = 0;
  };

  class TimeLoop
  {
  public:
    /// `end_time`: the simulated time the run plans to reach, for the share
    /// done (a run that may end early, at failure, plans its limit);
    /// `start_time`: the time the process starts at.
    TimeLoop(const RunContext &ctx, const std::string &scene, double end_time, double start_time = 0.0);

    /// A sampler of every phase, called before the phase's own.
    void add_sampler(Sampler sampler);

    /// Runs `phase` until its end condition, checking the stop request
    /// after every step (core::RunAborted).
    PhaseTiming run(const Phase &phase);

    /// The simulated time reached.
    double time() const { return t_; }

  private:
    ProgressLine progress_;
    std::vector<Sampler> samplers_;
    double t_;
  };

  /// Samples a set of signals at t_k = k * interval from a stepping
  /// process, interpolating linearly between the states before and after
  /// each step, so that the record is uniform whatever the time step.
  class UniformSampler
  {
  public:
    UniformSampler(io::TimeSeries &series, double interval)
      : series_(series)
      , interval_(interval)
    {}
    /// Call with the state after every step (t increasing).
    void add(double t, const std::vector<double> &values);
    const std::vector<double> &times() const { return times_; }
    const std::vector<double> &column(std::size_t i) const { return columns_[i]; }
    /// The clock, the last state and the record so far, for a checkpoint;
    /// a restored sampler appends the rows after them to its series.
    void save_state(core::BinaryWriter &out) const;
    void restore_state(core::BinaryReader &in);

  private:
    io::TimeSeries &series_;
    double interval_;
    double next_ = 0, previous_t_ = 0;
    std::vector<double> previous_, times_;
    std::vector<std::vector<double>> columns_;
  };

  /// Calls `record(t)` at the first step at or after each of first,
  /// first + interval, first + 2 interval, ... (the DEM series' rule: one
  /// row per interval, at a step's own state, not interpolated). `also`,
  /// when given, records as well at a step where it returns true (a run's
  /// last state at failure), moving the schedule on.
  Sampler every_interval(double first, double interval, std::function<void(double)> record,
                         std::function<bool()> also = {});

  /// Calls `record(t)` after every n-th step of the sampler's own count.
  Sampler every_steps(std::uint64_t n, std::function<void(double)> record);

  /// Calls `write(k, t)` once for each scheduled time (sorted) that
  /// `t - origin` has reached, k counting from 0 (snapshots).
  Sampler at_times(std::vector<double> times, double origin, std::function<void(unsigned, double)> write);
} // namespace kolsky::scenes
