#include <kolsky/scenes/progress.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace kolsky::scenes
{
  std::string duration_text(double seconds)
  {
    const long s = std::lround(std::max(0.0, seconds));
    char buffer[32];
    if (s < 60)
      std::snprintf(buffer, sizeof buffer, "%ld s", s);
    else if (s < 3600)
      std::snprintf(buffer, sizeof buffer, "%ld min %02ld s", s / 60, s % 60);
    else
      std::snprintf(buffer, sizeof buffer, "%ld h %02ld min", s / 3600, (s / 60) % 60);
    return buffer;
  }

  namespace
  {
    /// A simulated time in the unit that reads best (us for the SHPB's waves).
    std::string sim_time_text(double t)
    {
      std::ostringstream out;
      out.setf(std::ios::fixed);
      if (std::abs(t) < 1e-3)
        out.precision(1), out << t * 1e6 << " us";
      else
        out.precision(3), out << t * 1e3 << " ms";
      return out.str();
    }

    /// Terminal lines are refreshed often enough to look alive.
    constexpr double terminal_interval = 0.5;
  } // namespace

  ProgressLine::ProgressLine(std::ostream &out, ProgressMode mode, std::string scene, double end_time,
                             double line_interval)
    : out_(out)
    , mode_(mode)
    , scene_(std::move(scene))
    , end_time_(end_time)
    , interval_(std::chrono::duration_cast<clock_type::duration>(
        std::chrono::duration<double>(mode == ProgressMode::terminal ? terminal_interval : line_interval)))
    , start_(clock_type::now())
    , phase_start_(start_)
    , next_write_(start_ + interval_)
  {}

  ProgressLine::~ProgressLine()
  {
    clear();
  }

  void ProgressLine::start_phase(const std::string &name, double t, double planned_end)
  {
    phase_ = name;
    phase_t0_ = t;
    phase_end_ = planned_end;
    phase_start_ = clock_type::now();
    if (mode_ == ProgressMode::terminal)
      write(t, phase_start_);
  }

  void ProgressLine::update(double t, clock_type::time_point now)
  {
    if (mode_ != ProgressMode::quiet && now >= next_write_)
      write(t, now);
  }

  void ProgressLine::end_phase(double t)
  {
    if (mode_ == ProgressMode::lines && t != phase_t0_) // a phase that took no step says nothing
      {
        out_ << text(t, clock_type::now(), true) << std::endl;
        next_write_ = clock_type::now() + interval_;
      }
    clear();
  }

  std::string ProgressLine::text(double t, clock_type::time_point now, bool phase_done) const
  {
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double phase_wall = std::chrono::duration<double>(now - phase_start_).count();
    const double share = end_time_ > 0 ? std::clamp(t / end_time_, 0.0, 1.0) : 0.0;
    std::ostringstream line;
    line << scene_ << ": " << phase_ << (phase_done ? " done" : "") << ", t = " << sim_time_text(t) << " of "
         << sim_time_text(end_time_) << " (" << std::lround(100 * share) << " %), wall " << duration_text(wall);
    const bool phase_end_planned = std::isfinite(phase_end_) && phase_end_ < end_time_;
    const double estimate_end = phase_end_planned ? phase_end_ : end_time_;
    if (!phase_done && t > phase_t0_ && phase_wall > 0)
      line << ", about " << duration_text(std::max(0.0, estimate_end - t) * phase_wall / (t - phase_t0_)) << " left"
           << (phase_end_planned ? " in this phase" : "");
    return line.str();
  }

  void ProgressLine::write(double t, clock_type::time_point now)
  {
    if (mode_ == ProgressMode::quiet)
      return;
    const std::string line = text(t, now);
    if (mode_ == ProgressMode::terminal)
      {
        // Pad over the end of a longer previous line.
        out_ << '\r' << line << std::string(written_width_ > line.size() ? written_width_ - line.size() : 0, ' ')
             << std::flush;
        written_width_ = line.size();
      }
    else
      out_ << line << std::endl;
    next_write_ = now + interval_;
  }

  void ProgressLine::clear()
  {
    if (mode_ == ProgressMode::terminal && written_width_ > 0)
      {
        out_ << '\r' << std::string(written_width_, ' ') << '\r' << std::flush;
        written_width_ = 0;
      }
  }
} // namespace kolsky::scenes
