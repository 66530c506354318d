#include <kolsky/core/input_error.h>
#include <kolsky/scenes/frame.h>
#include <kolsky/scenes/scene.h>
#include <kolsky/version.h>

#include <deal.II/base/multithread_info.h>

#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>

namespace kolsky::scenes
{
  namespace
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::Selection;

    std::string scene_names(const std::string &separator)
    {
      std::string names;
      for (const SceneInfo &s : scene_list())
        names += (names.empty() ? "" : separator) + s.name;
      return names;
    }

    /// The frame's own entries: which scene, how many threads, where the
    /// results go. Every scene file has them; the rest belongs to the scene.
    struct FrameSettings
    {
      std::string scene;
      unsigned threads = 1;
      std::filesystem::path output_folder;
      std::string folder_setting; // core::ParameterSet::setting of Output/Folder, for messages
      double flush_interval = 5.0;
      std::vector<std::string> csv_series;

      static void declare(core::ParameterSet &prm, const std::string &scene)
      {
        prm.declare("Scene", scene, Selection(scene_names("|")),
                    "The scene to run. Each scene declares only the subsections of the components it uses; "
                    "`kolsky --print-params SCENE` lists them.");
        prm.declare("Threads", "0", Integer(0, 1024),
                    "Worker threads for the force and update loops; 0 takes every core of the machine.");
        auto output = prm.subsection("Output");
        prm.declare("Folder", "results/" + scene, Anything(),
                    "The results folder, relative to the working directory when relative. It receives run.h5 "
                    "(parameters, time series, logs), summary.json (scalar results with units) and any "
                    "requested fields and images. Created when missing; files of an earlier run are replaced.");
        prm.declare("Flush interval", "5", Double(0),
                    "Wall-clock seconds between flushes of run.h5. A run killed by SIGKILL keeps everything up "
                    "to the last flush; 0 flushes at every output step.");
        prm.declare("CSV series", "", Anything(),
                    "Comma-separated names of time series to export as <folder>/<series>.csv at the end of "
                    "the run, or 'all'. `kolsky csv run.h5 SERIES` exports any series later.");
      }

      void parse(const core::ParameterSet &prm)
      {
        scene = prm.get("Scene");
        const long requested = prm.get_integer("Threads");
        threads = requested == 0 ? unsigned(std::max(1, omp_get_num_procs())) : unsigned(requested);
        auto output = prm.subsection("Output");
        const std::string folder = prm.get("Folder");
        prm.require(!folder.empty(), "Folder", "expected the path of a results folder");
        output_folder = folder;
        folder_setting = prm.setting("Folder");
        check_writable(prm);
        flush_interval = prm.get_double("Flush interval");
        csv_series = prm.get_list("CSV series");
      }

      /// The folder either exists as a writable folder, or its nearest
      /// existing ancestor is one (so that it can be created).
      void check_writable(const core::ParameterSet &prm) const
      {
        std::error_code ec;
        std::filesystem::path probe = std::filesystem::absolute(output_folder, ec);
        if (std::filesystem::exists(probe, ec) && !std::filesystem::is_directory(probe, ec))
          prm.fail("Folder", "this path is a file, not a folder: choose another results folder");
        while (!probe.empty() && !std::filesystem::exists(probe, ec))
          probe = probe.parent_path();
        if (probe.empty() || !std::filesystem::is_directory(probe, ec))
          prm.fail("Folder", "cannot be created: '" + probe.string() + "' is not a folder");
        if (::access(probe.c_str(), W_OK | X_OK) != 0)
          prm.fail("Folder", "cannot be written: '" + probe.string() + "' is not writable; choose a folder you can write to");
      }
    };

    std::string utc_now()
    {
      const std::time_t now = std::time(nullptr);
      char buffer[32];
      std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
      return buffer;
    }

    struct Prepared
    {
      core::ParameterFile file;
      core::ParameterSet prm;
      std::unique_ptr<Scene> scene;
      FrameSettings settings;
    };

