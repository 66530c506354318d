// The kolsky executable: a thin dispatcher over the scenes, the parameter
// tools and the benchmarks.
#include <kolsky/core/input_error.h>
#include <kolsky/io/results_file.h>
#include <kolsky/scenes/frame.h>
#include <kolsky/scenes/report.h>
#include <kolsky/scenes/sweep.h>
#include <kolsky/version.h>

#if KOLSKY_HAVE_CALIBRATE
#  include <kolsky/scenes/calibrate.h>
#endif
#if KOLSKY_HAVE_DEM
#  include <kolsky/dem/benchmark.h>
#endif
#if KOLSKY_HAVE_FEM
#  include <kolsky/fem/benchmark.h>
#endif

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

namespace
{
  void print_usage(std::ostream &out)
  {
    out << "kolsky " << KOLSKY_VERSION << " (" << KOLSKY_GIT_REVISION << ")\n"
        << "usage:\n"
        << "  kolsky FILE.prm [--set Sub/Entry=VALUE ...] [--quiet]\n"
        << "                                                 run the scene the file names; a progress line\n"
        << "                                                 (phase, simulated time, share done, wall time,\n"
        << "                                                 time left) goes to stderr unless --quiet\n"
        << "  kolsky --validate FILE.prm [--set ...]         check a parameter file without running it\n"
        << "  kolsky --print-params SCENE                    every parameter of SCENE with its default\n"
        << "  kolsky --list-scenes                           the scenes this executable has\n"
        << "  kolsky sweep SWEEP.prm [--jobs N] [--validate] one scene over lists of values and seeds, several\n"
        << "                                                 cases at once (and over MPI ranks under mpirun);\n"
        << "                                                 resumes when run again (doc/sweep.md)\n"
        << "  kolsky report RESULTS [--out DIR] [--x KEY]    figures and an HTML page of a run's or a sweep's\n"
        << "                                                 results (default DIR: RESULTS/report; doc/report.md)\n"
        << "  kolsky calibrate CALIBRATION.prm [--jobs N] [--validate]\n"
        << "                                                 adjust named micro-parameters until quasi-static\n"
        << "                                                 scenes reach target summary values, report their\n"
        << "                                                 spread over seeds, write the calibrated files\n"
        << "                                                 (doc/calibrate.md)\n"
        << "  kolsky csv RUN.h5 SERIES [OUT.csv]             a time series of run.h5 as CSV\n"
        << "  kolsky analyze-shpb RECORD.csv SETUP.prm [--set ...]\n"
        << "                                                 three-wave analysis of recorded gauge signals\n"
        << "                                                 (SETUP.prm: `kolsky --print-params analyze_shpb`)\n"
        << "  kolsky bench dem [--particles N] [--steps S] [--threads T]\n"
        << "                                                 DEM step speed on a bonded hexagonal lattice\n"
        << "  kolsky bench particle-bar [--particles N] [--steps S] [--threads T]\n"
        << "                                                 particle-bar step speed against memory speed\n"
        << "  kolsky bench fem [--model M] [--order P] [--cells N] [--steps S] [--threads T]\n"
        << "                                                 FEM bar stiffness: sparse matrix against matrix-free\n"
        << "  kolsky --version | --help\n"
        << "exit codes: 0 done, 2 bad input, 3 run stopped early (results kept), 4 internal error\n"
        << "scenes:\n";
    kolsky::scenes::print_scene_list(out);
  }

  /// OpenMP's threads wait for work by spinning unless told otherwise, and
  /// its runtime reads how when it loads, before main. Beside another busy
  /// process a thread that spins holds a core that the thread it waits for
  /// needs: a coupled particle-bar run on 2 threads took 167 s beside one
  /// other job against 6.4 s with waiting threads asleep. So kolsky runs
  /// with OMP_WAIT_POLICY=passive unless the environment sets a policy: it
  /// sets it and starts itself again (same process, same arguments).
  void wait_passively_unless_told(char **argv)
  {
    if (std::getenv("OMP_WAIT_POLICY") != nullptr)
      return;
    ::setenv("OMP_WAIT_POLICY", "passive", 1);
    ::execv("/proc/self/exe", argv); // returns only when it failed: run on as we are
  }

