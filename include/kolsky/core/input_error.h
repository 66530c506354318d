#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace kolsky::core
{
  /// Bad input: a parameter file, a value, a referenced file. The message is
  /// one line that names where the problem is and what was expected; main()
  /// prints it and exits with code 2.
  class InputError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// A run that had to stop before its end: NaN, energy growth, a signal. The
  /// results written so far are kept; main() exits with code 3.
  class RunAborted : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// A number as messages print it: four significant digits.
  inline std::string message_number(double v)
  {
    std::ostringstream s;
    s.precision(4);
    s << v;
    return s.str();
  }

  /// Exit codes of the kolsky executable.
  enum ExitCode : int
  {
    exit_ok          = 0,
    exit_input_error = 2,
    exit_run_aborted = 3,
    exit_internal    = 4,
  };
} // namespace kolsky::core