    std::unique_ptr<Prepared> prepare(const Invocation &invocation)
    {
      core::ParameterFile file = core::ParameterFile::read(invocation.parameter_file);
      for (const auto &o : invocation.overrides)
        file.add_override(o);
      std::string scene_name = file.top_level_value("Scene");
      for (const auto &o : file.overrides())
        if (o.subsections.empty() && o.entry == "Scene")
          scene_name = o.value;
      if (scene_name.empty())
        throw core::InputError(file.name() + ": no 'set Scene = ...' line at the top level; expected one of: " +
                               scene_names(", "));
      const SceneInfo *info = find_scene(scene_name);
      if (!info)
        {
          unsigned line = 0;
          for (const auto &s : file.statements())
            if (s.subsections.empty() && s.entry == "Scene")
              line = s.line;
          throw core::InputError(file.name() + ":" + std::to_string(line) + ": Scene = '" + scene_name +
                                 "': expected one of: " + scene_names(", "));
        }
      auto prepared = std::unique_ptr<Prepared>(
        new Prepared{std::move(file), core::ParameterSet("scene '" + scene_name + "'"), info->make(), {}});
      prepared->prm.attach(prepared->file);
      FrameSettings::declare(prepared->prm, scene_name);
      prepared->scene->declare_parameters(prepared->prm);
      prepared->prm.parse(prepared->file);
      prepared->settings.parse(prepared->prm);
      prepared->scene->parse_parameters(prepared->prm);
      return prepared;
    }

