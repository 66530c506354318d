#include <kolsky/core/input_error.h>
#include <kolsky/core/interrupt.h>
#include <kolsky/scenes/scene.h>

#include <csignal>

namespace kolsky::scenes
{
  void install_stop_handlers()
  {
    struct sigaction action = {};
    action.sa_handler = [](int signal) { core::stop_signal = signal; };
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    // A closed terminal: the run ends as for SIGTERM, with its summary.
    sigaction(SIGHUP, &action, nullptr);
  }

  bool RunContext::stop_requested()
  {
    return core::stop_requested();
  }

  void RunContext::throw_if_stop_requested()
  {
    if (core::stop_requested())
      throw core::RunAborted("stopped by signal " + core::stop_signal_name());
  }
} // namespace kolsky::scenes
