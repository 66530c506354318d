#pragma once

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace kolsky::scenes
{
  /// Catches SIGINT and SIGTERM so that a running scene can stop cleanly
  /// (RunContext::stop_requested).
  void install_stop_handlers();

  struct Invocation
  {
    std::string parameter_file;
    std::vector<std::string> overrides; // "Sub/Entry=value"
    bool validate_only = false;
    bool quiet = false; ///< no progress line on stderr
    std::string command_line;
  };

  /// Reads, checks and (unless validate_only) runs the scene a parameter file
  /// names. Returns the process exit code (core::ExitCode); prints errors as
  /// one line on stderr.
  int run_parameter_file(const Invocation &invocation);

  /// Every entry of the scene the invocation names ("Sub/Entry") with the
  /// value a run of it takes: the file's, an override's or the default.
  /// InputError, as a run would give it, when the file is refused.
  std::map<std::string, std::string> resolved_entries(const Invocation &invocation);

  /// Prints every parameter of a scene with its default and documentation as
  /// a valid parameter file. Returns the exit code.
  int print_parameters(const std::string &scene, std::ostream &out);

  /// Prints the scenes this executable knows.
  void print_scene_list(std::ostream &out);
} // namespace kolsky::scenes