  int usage_error(const std::string &message)
  {
    std::cerr << "kolsky: error: " << message << " (kolsky --help shows the usage)" << std::endl;
    return kolsky::core::exit_input_error;
  }

  /// The largest value a bench option takes: what fits its type, and for
  /// the sizes what this machine's memory holds (a DEM particle with its
  /// contacts takes about 360 B; a bar cell with its dofs well under 1 kB).
  unsigned long largest_bench_value(const std::string &option)
  {
    if (option == "--particles")
      return 20'000'000;
    if (option == "--cells")
      return 10'000'000;
    if (option == "--threads")
      return 256;
    return 1'000'000'000; // --steps, an unsigned count
  }

  /// Reads the value of option args[i] as a whole number in [1, its largest];
  /// otherwise sets `error` to the usage error and returns false.
  bool positive_value(const std::string &module, const std::vector<std::string> &args, std::size_t i,
                      unsigned long &value, int &error)
  {
    if (i + 1 >= args.size())
      {
        error = usage_error("bench " + module + ": " + args[i] + " needs a value");
        return false;
      }
    const std::string &text = args[i + 1];
    const unsigned long largest = largest_bench_value(args[i]);
    const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
    if (!digits)
      {
        error = usage_error("bench " + module + ": " + args[i] + " '" + text + "': expected a positive whole number");
        return false;
      }
    // More significant digits than the largest value has are too large
    // whatever they say (and would overflow the conversion).
    const std::string significant = text.substr(std::min(text.find_first_not_of('0'), text.size()));
    const bool too_large =
      significant.size() > std::to_string(largest).size() || (!significant.empty() && std::stoul(significant) > largest);
    value = too_large || significant.empty() ? 0 : std::stoul(significant);
    if (too_large || value == 0)
      {
        error = usage_error("bench " + module + ": " + args[i] + " '" + text + "': expected a whole number from 1 to " +
                            std::to_string(largest) + (too_large ? " (the size asked for is larger)" : ""));
        return false;
      }
    return true;
  }

  /// `kolsky bench MODULE [--name value ...]`: prints `name = value unit` lines.
  int bench(const std::vector<std::string> &args)
  {
    if (args.size() < 2)
      return usage_error("bench takes a benchmark name: dem, particle-bar, fem");
    int error = 0;
#if KOLSKY_HAVE_DEM
    if (args[1] == "dem" || args[1] == "particle-bar")
      {
        kolsky::dem::BenchmarkOptions options;
        const bool bar = args[1] == "particle-bar";
        if (bar)
          options.particles = 1'875'000, options.steps = 200; // the paper's incident bar
        for (std::size_t i = 2; i < args.size(); i += 2)
          {
            unsigned long value = 0;
            if (!positive_value(args[1], args, i, value, error))
              return error;
            if (args[i] == "--particles")
              options.particles = value;
            else if (args[i] == "--steps")
              options.steps = unsigned(value);
            else if (args[i] == "--threads")
              options.threads = unsigned(value);
            else
              return usage_error("bench " + args[1] + ": unknown option '" + args[i] +
                                 "'; expected --particles, --steps or --threads");
          }
        if (bar)
          kolsky::dem::run_particle_bar_benchmark(options, std::cout);
        else
          kolsky::dem::run_benchmark(options, std::cout);
        return kolsky::core::exit_ok;
      }
#endif
#if KOLSKY_HAVE_FEM
    if (args[1] == "fem")
      {
        kolsky::fem::BenchmarkOptions options;
        for (std::size_t i = 2; i < args.size(); i += 2)
          {
            if (args[i] == "--model" && i + 1 < args.size())
              {
                try
                  {
                    options.models = {kolsky::fem::parse_bar_model(args[i + 1])};
                  }
                catch (const std::invalid_argument &e)
                  {
                    return usage_error(std::string("bench fem: ") + e.what());
                  }
                continue;
              }
            unsigned long value = 0;
            if (!positive_value("fem", args, i, value, error))
              return error;
            if (args[i] == "--order" && value <= 4)
              options.orders = {unsigned(value)};
            else if (args[i] == "--order")
              return usage_error("bench fem: --order " + args[i + 1] + ": the element order is 1..4");
            else if (args[i] == "--cells")
              options.cells = unsigned(value);
            else if (args[i] == "--steps")
              options.steps = unsigned(value);
            else if (args[i] == "--threads")
              options.threads = unsigned(value);
            else
              return usage_error("bench fem: unknown option '" + args[i] +
                                 "'; expected --model, --order, --cells, --steps or --threads");
          }
        kolsky::fem::run_benchmark(options, std::cout);
        return kolsky::core::exit_ok;
      }
#endif
    return usage_error("bench: no benchmark '" + args[1] + "' in this build; expected: dem, particle-bar, fem");
  }