    void export_csv(const FrameSettings &settings, const io::ResultsFile &results)
    {
      std::vector<std::string> names = settings.csv_series;
      if (names.size() == 1 && names.front() == "all")
        names = io::list_series(results.path());
      for (const auto &name : names)
        {
          std::ofstream out(settings.output_folder / (name + ".csv"));
          io::export_series_csv(results.path(), name, out);
        }
    }
  } // namespace

  namespace
  {
    /// Reads and checks the parameter file; prints an input error as one
    /// line on stderr and returns nullptr then.
    std::unique_ptr<Prepared> prepare_or_report(const Invocation &invocation)
    {
      try
        {
          return prepare(invocation);
        }
      catch (const core::InputError &e)
        {
          std::cerr << "kolsky: error: " << e.what() << std::endl;
        }
      catch (const dealii::ExceptionBase &e)
        {
          std::ostringstream info;
          e.print_info(info);
          std::string text = info.str();
          std::replace(text.begin(), text.end(), '\n', ' ');
          std::cerr << "kolsky: error: " << invocation.parameter_file << ": " << text << std::endl;
        }
      return nullptr;
    }

    /// The run's inputs and provenance, at the top of run.h5.
    void write_inputs(io::ResultsFile &results, const Prepared &prepared, const Invocation &invocation)
    {
      const FrameSettings &settings = prepared.settings;
      results.write_text("/input/parameters.prm", prepared.file.text());
      results.write_text("/input/overrides", prepared.file.overrides_text());
      results.write_text("/input/resolved.prm", prepared.prm.resolved_text());
      results.write_text("/input/parameter_file", std::filesystem::absolute(prepared.file.name()).string());
      results.write_attribute("/", "kolsky_version", KOLSKY_VERSION);
      results.write_attribute("/", "git_revision", KOLSKY_GIT_REVISION);
      results.write_attribute("/", "start_time_utc", utc_now());
      results.write_attribute("/", "scene", settings.scene);
      results.write_attribute("/", "command_line", invocation.command_line);
      results.write_attribute("/", "threads", std::to_string(settings.threads));
      results.flush();
    }

    struct Outcome
    {
      int code = core::exit_ok;
      std::string status = "completed", reason;
    };

    /// Runs the scene; a stop, bad input found while running, or a failure
    /// becomes the outcome, so that the frame still writes the summary.
    Outcome run_scene(Scene &scene, RunContext &context)
    {
      try
        {
          scene.run(context);
        }
      catch (const core::RunAborted &e)
        {
          return {core::exit_run_aborted, "aborted", e.what()};
        }
      catch (const core::InputError &e)
        {
          return {core::exit_input_error, "input error", e.what()};
        }
      catch (const std::exception &e)
        {
          return {core::exit_internal, "failed", e.what()};
        }
      return {};
    }
  } // namespace

  int run_parameter_file(const Invocation &invocation)
  {
    const std::unique_ptr<Prepared> prepared = prepare_or_report(invocation);
    if (!prepared)
      return core::exit_input_error;

    const FrameSettings &settings = prepared->settings;
    if (invocation.validate_only)
      {
        std::cout << prepared->file.name() << ": valid parameters for scene '" << settings.scene << "' ("
                  << prepared->file.statements().size() << " entries set)" << std::endl;
        return core::exit_ok;
      }

    std::error_code ec;
    std::filesystem::create_directories(settings.output_folder, ec);
    if (ec)
      {
        std::cerr << "kolsky: error: " << settings.folder_setting << ": cannot create the results folder: "
                  << ec.message() << "; choose a folder you can write to" << std::endl;
        return core::exit_input_error;
      }
    std::filesystem::remove(settings.output_folder / "summary.json", ec);

    omp_set_num_threads(int(settings.threads));
    dealii::MultithreadInfo::set_thread_limit(settings.threads);
    install_stop_handlers();

    const auto start = std::chrono::steady_clock::now();
    io::Summary summary;
    Outcome outcome;
    try
      {
        io::ResultsFile results((settings.output_folder / "run.h5").string(), settings.flush_interval);
        write_inputs(results, *prepared, invocation);
        summary.set("run.scene", settings.scene);
        summary.set("run.kolsky_version", KOLSKY_VERSION);
        summary.set("run.git_revision", KOLSKY_GIT_REVISION);
        summary.set("run.threads", std::size_t(settings.threads));
        std::cout << "kolsky " << KOLSKY_VERSION << " (" << KOLSKY_GIT_REVISION << "): scene '" << settings.scene
                  << "', results in " << settings.output_folder.string() << std::endl;

        RunContext context{results, summary, settings.output_folder, settings.threads,
                           progress_mode_for_stderr(invocation.quiet)};
        outcome = run_scene(*prepared->scene, context);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        summary.set("run.status", outcome.status);
        if (!outcome.reason.empty())
          summary.set("run.stop_reason", outcome.reason);
        summary.set("run.wall_time_s", wall);
        results.write_text("/summary.json", summary.to_json());
        results.flush();
        if (outcome.code == core::exit_ok)
          export_csv(settings, results);
      }
    catch (const std::exception &e)
      {
        std::cerr << "kolsky: error: " << e.what() << std::endl;
        return core::exit_internal;
      }
    summary.write((settings.output_folder / "summary.json").string());

    if (outcome.code == core::exit_input_error)
      std::cerr << "kolsky: error: " << outcome.reason << std::endl;
    else if (outcome.code != core::exit_ok)
      std::cerr << "kolsky: run stopped (" << outcome.status << "): " << outcome.reason
                << "; what was written up to then is in " << settings.output_folder.string() << std::endl;
    else
      std::cout << "kolsky: done in " << summary.number("run.wall_time_s") << " s; summary in "
                << (settings.output_folder / "summary.json").string() << std::endl;
    return outcome.code;
  }

  int print_parameters(const std::string &scene, std::ostream &out)
  {
    const SceneInfo *info = find_scene(scene);
    if (!info)
      {
        std::cerr << "kolsky: error: --print-params " << scene << ": no such scene; expected one of: "
                  << scene_names(", ") << std::endl;
        return core::exit_input_error;
      }
    core::ParameterSet prm("scene '" + scene + "'");
    FrameSettings::declare(prm, scene);
    info->make()->declare_parameters(prm);
    out << "# Parameters of the kolsky scene '" << scene << "': " << info->description << "\n"
        << "# Every entry at its default, with its documentation. Units are SI.\n";
    prm.print_declarations(out);
    return core::exit_ok;
  }

  void print_scene_list(std::ostream &out)
  {
    for (const SceneInfo &s : scene_list())
      out << "  " << s.name << std::string(s.name.size() < 14 ? 14 - s.name.size() : 1, ' ') << s.description
          << "\n";
  }
} // namespace kolsky::scenes
