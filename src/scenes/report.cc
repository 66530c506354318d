#include <kolsky/core/input_error.h>
#include <kolsky/scenes/report.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

// Set by src/scenes/CMakeLists.txt: the interpreter and the script in the
// source tree; an installed kolsky finds the script beside itself instead.
#ifndef KOLSKY_REPORT_PYTHON
#  define KOLSKY_REPORT_PYTHON "/usr/bin/python3"
#endif
#ifndef KOLSKY_REPORT_SCRIPT
#  define KOLSKY_REPORT_SCRIPT ""
#endif

namespace kolsky::scenes
{
  namespace
  {
    namespace fs = std::filesystem;

    int report_error(const std::string &message)
    {
      std::cerr << "kolsky: error: report: " << message << std::endl;
      return core::exit_input_error;
    }

    /// <prefix>/share/kolsky/kolsky_report.py for <prefix>/bin/kolsky (what
    /// `cmake --install` lays out), else the source tree's.
    fs::path report_script()
    {
      std::error_code error;
      const fs::path self = fs::read_symlink("/proc/self/exe", error);
      if (!error)
        {
          const fs::path installed = self.parent_path().parent_path() / "share" / "kolsky" / "kolsky_report.py";
          if (fs::is_regular_file(installed, error))
            return installed;
        }
      return KOLSKY_REPORT_SCRIPT;
    }
  } // namespace

  int run_report(int argc, char **argv)
  {
    // argv: kolsky report RESULTS [--out DIR] [--x KEY]
    std::vector<std::string> args(argv + 2, argv + argc);
    std::string results;
    for (std::size_t i = 0; i < args.size(); ++i)
      {
        if (args[i] == "--out" || args[i] == "--x")
          {
            if (i + 1 == args.size() || args[i + 1].empty())
              return report_error(args[i] + " needs a value");
            ++i;
          }
        else if (args[i].rfind("--", 0) == 0)
          return report_error("unknown option '" + args[i] + "'; expected --out DIR or --x KEY");
        else if (results.empty())
          results = args[i];
        else
          return report_error("a second results folder '" + args[i] + "'; give one");
      }
    if (results.empty())
      return report_error("no results folder given: kolsky report RESULTS [--out DIR] [--x KEY]");
    const fs::path folder(results);
    const bool run = fs::is_regular_file(folder / "summary.json") && fs::is_regular_file(folder / "run.h5");
    const bool sweep = fs::is_regular_file(folder / "sweep.json");
    if (!run && !sweep)
      return report_error("'" + results + "' holds neither a run (summary.json and run.h5) nor a sweep (sweep.json)");

    const std::string python = KOLSKY_REPORT_PYTHON;
    if (::access(python.c_str(), X_OK) != 0)
      return report_error("no Python interpreter at " + python + " (install the Debian package python3)");
    const std::string script = report_script().string();
    if (script.empty() || !fs::is_regular_file(script))
      return report_error("the report script '" + script + "' is missing (reinstall kolsky)");

    std::vector<std::string> command{python, script};
    command.insert(command.end(), args.begin(), args.end());
    std::vector<char *> c_args;
    for (auto &a : command)
      c_args.push_back(a.data());
    c_args.push_back(nullptr);
    ::execv(python.c_str(), c_args.data());
    std::cerr << "kolsky: error: report: cannot start " << python << std::endl;
    return core::exit_internal;
  }
} // namespace kolsky::scenes
