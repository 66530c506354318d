#include <kolsky/core/input_error.h>
#include <kolsky/scenes/scene.h>

#include <csignal>

namespace kolsky::scenes
{
  namespace
  {
    volatile std::sig_atomic_t received_signal = 0;
  }

  void install_stop_handlers()
  {
    struct sigaction action = {};
    action.sa_handler = [](int signal) { received_signal = signal; };
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    // A closed terminal: the run ends as for SIGTERM, with its summary.
    sigaction(SIGHUP, &action, nullptr);
  }

  bool RunContext::stop_requested()
  {
    return received_signal != 0;
  }

  void RunContext::throw_if_stop_requested()
  {
    if (received_signal != 0)
      throw core::RunAborted(std::string("stopped by signal ") +
                             (received_signal == SIGINT ? "SIGINT" : received_signal == SIGHUP ? "SIGHUP" : "SIGTERM"));
  }
} // namespace kolsky::scenes