  int export_csv(const std::vector<std::string> &args)
  {
    if (args.size() < 3 || args.size() > 4)
      return usage_error("csv takes RUN.h5 SERIES [OUT.csv]");
    try
      {
        if (args.size() == 4)
          {
            std::ofstream out(args[3]);
            if (!out)
              return usage_error("csv: cannot write '" + args[3] + "'");
            kolsky::io::export_series_csv(args[1], args[2], out);
          }
        else
          kolsky::io::export_series_csv(args[1], args[2], std::cout);
      }
    catch (const std::exception &e)
      {
        std::cerr << "kolsky: error: " << e.what() << std::endl;
        return kolsky::core::exit_input_error;
      }
    return kolsky::core::exit_ok;
  }
} // namespace

int main(int argc, char **argv)
{
  wait_passively_unless_told(argv);
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty())
    {
      print_usage(std::cerr);
      return kolsky::core::exit_input_error;
    }
  const std::string &first = args.front();
  if (first == "--help" || first == "-h")
    {
      print_usage(std::cout);
      return kolsky::core::exit_ok;
    }
  if (first == "--version")
    {
      std::cout << "kolsky " << KOLSKY_VERSION << " (" << KOLSKY_GIT_REVISION << ")" << std::endl;
      return kolsky::core::exit_ok;
    }
  if (first == "--list-scenes")
    {
      kolsky::scenes::print_scene_list(std::cout);
      return kolsky::core::exit_ok;
    }
  if (first == "--print-params")
    {
      if (args.size() != 2)
        return usage_error("--print-params takes one scene name");
      return kolsky::scenes::print_parameters(args[1], std::cout);
    }
  if (first == "csv")
    return export_csv(args);
  if (first == "sweep")
    return kolsky::scenes::run_sweep(argc, argv);
  if (first == "report")
    return kolsky::scenes::run_report(argc, argv);
  if (first == "calibrate")
#if KOLSKY_HAVE_CALIBRATE
    return kolsky::scenes::run_calibrate(argc, argv);
#else
    return usage_error("calibrate: this build has no analysis module, which calibrate takes its steps from");
#endif
  if (first == "bench")
    return bench(args);

  kolsky::scenes::Invocation invocation;
  for (int i = 0; i < argc; ++i)
    invocation.command_line += (i ? " " : "") + std::string(argv[i]);
  std::size_t first_option = 0;
  if (first == "analyze-shpb")
    {
      // The record is named on the command line; the rest is the
      // analyze_shpb scene with Record/File set to it.
      if (args.size() < 3)
        return usage_error("analyze-shpb takes RECORD.csv SETUP.prm");
      invocation.overrides.push_back("Scene=analyze_shpb");
      invocation.overrides.push_back("Record/File=" + std::filesystem::absolute(args[1]).string());
      invocation.parameter_file = args[2];
      first_option = 3;
    }
  for (std::size_t i = first_option; i < args.size(); ++i)
    {
      if (args[i] == "--validate")
        invocation.validate_only = true;
      else if (args[i] == "--quiet")
        invocation.quiet = true;
      else if (args[i] == "--set")
        {
          if (i + 1 == args.size())
            return usage_error("--set needs Sub/Entry=VALUE");
          invocation.overrides.push_back(args[++i]);
        }
      else if (args[i].rfind("--", 0) == 0)
        return usage_error("unknown option '" + args[i] + "'");
      else if (invocation.parameter_file.empty())
        invocation.parameter_file = args[i];
      else
        return usage_error("a second parameter file '" + args[i] + "'; give one");
    }
  if (invocation.parameter_file.empty())
    return usage_error("no parameter file given");
  return kolsky::scenes::run_parameter_file(invocation);
}
