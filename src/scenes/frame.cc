#include <kolsky/core/input_error.h>
#include <kolsky/io/results_folder.h>
#include <kolsky/scenes/frame.h>
#include <kolsky/scenes/scene.h>
#include <kolsky/version.h>

#include <deal.II/base/multithread_info.h>

#include <omp.h>
#include <unistd.h>

#include <algorithm>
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
      /// Output/If folder holds a run: replace, refuse or new.
      std::string if_folder_holds_a_run = "replace";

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
                    "requested fields and images. Created when missing. It belongs to one run at a time: a run "
                    "into a folder where another is going on stops with exit 2 (the run holds the lock file "
                    ".kolsky.lock, with its pid, for as long as it runs).");
        prm.declare("If folder holds a run", "replace", Selection("replace|refuse|new"),
                    "What a run does with a folder that holds the files of an earlier run (run.h5, summary.json, "
                    "the CSV series, checkpoints, VTU snapshots and their .pvd indexes, specimen maps): replace "
                    "removes them before the run writes anything, keeping the input files the parameters name (and "
                    "the snapshots of a checkpoint restarted from) and every other file; "
                    "refuse stops with exit 2 and touches nothing; new takes the first of <folder>-2, "
                    "<folder>-3, ... that holds no run, also when another run is going on in the folder.");
        prm.declare("Flush interval", "5", Double(0),
                    "Wall-clock seconds between flushes of run.h5. A run killed by SIGKILL keeps everything up "
                    "to the last flush; 0 flushes at every output step.");
        prm.declare("CSV series", "", Anything(),
                    "Comma-separated names of time series to export as <folder>/<series>.csv at the end of "
                    "the run, or 'all'; a name the scene does not write is refused before the run. "
                    "`kolsky csv run.h5 SERIES` exports any series later.");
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
        if_folder_holds_a_run = prm.get("If folder holds a run");
        csv_series = prm.get_list("CSV series");
        for (const auto &name : csv_series)
          prm.require(name.find_first_of("/\\") == std::string::npos && name.find("..") == std::string::npos,
                      "CSV series",
                      "'" + name + "' is not a series name: a CSV file goes into the results folder, named "
                      "<series>.csv, so a name holds no '/', '\\' or '..'");
        prm.require(csv_series.size() <= 1 || std::find(csv_series.begin(), csv_series.end(), "all") == csv_series.end(),
                    "CSV series", "'all' alone, or names of series");
      }

      /// Every requested series is one the scene writes (known after the
      /// scene's parameters are parsed), so that none fails after the run.
      void check_csv_series(const core::ParameterSet &prm, const std::string &scene_name,
                            const std::vector<std::string> &known) const
      {
        if (csv_series.size() == 1 && csv_series.front() == "all")
          return;
        std::string listed;
        for (const auto &name : known)
          listed += (listed.empty() ? "" : ", ") + name;
        auto output = prm.subsection("Output");
        for (const auto &name : csv_series)
          prm.require(std::find(known.begin(), known.end(), name) != known.end(), "CSV series",
                      "scene '" + scene_name + "' writes no series '" + name + "'; " +
                        (known.empty() ? std::string("it writes none") : "expected 'all' or some of: " + listed));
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
      prepared->settings.check_csv_series(prepared->prm, scene_name, prepared->scene->series_names());
      return prepared;
    }

    void export_csv(const FrameSettings &settings, const io::ResultsFile &results)
    {
      std::vector<std::string> names = settings.csv_series;
      if (names.size() == 1 && names.front() == "all")
        names = results.series_names();
      for (const auto &name : names)
        {
          const auto path = settings.output_folder / (name + ".csv");
          std::ofstream out(path);
          io::export_series_csv(results.path(), name, out);
          if (!out.flush())
            throw std::runtime_error("cannot write '" + path.string() + "' (disk full?)");
        }
    }

    std::string folder_owner_text(const io::FolderOwner &owner)
    {
      if (owner.pid <= 0)
        return "another run that is just starting";
      return "the run with pid " + std::to_string(owner.pid) +
             (owner.started_utc.empty() ? "" : ", started " + owner.started_utc);
    }

    /// The earlier run's files, less those the parameters read (a restart
    /// from the folder's own checkpoint, a specimen file saved there).
    std::vector<std::filesystem::path> earlier_files_to_clear(const Prepared &prepared)
    {
      std::vector<std::filesystem::path> files;
      for (const auto &file : io::earlier_run_files(prepared.settings.output_folder, prepared.scene->series_names()))
        {
          std::error_code ec;
          const auto &inputs = prepared.prm.input_files();
          if (std::none_of(inputs.begin(), inputs.end(),
                           [&](const std::string &input) { return std::filesystem::equivalent(file, input, ec); }))
            files.push_back(file);
        }
      return files;
    }

    void create_folder(const core::ParameterSet &prm, const std::filesystem::path &folder)
    {
      std::error_code ec;
      std::filesystem::create_directories(folder, ec);
      if (ec)
        prm.fail("Folder", "cannot create the results folder '" + folder.string() + "': " + ec.message());
    }

    /// Output/If folder holds a run = new: the asked folder, or the first of
    /// <folder>-2, <folder>-3, ... that no run holds and no earlier run has
    /// written into, which becomes the run's output folder.
    std::unique_ptr<io::FolderLock> claim_fresh_folder(Prepared &prepared)
    {
      const core::ParameterSet &prm = prepared.prm;
      auto output = prm.subsection("Output");
      std::filesystem::path asked = prepared.settings.output_folder.lexically_normal();
      if (asked.filename().empty())
        asked = asked.parent_path();
      const unsigned tries = 1000;
      for (unsigned n = 1; n < tries; ++n)
        {
          const auto folder = n == 1 ? asked : std::filesystem::path(asked.string() + "-" + std::to_string(n));
          create_folder(prm, folder);
          try
            {
              auto lock = std::make_unique<io::FolderLock>(folder);
              prepared.settings.output_folder = folder;
              if (earlier_files_to_clear(prepared).empty())
                {
                  if (n > 1)
                    std::cout << "kolsky: '" << asked.string() << "' holds a run; this one goes to '"
                              << folder.string() << "'" << std::endl;
                  return lock;
                }
            }
          catch (const io::FolderBusy &)
            {
              // held by a live run: the next name
            }
        }
      prm.fail("Folder", "every folder from '" + asked.string() + "' to '" + asked.string() + "-" +
                           std::to_string(tries - 1) + "' holds a run: choose another Output/Folder");
    }

    /// Locks the results folder for this run and clears it of an earlier
    /// run's files, or refuses it (another run in it, or an earlier run's
    /// files that the parameters say to keep), or takes a fresh one, as
    /// Output/If folder holds a run says. InputError naming Output/Folder.
    std::unique_ptr<io::FolderLock> claim_folder(Prepared &prepared)
    {
      if (prepared.settings.if_folder_holds_a_run == "new")
        return claim_fresh_folder(prepared);
      const core::ParameterSet &prm = prepared.prm;
      auto output = prm.subsection("Output");
      create_folder(prm, prepared.settings.output_folder);
      std::unique_ptr<io::FolderLock> lock;
      try
        {
          lock = std::make_unique<io::FolderLock>(prepared.settings.output_folder);
        }
      catch (const io::FolderBusy &e)
        {
          prm.fail("Folder", "in use by " + folder_owner_text(e.owner()) +
                               ": choose another Output/Folder (or set Output/If folder holds a run = new), or "
                               "wait until that run ends");
        }
      catch (const std::runtime_error &e)
        {
          prm.fail("Folder", std::string("cannot be claimed for this run: ") + e.what());
        }
      const auto earlier = earlier_files_to_clear(prepared);
      if (!earlier.empty() && prepared.settings.if_folder_holds_a_run == "refuse")
        {
          std::string names;
          for (std::size_t i = 0; i < earlier.size() && i < 3; ++i)
            names += (i ? ", " : "") + earlier[i].filename().string();
          if (earlier.size() > 3)
            names += " and " + std::to_string(earlier.size() - 3) + " more";
          prm.fail("Folder", "holds the files of an earlier run (" + names +
                               ") and Output/If folder holds a run = refuse: choose another Output/Folder, or "
                               "set it to replace");
        }
      for (const auto &file : earlier)
        {
          std::error_code ec;
          std::filesystem::remove(file, ec);
          if (ec)
            prm.fail("Folder", "cannot remove '" + file.string() + "' of an earlier run: " + ec.message());
        }
      return lock;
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

  namespace
  {
    /// A completed run wrote exactly the series its scene announces, which
    /// is what `Output/CSV series` was checked against.
    Outcome check_series_written(const Scene &scene, const FrameSettings &settings, const io::ResultsFile &results)
    {
      std::vector<std::string> announced = scene.series_names(), written = results.series_names();
      std::sort(announced.begin(), announced.end());
      std::sort(written.begin(), written.end());
      if (announced == written)
        return {};
      auto list = [](const std::vector<std::string> &names) {
        std::string text;
        for (const auto &n : names)
          text += (text.empty() ? "" : ", ") + n;
        return text.empty() ? std::string("none") : text;
      };
      return {core::exit_internal, "failed",
              "scene '" + settings.scene + "' wrote the time series " + list(written) + " but announces " +
                list(announced)};
    }

    /// Runs the scene into its claimed folder and writes its summary.
    int run_and_record(const Prepared &prepared, const Invocation &invocation)
    {
      const FrameSettings &settings = prepared.settings;
      const auto start = std::chrono::steady_clock::now();
      io::Summary summary;
      Outcome outcome;
      try
        {
          io::ResultsFile results((settings.output_folder / "run.h5").string(), settings.flush_interval);
          write_inputs(results, prepared, invocation);
          summary.set("run.scene", settings.scene);
          summary.set("run.kolsky_version", KOLSKY_VERSION);
          summary.set("run.git_revision", KOLSKY_GIT_REVISION);
          summary.set("run.threads", std::size_t(settings.threads));
          std::cout << "kolsky " << KOLSKY_VERSION << " (" << KOLSKY_GIT_REVISION << "): scene '" << settings.scene
                    << "', results in " << settings.output_folder.string() << std::endl;

          RunContext context{results, summary, settings.output_folder, settings.threads,
                             progress_mode_for_stderr(invocation.quiet)};
          outcome = run_scene(*prepared.scene, context);
          if (outcome.code == core::exit_ok)
            outcome = check_series_written(*prepared.scene, settings, results);
          results.flush();
          if (outcome.code == core::exit_ok)
            try
              {
                export_csv(settings, results);
              }
            catch (const std::exception &e)
              {
                outcome = {core::exit_internal, "failed", e.what()};
              }
          const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          summary.set("run.status", outcome.status);
          if (!outcome.reason.empty())
            summary.set("run.stop_reason", outcome.reason);
          summary.set("run.wall_time_s", wall);
          results.write_text("/summary.json", summary.to_json());
          results.flush();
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
    /// The scene's checks that need its components built (Scene::check_before_run),
    /// with its files in a scratch folder that is removed afterwards; false
    /// after printing the error.
    bool check_before_run(Prepared &prepared)
    {
      const FrameSettings &settings = prepared.settings;
      namespace fs = std::filesystem;
      const fs::path scratch = fs::temp_directory_path() / ("kolsky-validate-" + std::to_string(::getpid()));
      bool ok = true;
      omp_set_num_threads(int(settings.threads));
      dealii::MultithreadInfo::set_thread_limit(settings.threads);
      try
        {
          fs::create_directories(scratch);
          io::Summary summary;
          {
            io::ResultsFile results((scratch / "run.h5").string(), settings.flush_interval);
            RunContext context{results, summary, scratch, settings.threads, ProgressMode::quiet};
            prepared.scene->check_before_run(context);
          }
        }
      catch (const core::InputError &e)
        {
          std::cerr << "kolsky: error: " << e.what() << std::endl;
          ok = false;
        }
      std::error_code ec;
      fs::remove_all(scratch, ec);
      return ok;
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
        if (!check_before_run(*prepared))
          return core::exit_input_error;
        std::cout << prepared->file.name() << ": valid parameters for scene '" << settings.scene << "' ("
                  << prepared->file.statements().size() << " entries set)" << std::endl;
        return core::exit_ok;
      }

    // Held until the run has written its last file.
    std::unique_ptr<io::FolderLock> lock;
    try
      {
        lock = claim_folder(*prepared);
      }
    catch (const core::InputError &e)
      {
        std::cerr << "kolsky: error: " << e.what() << std::endl;
        return core::exit_input_error;
      }

    omp_set_num_threads(int(settings.threads));
    dealii::MultithreadInfo::set_thread_limit(settings.threads);
    install_stop_handlers();
    return run_and_record(*prepared, invocation);
  }

  std::map<std::string, std::string> resolved_entries(const Invocation &invocation)
  {
    const auto prepared = prepare(invocation);
    const auto resolved = core::ParameterFile::from_text(prepared->prm.resolved_text(), "resolved parameters");
    std::map<std::string, std::string> entries;
    for (const auto &s : resolved.statements())
      {
        std::string path;
        for (const auto &sub : s.subsections)
          path += sub + "/";
        entries[path + s.entry] = s.value;
      }
    return entries;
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
