#pragma once

#include <unistd.h>

#include <chrono>
#include <iosfwd>
#include <string>

namespace kolsky::scenes
{
  /// How a run shows its progress on stderr.
  enum class ProgressMode
  {
    quiet,    ///< nothing (`kolsky --quiet`)
    terminal, ///< one line refreshed in place (carriage return)
    lines     ///< a line at a time, at a modest rate, so that logs stay short
  };

  /// `terminal` when stderr is a terminal, `lines` otherwise; `quiet` when
  /// asked. Inline: the frame calls it whichever scenes are built.
  inline ProgressMode progress_mode_for_stderr(bool quiet)
  {
    if (quiet)
      return ProgressMode::quiet;
    return ::isatty(STDERR_FILENO) ? ProgressMode::terminal : ProgressMode::lines;
  }

  /// A wall duration as a user reads it: 75 s as "1 min 15 s", 4000 s as
  /// "1 h 06 min".
  std::string duration_text(double seconds);

  /// The line a user watching a long run reads: the phase, the simulated
  /// time against the planned end, the share done, the wall time and an
  /// estimate of the time left. The estimate runs the rest of the phase at
  /// its pace so far, when the phase's end is planned; otherwise the rest of
  /// the run. Phases differ in cost by orders of magnitude (bars alone
  /// against bars and disc), so one pace is never carried into another.
  class ProgressLine
  {
  public:
    using clock_type = std::chrono::steady_clock;

    /// `end_time` is the simulated time the run plans to reach [s];
    /// `line_interval` the wall seconds between lines in `lines` mode.
    ProgressLine(std::ostream &out, ProgressMode mode, std::string scene, double end_time,
                 double line_interval = 15.0);
    ~ProgressLine();
    ProgressLine(const ProgressLine &) = delete;
    ProgressLine &operator=(const ProgressLine &) = delete;

    /// `planned_end`: the simulated time the phase plans to end at, NaN
    /// when not known.
    void start_phase(const std::string &name, double t, double planned_end);
    /// Writes the line when it is due (cheap otherwise).
    void update(double t, clock_type::time_point now);
    /// `lines`: a line for the finished phase; `terminal`: clears the line,
    /// so that what the scene prints next starts on a clean line.
    void end_phase(double t);

    /// The text of the line at simulated time t and wall time `now`; a
    /// finished phase's line says so instead of estimating the time left.
    std::string text(double t, clock_type::time_point now, bool phase_done = false) const;

  private:
    void write(double t, clock_type::time_point now);
    void clear();

    std::ostream &out_;
    ProgressMode mode_;
    std::string scene_, phase_;
    double end_time_;
    clock_type::duration interval_;
    clock_type::time_point start_, phase_start_, next_write_;
    double phase_t0_ = 0, phase_end_ = 0;
    std::size_t written_width_ = 0;
  };
} // namespace kolsky::scenes
