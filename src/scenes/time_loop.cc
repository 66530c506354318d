#include <kolsky/core/binary_record.h>
#include <kolsky/core/input_error.h>
#include <kolsky/scenes/time_loop.h>

#include <algorithm>
#include <iostream>
#include <memory>

namespace kolsky::scenes
{
  TimeLoop::TimeLoop(const RunContext &ctx, const std::string &scene, double end_time, double start_time)
    : progress_(std::cerr, ctx.progress, scene, end_time)
    , t_(start_time)
  {}

  void TimeLoop::add_sampler(Sampler sampler)
  {
    samplers_.push_back(std::move(sampler));
  }

  PhaseTiming TimeLoop::run(const Phase &phase)
  {
    using clock_type = ProgressLine::clock_type;
    PhaseTiming timing;
    const auto start = clock_type::now();
    progress_.start_phase(phase.name, t_, phase.planned_end);
    try
      {
        while (phase.goes_on(t_))
          {
            t_ = phase.step();
            ++timing.steps;
            const auto sampled_from = clock_type::now();
            for (const Sampler &s : samplers_)
              s(t_);
            for (const Sampler &s : phase.samplers)
              s(t_);
            RunContext::throw_if_stop_requested();
            const auto now = clock_type::now();
            timing.sampling += std::chrono::duration<double>(now - sampled_from).count();
            progress_.update(t_, now);
          }
      }
    catch (const core::RunAborted &)
      {
        progress_.end_phase(t_);
        if (phase.on_abort)
          phase.on_abort();
        throw;
      }
    progress_.end_phase(t_);
    timing.wall = std::chrono::duration<double>(clock_type::now() - start).count();
    return timing;
  }

  void UniformSampler::add(double t, const std::vector<double> &values)
  {
    if (!previous_.empty())
      while (next_ <= t + 1e-12 * interval_)
        {
          const double w = t > previous_t_ ? (next_ - previous_t_) / (t - previous_t_) : 1.0;
          std::vector<double> row{next_};
          for (std::size_t i = 0; i < values.size(); ++i)
            row.push_back((1 - w) * previous_[i] + w * values[i]);
          series_.append(row);
          for (std::size_t i = 0; i < values.size(); ++i)
            columns_[i].push_back(row[i + 1]);
          times_.push_back(next_);
          next_ = double(times_.size()) * interval_;
        }
    else
      columns_.resize(values.size());
    previous_ = values;
    previous_t_ = t;
  }

  void UniformSampler::save_state(core::BinaryWriter &out) const
  {
    out.pod(next_), out.pod(previous_t_), out.vec(previous_), out.vec(times_);
    out.pod(std::uint64_t(columns_.size()));
    for (const std::vector<double> &c : columns_)
      out.vec(c);
  }

  void UniformSampler::restore_state(core::BinaryReader &in)
  {
    in.pod(next_), in.pod(previous_t_), in.vec(previous_), in.vec(times_);
    std::uint64_t n = 0;
    in.pod(n);
    columns_.assign(std::size_t(std::min<std::uint64_t>(n, previous_.size())), {});
    for (std::vector<double> &c : columns_)
      in.vec(c);
  }

  Sampler every_interval(double first, double interval, std::function<void(double)> record,
                         std::function<bool()> also)
  {
    auto next = std::make_shared<double>(first);
    return [next, interval, record = std::move(record), also = std::move(also)](double t) {
      if (t >= *next || (also && also()))
        {
          *next += interval;
          record(t);
        }
    };
  }

  Sampler every_steps(std::uint64_t n, std::function<void(double)> record)
  {
    auto count = std::make_shared<std::uint64_t>(0);
    return [count, n, record = std::move(record)](double t) {
      if (++*count % n == 0)
        record(t);
    };
  }

  Sampler at_times(std::vector<double> times, double origin, std::function<void(unsigned, double)> write)
  {
    auto next = std::make_shared<unsigned>(0);
    return [next, times = std::move(times), origin, write = std::move(write)](double t) {
      while (*next < times.size() && t - origin >= times[*next])
        write((*next)++, t);
    };
  }
} // namespace kolsky::scenes
