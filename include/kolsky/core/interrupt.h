#pragma once

#include <kolsky/core/input_error.h>

#include <csignal>
#include <string>

namespace kolsky::core
{
  /// The signal (SIGINT, SIGTERM, SIGHUP) that asked the run to stop, or 0.
  /// The executable's signal handler sets it (scenes/scene.cc); any long
  /// loop of any module may read it, so that a stop is heeded within a
  /// second whatever the run is doing, building a specimen as well as
  /// stepping it.
  inline volatile std::sig_atomic_t stop_signal = 0;

  inline bool stop_requested() { return stop_signal != 0; }

  /// "SIGINT", "SIGTERM" or "SIGHUP".
  inline std::string stop_signal_name()
  {
    return stop_signal == SIGINT ? "SIGINT" : stop_signal == SIGHUP ? "SIGHUP" : "SIGTERM";
  }

  /// Throws RunAborted "stopped by signal SIG... while <activity>" when a
  /// stop was requested. Cheap enough to call at every item of a loop; not
  /// from inside a parallel region (an exception must not leave one).
  inline void throw_if_stop_requested(const char *activity)
  {
    if (stop_signal != 0)
      throw RunAborted("stopped by signal " + stop_signal_name() + " while " + activity);
  }
} // namespace kolsky::core
