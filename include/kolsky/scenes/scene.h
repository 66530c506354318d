#pragma once

#include <kolsky/core/parameters.h>
#include <kolsky/io/results_file.h>
#include <kolsky/io/summary.h>
#include <kolsky/scenes/progress.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace kolsky::scenes
{
  /// What a running scene writes into and asks of the frame.
  struct RunContext
  {
    io::ResultsFile &results;
    io::Summary &summary;
    /// The results folder (exists and is writable); fields and images go here.
    std::filesystem::path output_folder;
    /// Worker threads the run may use (>= 1).
    unsigned threads = 1;
    /// How the time loop shows its progress on stderr.
    ProgressMode progress = ProgressMode::quiet;

    /// True once SIGINT or SIGTERM arrived. The time loop (time_loop.h)
    /// checks it after every step and then throws core::RunAborted; the
    /// frame keeps what was written.
    static bool stop_requested();
    /// Throws core::RunAborted naming the signal when a stop was requested.
    static void throw_if_stop_requested();
  };

  /// A simulation set up from a parameter file. The frame calls, in order:
  /// declare_parameters, (file parsed), parse_parameters, and then run unless
  /// only validating. parse_parameters reads and checks every value and every
  /// referenced file, and writes nothing, so that bad input never leaves a
  /// half-written results folder.
  class Scene
  {
  public:
    virtual ~Scene() = default;
    /// Declares only the subsections of the components this scene uses.
    virtual void declare_parameters(core::ParameterSet &prm) const = 0;
    /// Reads and checks the values; throws core::InputError (prm.fail).
    virtual void parse_parameters(const core::ParameterSet &prm) = 0;
    /// Runs the scene. Time series go to context.results, scalar results to
    /// context.summary (keys with units). May throw core::RunAborted.
    virtual void run(RunContext &context) = 0;
    /// Builds what the run builds before its first step and makes the checks
    /// that need it (the stable steps, the travel of driven walls), without
    /// simulating; core::InputError as the run would raise it. `--validate`
    /// calls it with a context whose files go to a scratch folder, so that a
    /// file it passes does not fail at start-up. The default builds nothing.
    virtual void check_before_run(RunContext &context) { (void)context; }
    /// The time series run() writes with the parsed parameters, by name:
    /// `Output/CSV series` is checked against them before the run, and the
    /// frame checks that a completed run wrote these and no others.
    virtual std::vector<std::string> series_names() const = 0;
  };

  struct SceneInfo
  {
    std::string name;
    std::string description;
    std::function<std::unique_ptr<Scene>()> make;
  };

  /// The scenes this executable knows, in the order `--help` lists them.
  const std::vector<SceneInfo> &scene_list();
  /// The scene of that name, or nullptr.
  const SceneInfo *find_scene(const std::string &name);
} // namespace kolsky::scenes
