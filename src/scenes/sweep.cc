#include <kolsky/core/input_error.h>
#include <kolsky/core/interrupt.h>
#include <kolsky/core/parameters.h>
#include <kolsky/io/results_file.h>
#include <kolsky/io/flat_json.h>
#include <kolsky/io/results_folder.h>
#include <kolsky/io/summary.h>
#include <kolsky/scenes/frame.h>
#include <kolsky/scenes/progress.h>
#include <kolsky/scenes/sweep.h>
#include <kolsky/scenes/sweep_rate_fits.h>

#include <deal.II/base/mpi.h>

#include <fcntl.h>
#include <mpi.h>
#include <omp.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

extern char **environ;

namespace kolsky::scenes
{
  namespace fs = std::filesystem;

  namespace
  {
    std::string trim(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t");
      const auto e = s.find_last_not_of(" \t");
      return b == std::string::npos ? "" : s.substr(b, e - b + 1);
    }

    std::vector<std::string> split_list(const std::string &text)
    {
      std::vector<std::string> items;
      std::string item;
      std::istringstream in(text);
      while (std::getline(in, item, ','))
        items.push_back(trim(item));
      if (!text.empty() && text.back() == ',')
        items.push_back("");
      return items;
    }

    std::string number_text(double v)
    {
      if (!std::isfinite(v))
        return "";
      // The shortest of 15 to 17 digits that reads back as the same double.
      char buffer[32];
      for (int digits = 15; digits <= 17; ++digits)
        {
          std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
          if (std::strtod(buffer, nullptr) == v)
            break;
        }
      return buffer;
    }

    std::string read_text(const fs::path &path)
    {
      std::ifstream in(path, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      return text.str();
    }

    void write_atomically(const fs::path &path, const std::string &text)
    {
      const fs::path partial = path.string() + ".partial";
      {
        std::ofstream out(partial, std::ios::binary);
        out << text;
        if (!out.flush())
          throw std::runtime_error("cannot write '" + partial.string() + "' (disk full?)");
      }
      fs::rename(partial, path);
    }

  } // namespace

  // ------------------------------------------------------------------------
  // The sweep file.

  SweepSpec read_sweep_file(const std::string &path)
  {
    const core::ParameterFile file = core::ParameterFile::read(path);
    SweepSpec spec;
    spec.sweep_file = path;
    auto where = [&](const core::ParameterFile::Statement &s) {
      std::string name;
      for (const auto &sub : s.subsections)
        name += sub + "/";
      return file.name() + ":" + std::to_string(s.line) + ": " + name + s.entry + " = '" + s.value + "'";
    };
    std::string combine = "product", seed_entry;
    const core::ParameterFile::Statement *seeds_statement = nullptr, *seed_entry_statement = nullptr;
    std::set<std::string> seen;
    for (const auto &s : file.statements())
      {
        if (!s.subsections.empty() && s.subsections.front() == "Vary")
          {
            SweepEntry e;
            for (std::size_t k = 1; k < s.subsections.size(); ++k)
              e.entry += s.subsections[k] + "/";
            e.entry += s.entry;
            e.line = s.line;
            e.values = split_list(s.value);
            if (e.values.empty() || std::any_of(e.values.begin(), e.values.end(), [](auto &v) { return v.empty(); }))
              throw core::InputError(where(s) + ": expected a comma-separated list of values, none of them empty");
            for (const char *own : {"Threads", "Output/Folder", "Output/If folder holds a run", "Scene"})
              if (e.entry == own)
                throw core::InputError(where(s) + ": the sweep sets " + own +
                                       " itself (one thread and one folder a case, one scene a sweep); vary "
                                       "another entry");
            if (!seen.insert(e.entry).second)
              throw core::InputError(where(s) + ": " + e.entry + " is varied twice");
            spec.vary.push_back(std::move(e));
            continue;
          }
        if (s.subsections.size() == 1 && s.subsections.front() == "Rate fits")
          {
            SweepRateFits &fits = spec.rate_fits;
            fits.requested = true;
            if (s.entry == "Strain rate key")
              fits.strain_rate_key = s.value;
            else if (s.entry == "Strength key")
              fits.strength_key = s.value;
            else if (s.entry == "Static strength key")
              fits.static_strength_key = s.value;
            else if (s.entry == "Static results")
              {
                fits.static_results_line = s.line;
                for (const std::string &item : split_list(s.value))
                  {
                    if (item.empty())
                      throw core::InputError(where(s) + ": expected a comma-separated list of results folders");
                    // results folders, like Folder, are relative to the working directory
                    fits.static_results.push_back(fs::absolute(item).lexically_normal().string());
                  }
              }
            else
              throw core::InputError(file.name() + ":" + std::to_string(s.line) + ": '" + s.entry +
                                     "' is not an entry of subsection Rate fits; expected Strain rate key, "
                                     "Strength key, Static strength key or Static results");
            if (s.value.empty())
              throw core::InputError(where(s) + ": expected a value");
            continue;
          }
        if (!s.subsections.empty())
          throw core::InputError(where(s) + ": a sweep file has only top-level entries and the subsections Vary "
                                            "and Rate fits (doc/sweep.md)");
        if (s.entry == "Parameter file")
          {
            if (s.value.empty())
              throw core::InputError(where(s) + ": expected the scene's parameter file");
            fs::path p = s.value;
            if (p.is_relative())
              p = file.directory() / p;
            std::error_code ec;
            if (!fs::is_regular_file(p, ec))
              throw core::InputError(where(s) + ": no such file '" + p.string() + "'");
            spec.parameter_file = fs::absolute(p).lexically_normal().string();
            spec.parameter_file_line = s.line;
          }
        else if (s.entry == "Folder")
          {
            if (s.value.empty())
              throw core::InputError(where(s) + ": expected the sweep's results folder");
            spec.folder = fs::absolute(s.value).lexically_normal().string();
          }
        else if (s.entry == "Combine")
          {
            if (s.value != "product" && s.value != "zip")
              throw core::InputError(where(s) + ": expected product or zip");
            combine = s.value;
          }
        else if (s.entry == "Seed entry")
          seed_entry = s.value, seed_entry_statement = &s;
        else if (s.entry == "Seeds")
          seeds_statement = &s;
        else if (s.entry == "Jobs")
          {
            const bool digits = !s.value.empty() && s.value.size() < 5 &&
                                s.value.find_first_not_of("0123456789") == std::string::npos;
            if (!digits)
              throw core::InputError(where(s) + ": expected a whole number of cases at once, 0 for every core");
            spec.jobs = unsigned(std::stoul(s.value));
          }
        else
          throw core::InputError(file.name() + ":" + std::to_string(s.line) + ": '" + s.entry +
                                 "' is not a sweep entry; expected Parameter file, Folder, Combine, Seed entry, "
                                 "Seeds, Jobs or subsection Vary");
      }
    if (spec.parameter_file.empty())
      throw core::InputError(file.name() + ": no 'set Parameter file = ...': name the scene's parameter file");
    if (spec.folder.empty())
      spec.folder = fs::absolute(fs::path("results") / fs::path(path).stem()).lexically_normal().string();
    spec.zip = combine == "zip";
    if (seeds_statement)
      {
        if (!seed_entry_statement || seed_entry.empty())
          throw core::InputError(where(*seeds_statement) +
                                 ": name the scene's seed with 'set Seed entry = Sub/Entry' (e.g. Specimen/Seed)");
        spec.seeds.entry = seed_entry;
        spec.seeds.line = seeds_statement->line;
        spec.seeds.values = split_list(seeds_statement->value);
        if (spec.seeds.values.empty() ||
            std::any_of(spec.seeds.values.begin(), spec.seeds.values.end(), [](auto &v) { return v.empty(); }))
          throw core::InputError(where(*seeds_statement) + ": expected a comma-separated list of seeds");
        if (seen.count(seed_entry))
          throw core::InputError(where(*seed_entry_statement) + ": " + seed_entry +
                                 " is also varied in subsection Vary; give its values in one place");
      }
    else if (seed_entry_statement)
      throw core::InputError(where(*seed_entry_statement) + ": a seed entry without 'set Seeds = ...'");
    if (spec.vary.empty() && spec.seeds.values.empty())
      throw core::InputError(file.name() + ": nothing to vary: add 'subsection Vary' with an entry, or Seeds");
    if (spec.zip)
      for (const auto &e : spec.vary)
        if (e.values.size() != spec.vary.front().values.size())
          throw core::InputError(file.name() + ":" + std::to_string(e.line) + ": Vary/" + e.entry + " has " +
                                 std::to_string(e.values.size()) + " values and Vary/" + spec.vary.front().entry +
                                 " " + std::to_string(spec.vary.front().values.size()) +
                                 ": Combine = zip takes lists of one length");
    return spec;
  }

  std::vector<SweepCase> expand_sweep(const SweepSpec &spec)
  {
    std::vector<std::vector<std::pair<std::string, std::string>>> combos(1);
    if (spec.zip && !spec.vary.empty())
      {
        combos.assign(spec.vary.front().values.size(), {});
        for (std::size_t i = 0; i < combos.size(); ++i)
          for (const auto &e : spec.vary)
            combos[i].emplace_back(e.entry, e.values[i]);
      }
    else
      for (const auto &e : spec.vary)
        {
          std::vector<std::vector<std::pair<std::string, std::string>>> next;
          for (const auto &c : combos)
            for (const auto &v : e.values)
              {
                next.push_back(c);
                next.back().emplace_back(e.entry, v);
              }
          combos = std::move(next);
        }
    if (!spec.seeds.values.empty())
      {
        std::vector<std::vector<std::pair<std::string, std::string>>> next;
        for (const auto &c : combos)
          for (const auto &v : spec.seeds.values)
            {
              next.push_back(c);
              next.back().emplace_back(spec.seeds.entry, v);
            }
        combos = std::move(next);
      }
    const std::size_t width = std::max<std::size_t>(3, std::to_string(combos.size()).size());
    std::vector<SweepCase> cases;
    for (std::size_t i = 0; i < combos.size(); ++i)
      {
        SweepCase c;
        c.index = i;
        c.values = combos[i];
        std::string number = std::to_string(i);
        c.name = std::string(width - number.size(), '0') + number;
        for (const auto &[entry, value] : c.values)
          {
            const std::string last = entry.substr(entry.find_last_of('/') + 1);
            std::string part = "_" + last + "=" + value;
            for (char &ch : part)
              if (!std::isalnum(static_cast<unsigned char>(ch)) && !std::strchr("._=+-", ch))
                ch = '-';
            c.name += part;
          }
        if (c.name.size() > 200)
          c.name.resize(200);
        cases.push_back(std::move(c));
      }
    return cases;
  }

  namespace
  {
    // ----------------------------------------------------------------------
    // Child processes.

    std::string self_executable()
    {
      std::error_code ec;
      const auto p = fs::read_symlink("/proc/self/exe", ec);
      return ec ? std::string("/proc/self/exe") : p.string();
    }

    /// The environment a case runs in: this one without the MPI launcher's
    /// variables, so that a case never joins the sweep's MPI job.
    std::vector<std::string> case_environment()
    {
      std::vector<std::string> env;
      for (char **e = environ; *e; ++e)
        {
          const std::string v = *e;
          if (v.rfind("OMPI_", 0) == 0 || v.rfind("PMIX_", 0) == 0 || v.rfind("PMI_", 0) == 0 ||
              v.rfind("MPI_LOCALRANKID", 0) == 0 || v.rfind("HYDRA_", 0) == 0)
            continue;
          env.push_back(v);
        }
      return env;
    }

    /// Starts `args` with stdout and stderr into files; pid, or -1.
    pid_t spawn(const std::vector<std::string> &args, const fs::path &out, const fs::path &err)
    {
      static const std::vector<std::string> env = case_environment();
      std::vector<char *> argv, envp;
      for (const auto &a : args)
        argv.push_back(const_cast<char *>(a.c_str()));
      argv.push_back(nullptr);
      for (const auto &e : env)
        envp.push_back(const_cast<char *>(e.c_str()));
      envp.push_back(nullptr);
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      pid_t pid = -1;
      const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
      posix_spawn_file_actions_destroy(&actions);
      errno = rc;
      return rc == 0 ? pid : -1;
    }

    std::string signal_text(int signal)
    {
      const char *name = ::strsignal(signal);
      return "killed by signal " + std::to_string(signal) + (name ? std::string(" (") + name + ")" : "");
    }

    /// The last `lines` lines of a file, without progress-line carriage returns.
    std::vector<std::string> tail(const fs::path &path, std::size_t lines)
    {
      std::vector<std::string> all;
      std::istringstream in(read_text(path));
      std::string line;
      while (std::getline(in, line))
        {
          const auto cr = line.find_last_of('\r');
          if (cr != std::string::npos)
            line = line.substr(cr + 1);
          if (!trim(line).empty())
            all.push_back(line);
        }
      if (all.size() > lines)
        all.erase(all.begin(), all.end() - long(lines));
      return all;
    }

    struct Finished
    {
      int exit_code = 0;    ///< the child's exit code, or 128 + signal
      bool signalled = false;
      std::string reason;   ///< for a failure: the signal or the child's error line
    };

    /// Runs jobs through `run` at most `jobs` at once; `done(i, finished)` is
    /// called as each ends. Stops starting new ones when a stop is requested
    /// and passes the stop to the running ones (SIGTERM). Returns false when
    /// stopped.
    struct Pool
    {
      unsigned jobs = 1;
      std::function<pid_t(std::size_t)> start;
      std::function<void(std::size_t, const Finished &)> done;
      std::function<void(std::size_t running)> tick;

      bool run(const std::vector<std::size_t> &items)
      {
        std::map<pid_t, std::size_t> running;
        std::size_t next = 0;
        bool stopping = false;
        while (next < items.size() || !running.empty())
          {
            if (core::stop_requested() && !stopping)
              {
                stopping = true;
                for (const auto &[pid, item] : running)
                  ::kill(pid, SIGTERM);
              }
            while (!stopping && next < items.size() && running.size() < jobs)
              {
                const pid_t pid = start(items[next]);
                if (pid <= 0)
                  {
                    done(items[next], {core::exit_internal, false, "cannot start the case: " +
                                                                     std::string(std::strerror(errno))});
                    ++next;
                    continue;
                  }
                running[pid] = items[next++];
              }
            if (stopping && running.empty())
              break;
            int status = 0;
            const pid_t pid = ::waitpid(-1, &status, WNOHANG);
            if (pid > 0 && running.count(pid))
              {
                const std::size_t item = running[pid];
                running.erase(pid);
                Finished f;
                if (WIFSIGNALED(status))
                  f = {128 + WTERMSIG(status), true, signal_text(WTERMSIG(status))};
                else
                  f.exit_code = WEXITSTATUS(status);
                if (!stopping)
                  done(item, f);
                continue;
              }
            tick(running.size());
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
          }
        return !stopping;
      }
    };

    // ----------------------------------------------------------------------
    // Cases.

    struct Record
    {
      std::size_t index = 0;
      int exit_code = 0;
      std::string status; ///< finished or failed
      std::string reason;
      std::vector<std::pair<std::string, double>> numbers;
    };

    std::vector<std::string> case_command(const SweepSpec &spec, const SweepCase &c, const std::string &exe)
    {
      std::vector<std::string> args = {exe,
                                       spec.parameter_file,
                                       "--quiet",
                                       "--set",
                                       "Threads=1",
                                       "--set",
                                       "Output/Folder=" + (fs::path(spec.folder) / c.name).string(),
                                       "--set",
                                       "Output/If folder holds a run=replace"};
      for (const auto &[entry, value] : c.values)
        args.push_back("--set"), args.push_back(entry + "=" + value);
      return args;
    }

    std::string shell_quote(const std::string &s)
    {
      if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-/=+:,")
                          == std::string::npos)
        return s;
      std::string out = "'";
      for (const char c : s)
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
      return out + "'";
    }

    std::string command_text(const std::vector<std::string> &args)
    {
      std::string text;
      for (const auto &a : args)
        text += (text.empty() ? "" : " ") + shell_quote(a);
      return text;
    }

    /// case.json: the case's values and command line, and once it has ended,
    /// how. The sweep reads it back to know which cases a rerun keeps.
    std::string case_json(const SweepCase &c, const std::string &command, const std::string &scene_text_hash,
                          const Record *record)
    {
      std::ostringstream out;
      out << "{\n  \"index\": " << c.index << ",\n  \"name\": " << io::json_string(c.name) << ",\n  \"values\": {";
      for (std::size_t k = 0; k < c.values.size(); ++k)
        out << (k ? ", " : "") << io::json_string(c.values[k].first) << ": " << io::json_string(c.values[k].second);
      out << "},\n  \"command\": " << io::json_string(command) << ",\n  \"parameter_file_hash\": "
          << io::json_string(scene_text_hash) << ",\n";
      if (record)
        out << "  \"state\": " << io::json_string(record->status) << ",\n  \"exit_code\": " << record->exit_code
            << ",\n  \"reason\": " << io::json_string(record->reason) << "\n}\n";
      else
        out << "  \"state\": \"running\"\n}\n";
      return out.str();
    }

    /// The numbers of the case's summary.json and its status strings.
    void read_summary(const fs::path &folder, Record &record, std::map<std::string, std::string> &strings)
    {
      const fs::path path = folder / "summary.json";
      std::error_code ec;
      if (!fs::is_regular_file(path, ec))
        return;
      try
        {
          io::flatten_json(read_text(path), record.numbers, strings);
        }
      catch (const std::exception &e)
        {
          record.numbers.clear();
          strings["run.status"] = "unreadable summary: " + std::string(e.what());
        }
    }

    /// A case an earlier sweep finished, with the same command and the same
    /// scene file: its record, read back; otherwise nothing.
    bool kept_case(const fs::path &folder, const std::string &expected_json_head, Record &record)
    {
      std::error_code ec;
      const std::string text = read_text(folder / "case.json");
      if (text.compare(0, expected_json_head.size(), expected_json_head) != 0)
        return false;
      std::vector<std::pair<std::string, double>> numbers;
      std::map<std::string, std::string> strings;
      try
        {
          io::flatten_json(text, numbers, strings);
        }
      catch (const std::exception &)
        {
          return false;
        }
      if (strings["state"] != "finished")
        return false;
      std::map<std::string, std::string> summary_strings;
      read_summary(folder, record, summary_strings);
      const std::string status = summary_strings["run.status"];
      if (status != "completed" && status != "aborted")
        return false;
      for (const auto &[key, value] : numbers)
        if (key == "exit_code")
          record.exit_code = int(value);
      record.status = "finished";
      record.reason = strings["reason"];
      return true;
    }

    /// The progress line: cases finished, failed and running, and the time
    /// left at the pace of the cases this session has run.
    class SweepProgress
    {
    public:
      SweepProgress(std::string prefix, std::size_t total, std::size_t kept, unsigned jobs)
        : prefix_(std::move(prefix)), total_(total), kept_(kept), jobs_(jobs), terminal_(::isatty(STDERR_FILENO))
      {}

      void case_ended(bool failed)
      {
        ++(failed ? failed_ : finished_);
        changed_ = true;
      }

      void show(std::size_t running, bool final = false)
      {
        const auto now = std::chrono::steady_clock::now();
        const double since = std::chrono::duration<double>(now - last_).count();
        if (!final && !(terminal_ ? since >= 0.5 : changed_ && since >= 2.0))
          return;
        last_ = now;
        changed_ = false;
        const std::size_t ran = finished_ + failed_;
        const std::size_t left = total_ - kept_ - ran;
        std::string eta = "ETA unknown";
        if (ran > 0)
          {
            const double wall = std::chrono::duration<double>(now - start_).count();
            eta = "ETA " + duration_text(wall / double(ran) * double(left));
          }
        if (left == 0)
          eta = "done";
        std::ostringstream line;
        line << prefix_ << kept_ + finished_ << " of " << total_ << " finished";
        if (kept_)
          line << " (" << kept_ << " kept)";
        line << ", " << failed_ << " failed, " << running << " running, " << eta;
        if (terminal_)
          std::cerr << "\r" << line.str() << "\033[K" << (final ? "\n" : "") << std::flush;
        else
          std::cerr << line.str() << std::endl;
      }

    private:
      std::string prefix_;
      std::size_t total_, kept_, finished_ = 0, failed_ = 0;
      unsigned jobs_;
      bool terminal_, changed_ = true;
      std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
    };

    // ----------------------------------------------------------------------
    // Validation: every case through the scene's own --validate.

    std::string error_line(const fs::path &stderr_path)
    {
      const auto lines = tail(stderr_path, 1);
      std::string line = lines.empty() ? std::string("refused without a message") : lines.back();
      const std::string prefix = "kolsky: error: ";
      if (line.rfind(prefix, 0) == 0)
        line = line.substr(prefix.size());
      return line;
    }

    /// Runs `--validate` for the cases (or single values); returns the
    /// stderr file of the first refused one in order, or "".
    std::vector<int> validate_all(const std::vector<std::vector<std::string>> &commands, const fs::path &scratch,
                                  unsigned jobs)
    {
      std::vector<int> codes(commands.size(), 0);
      std::vector<std::size_t> items(commands.size());
      for (std::size_t i = 0; i < items.size(); ++i)
        items[i] = i;
      Pool pool;
      pool.jobs = jobs;
      pool.start = [&](std::size_t i) {
        auto args = commands[i];
        args.insert(args.begin() + 1, "--validate");
        return spawn(args, "/dev/null", scratch / ("validate-" + std::to_string(i) + ".err"));
      };
      pool.done = [&](std::size_t i, const Finished &f) { codes[i] = f.exit_code; };
      pool.tick = [](std::size_t) {};
      if (!pool.run(items))
        throw core::RunAborted("stopped by signal " + core::stop_signal_name() + " while validating the cases");
      return codes;
    }

    /// InputError naming the sweep file, the line and the entry of the
    /// first value a scene refuses.
    void validate_cases(const SweepSpec &spec, const std::vector<SweepCase> &cases, const std::string &exe,
                        unsigned jobs, const fs::path &scratch)
    {
      fs::create_directories(scratch);
      struct Cleanup
      {
        fs::path p;
        ~Cleanup()
        {
          std::error_code ec;
          fs::remove_all(p, ec);
        }
      } cleanup{scratch};
      const std::string sweep = spec.sweep_file;

      // The scene file alone first, so that its own errors are not blamed on a value.
      SweepCase plain;
      plain.name = cases.front().name;
      std::vector<std::vector<std::string>> commands = {case_command(spec, plain, exe)};
      if (validate_all(commands, scratch, jobs)[0] != 0)
        throw core::InputError(sweep + ":" + std::to_string(spec.parameter_file_line) + ": Parameter file = '" +
                               spec.parameter_file + "': " + error_line(scratch / "validate-0.err"));

      // Every case whole; for the first refused one, each of its values
      // alone, which names the entry and the line of the value refused.
      commands.clear();
      for (const auto &c : cases)
        commands.push_back(case_command(spec, c, exe));
      const auto codes = validate_all(commands, scratch, jobs);
      const auto refused = std::find_if(codes.begin(), codes.end(), [](int code) { return code != 0; });
      if (refused == codes.end())
        return;
      const SweepCase &c = cases[std::size_t(refused - codes.begin())];
      const std::string whole = error_line(scratch / ("validate-" + std::to_string(refused - codes.begin()) + ".err"));
      auto line_of = [&](const std::string &entry) -> const SweepEntry & {
        for (const auto &e : spec.vary)
          if (e.entry == entry)
            return e;
        return spec.seeds;
      };
      commands.clear();
      for (const auto &value : c.values)
        {
          SweepCase one;
          one.name = plain.name;
          one.values = {value};
          commands.push_back(case_command(spec, one, exe));
        }
      const auto single = validate_all(commands, scratch, jobs);
      for (std::size_t k = 0; k < single.size(); ++k)
        if (single[k] != 0)
          {
            const SweepEntry &e = line_of(c.values[k].first);
            const std::string name = &e == &spec.seeds ? "Seeds (" + e.entry + ")" : "Vary/" + e.entry;
            throw core::InputError(sweep + ":" + std::to_string(e.line) + ": " + name + " = '" + c.values[k].second +
                                   "': " + error_line(scratch / ("validate-" + std::to_string(k) + ".err")));
          }
      throw core::InputError(sweep + ":" + std::to_string(line_of(c.values.front().first).line) + ": case " + c.name +
                             " (its values pass alone, not together): " + whole);
    }

    // ----------------------------------------------------------------------
    // MPI: which rank runs which case, and the records to rank 0.

    std::string serialise(const std::vector<Record> &records)
    {
      std::ostringstream out;
      for (const auto &r : records)
        {
          std::string reason = r.reason;
          std::replace(reason.begin(), reason.end(), '\n', ' ');
          out << "case\t" << r.index << "\t" << r.exit_code << "\t" << r.status << "\t" << reason << "\n";
          for (const auto &[key, value] : r.numbers)
            out << "n\t" << key << "\t" << number_text(value) << "\n";
        }
      return out.str();
    }

    std::vector<Record> deserialise(const std::string &text)
    {
      std::vector<Record> records;
      std::istringstream in(text);
      std::string line;
      while (std::getline(in, line))
        {
          std::vector<std::string> f;
          std::string item;
          std::istringstream fields(line);
          while (std::getline(fields, item, '\t'))
            f.push_back(item);
          if (f.size() >= 4 && f[0] == "case")
            {
              Record r;
              r.index = std::stoul(f[1]);
              r.exit_code = std::stoi(f[2]);
              r.status = f[3];
              r.reason = f.size() > 4 ? f[4] : "";
              records.push_back(std::move(r));
            }
          else if (f.size() >= 2 && f[0] == "n" && !records.empty())
            records.back().numbers.emplace_back(f[1], f.size() > 2 && !f[2].empty() ? std::stod(f[2]) : std::nan(""));
        }
      return records;
    }

    std::vector<Record> gather_records(const std::vector<Record> &mine, MPI_Comm comm)
    {
      const std::string text = serialise(mine);
      int size = 0, rank = 0;
      MPI_Comm_size(comm, &size);
      MPI_Comm_rank(comm, &rank);
      int length = int(text.size());
      std::vector<int> lengths(size), offsets(size, 0);
      MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, comm);
      for (int r = 1; r < size; ++r)
        offsets[r] = offsets[r - 1] + lengths[r - 1];
      std::string all(rank == 0 ? std::size_t(offsets.back() + lengths.back()) : 0, '\0');
      MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, comm);
      return rank == 0 ? deserialise(all) : std::vector<Record>{};
    }

    /// Waits for a non-blocking collective asleep: a rank blocked in MPI
    /// polls at full speed, which takes a core from the cases of the others.
    void wait_asleep(MPI_Request &request)
    {
      int done = 0;
      while (MPI_Test(&request, &done, MPI_STATUS_IGNORE), !done)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }

    /// Cases at once on this rank: the cores of its machine shared among the
    /// ranks on that machine.
    unsigned default_jobs(MPI_Comm comm)
    {
      MPI_Comm node;
      MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
      int on_node = 1;
      MPI_Comm_size(node, &on_node);
      MPI_Comm_free(&node);
      return unsigned(std::max(1, omp_get_num_procs() / std::max(1, on_node)));
    }

    // ----------------------------------------------------------------------
    // The table.

    void write_tables(const SweepSpec &spec, const std::vector<SweepCase> &cases, std::vector<Record> records)
    {
      std::sort(records.begin(), records.end(), [](auto &a, auto &b) { return a.index < b.index; });
      std::vector<std::string> keys;
      std::set<std::string> known;
      for (const auto &r : records)
        for (const auto &[key, value] : r.numbers)
          if (known.insert(key).second)
            keys.push_back(key);
      std::vector<std::string> varied;
      for (const auto &[entry, value] : cases.front().values)
        varied.push_back(entry);

      auto value_of = [](const Record &r, const std::string &key) {
        for (const auto &[k, v] : r.numbers)
          if (k == key)
            return v;
        return std::nan("");
      };
      auto parses = [](const std::string &s) {
        try
          {
            std::size_t used = 0;
            std::stod(s, &used);
            return used == s.size();
          }
        catch (const std::exception &)
          {
            return false;
          }
      };

      // CSV
      {
        std::ostringstream csv;
        auto cell = [](const std::string &s) {
          return s.find_first_of(",\"\n") == std::string::npos ? s : "\"" + [&] {
            std::string q;
            for (char c : s)
              q += c == '"' ? std::string("\"\"") : std::string(1, c);
            return q;
          }() + "\"";
        };
        csv << "case";
        for (const auto &v : varied)
          csv << "," << cell(v);
        csv << ",exit_code,status,reason";
        for (const auto &k : keys)
          csv << "," << cell(k);
        csv << "\n";
        for (const auto &r : records)
          {
            const SweepCase &c = cases[r.index];
            csv << cell(c.name);
            for (const auto &[entry, value] : c.values)
              csv << "," << cell(value);
            csv << "," << r.exit_code << "," << r.status << "," << cell(r.reason);
            for (const auto &k : keys)
              csv << "," << number_text(value_of(r, k));
            csv << "\n";
          }
        write_atomically(fs::path(spec.folder) / "sweep.csv", csv.str());
      }

      // JSON
      {
        std::ostringstream json;
        json << "{\n  \"sweep_file\": " << io::json_string(fs::absolute(spec.sweep_file).string())
             << ",\n  \"parameter_file\": " << io::json_string(spec.parameter_file) << ",\n  \"columns\": [\"case\"";
        for (const auto &v : varied)
          json << ", " << io::json_string(v);
        json << ", \"exit_code\", \"status\", \"reason\"";
        for (const auto &k : keys)
          json << ", " << io::json_string(k);
        json << "],\n  \"rows\": [";
        for (std::size_t i = 0; i < records.size(); ++i)
          {
            const Record &r = records[i];
            const SweepCase &c = cases[r.index];
            json << (i ? "," : "") << "\n    {\"case\": " << io::json_string(c.name);
            for (const auto &[entry, value] : c.values)
              {
                const std::string n = parses(value) ? number_text(std::stod(value)) : "";
                json << ", " << io::json_string(entry) << ": " << (n.empty() ? io::json_string(value) : n);
              }
            json << ", \"exit_code\": " << r.exit_code << ", \"status\": " << io::json_string(r.status)
                 << ", \"reason\": " << io::json_string(r.reason);
            for (const auto &k : keys)
              {
                const std::string n = number_text(value_of(r, k));
                json << ", " << io::json_string(k) << ": " << (n.empty() ? "null" : n);
              }
            json << "}";
          }
        json << "\n  ]\n}\n";
        write_atomically(fs::path(spec.folder) / "sweep.json", json.str());
      }

      // HDF5: /table/<column>, one value a case; /table/columns names them in order.
      {
        const fs::path path = fs::path(spec.folder) / "sweep.h5";
        {
          io::ResultsFile h5(path.string(), 0.0);
          std::vector<std::string> names = {"case"}, text_column;
          for (const auto &r : records)
            text_column.push_back(cases[r.index].name);
          h5.write_strings("/table/case", text_column);
          for (std::size_t k = 0; k < varied.size(); ++k)
            {
              std::vector<std::string> texts;
              for (const auto &r : records)
                texts.push_back(cases[r.index].values[k].second);
              if (std::all_of(texts.begin(), texts.end(), parses))
                {
                  std::vector<double> values;
                  for (const auto &t : texts)
                    values.push_back(std::stod(t));
                  h5.write_vector("/table/" + varied[k], values, "");
                }
              else
                h5.write_strings("/table/" + varied[k], texts);
              names.push_back(varied[k]);
            }
          std::vector<std::int64_t> codes;
          std::vector<std::string> statuses, reasons;
          for (const auto &r : records)
            codes.push_back(r.exit_code), statuses.push_back(r.status), reasons.push_back(r.reason);
          h5.write_vector("/table/exit_code", codes, "");
          h5.write_strings("/table/status", statuses);
          h5.write_strings("/table/reason", reasons);
          names.insert(names.end(), {"exit_code", "status", "reason"});
          for (const auto &k : keys)
            {
              std::vector<double> values;
              for (const auto &r : records)
                values.push_back(value_of(r, k));
              h5.write_vector("/table/" + k, values, "");
              names.push_back(k);
            }
          h5.write_strings("/table/columns", names);
          h5.write_text("/input/sweep.prm", read_text(spec.sweep_file));
          h5.write_text("/input/parameter_file", spec.parameter_file);
          h5.write_text("/input/parameters.prm", read_text(spec.parameter_file));
          if (spec.rate_fits.requested)
            {
              // the paper's rate study over the finished cases
              std::vector<analysis::RunFigures> dynamic;
              for (const auto &r : records)
                if (r.status == "finished")
                  dynamic.emplace_back(r.numbers.begin(), r.numbers.end());
              analysis::RateStudyKeys study_keys;
              study_keys.strain_rate = spec.rate_fits.strain_rate_key;
              study_keys.dynamic_strength = spec.rate_fits.strength_key;
              study_keys.static_strength = spec.rate_fits.static_strength_key;
              const analysis::RateStudy study =
                analysis::fit_rate_study(dynamic, read_static_results(spec.rate_fits, std::cerr), study_keys);
              write_rate_study(h5, study);
              write_atomically(fs::path(spec.folder) / "fits.json", rate_study_json(study, spec.rate_fits));
            }
          h5.flush();
        }
      }
    }

    int sweep_usage_error(const std::string &message)
    {
      std::cerr << "kolsky: error: sweep: " << message << " (kolsky --help shows the usage)" << std::endl;
      return core::exit_input_error;
    }

    /// Everything after MPI is up: rank 0 validates, every rank runs its
    /// share, rank 0 writes the table.
    int sweep(const std::string &sweep_file, unsigned jobs_option, bool validate_only, MPI_Comm comm)
    {
      int rank = 0, size = 1;
      MPI_Comm_rank(comm, &rank);
      MPI_Comm_size(comm, &size);
      install_stop_handlers();
      const std::string exe = self_executable();

      // Rank 0 reads and validates; the others learn whether to go on.
      SweepSpec spec;
      std::vector<SweepCase> cases;
      int verdict = core::exit_ok;
      std::unique_ptr<io::FolderLock> lock;
      try
        {
          spec = read_sweep_file(sweep_file);
          cases = expand_sweep(spec);
          if (rank == 0 && validate_only)
            {
              // Checks without touching the sweep folder.
              const fs::path scratch =
                fs::temp_directory_path() / ("kolsky-sweep-validate-" + std::to_string(::getpid()));
              validate_cases(spec, cases, exe, jobs_option ? jobs_option : spec.jobs ? spec.jobs : default_jobs(MPI_COMM_SELF),
                             scratch);
              std::cout << sweep_file << ": a valid sweep of " << cases.size() << " cases of " << spec.parameter_file
                        << std::endl;
            }
          else if (rank == 0)
            {
              fs::create_directories(spec.folder);
              try
                {
                  lock = std::make_unique<io::FolderLock>(spec.folder);
                }
              catch (const io::FolderBusy &e)
                {
                  throw core::InputError(sweep_file + ": Folder '" + spec.folder + "' is in use by the sweep with pid " +
                                         std::to_string(e.owner().pid) + ": wait until it ends, or choose another");
                }
              const unsigned jobs = jobs_option ? jobs_option : spec.jobs ? spec.jobs : default_jobs(MPI_COMM_SELF);
              validate_cases(spec, cases, exe, jobs, fs::path(spec.folder) / ".validate");
            }
        }
      catch (const core::InputError &e)
        {
          if (rank == 0)
            std::cerr << "kolsky: error: " << e.what() << std::endl;
          verdict = core::exit_input_error;
        }
      catch (const core::RunAborted &e)
        {
          if (rank == 0)
            std::cerr << "kolsky: sweep stopped: " << e.what() << std::endl;
          verdict = core::exit_run_aborted;
        }
      catch (const std::exception &e)
        {
          if (rank == 0)
            std::cerr << "kolsky: error: sweep: " << e.what() << std::endl;
          verdict = core::exit_internal;
        }
      MPI_Request request;
      MPI_Ibcast(&verdict, 1, MPI_INT, 0, comm, &request);
      wait_asleep(request);
      if (verdict != core::exit_ok || validate_only)
        return verdict;
      if (rank == 0)
        write_atomically(fs::path(spec.folder) / "sweep.prm", read_text(sweep_file));

      const unsigned jobs = jobs_option ? jobs_option : spec.jobs ? spec.jobs : default_jobs(comm);
      const std::string scene_hash = std::to_string(std::hash<std::string>{}(read_text(spec.parameter_file)));

      // This rank's share, round-robin; the cases an earlier sweep finished are kept.
      std::vector<Record> records;
      std::vector<std::size_t> to_run;
      std::map<std::size_t, std::string> commands;
      for (std::size_t i = std::size_t(rank); i < cases.size(); i += std::size_t(size))
        {
          const SweepCase &c = cases[i];
          commands[i] = command_text(case_command(spec, c, "kolsky"));
          const std::string full = case_json(c, commands[i], scene_hash, nullptr);
          const std::string head = full.substr(0, full.find("  \"state\""));
          Record r;
          r.index = i;
          if (kept_case(fs::path(spec.folder) / c.name, head, r))
            records.push_back(std::move(r));
          else
            to_run.push_back(i);
        }
      const std::size_t mine = records.size() + to_run.size();
      if (rank == 0)
        std::cerr << "kolsky: sweep of " << cases.size() << " cases of " << spec.parameter_file << " into "
                  << spec.folder << ", " << size << (size == 1 ? " rank" : " ranks") << ", " << jobs
                  << " at once a rank" << std::endl;
      SweepProgress progress(size > 1 ? "sweep rank " + std::to_string(rank) + ": " : "sweep: ", mine, records.size(),
                             jobs);

      Pool pool;
      pool.jobs = jobs;
      pool.start = [&](std::size_t i) {
        const SweepCase &c = cases[i];
        const fs::path folder = fs::path(spec.folder) / c.name;
        fs::create_directories(folder);
        write_atomically(folder / "case.json", case_json(c, commands[i], scene_hash, nullptr));
        return spawn(case_command(spec, c, exe), folder / "stdout.txt", folder / "stderr.txt");
      };
      pool.done = [&](std::size_t i, const Finished &f) {
        const SweepCase &c = cases[i];
        const fs::path folder = fs::path(spec.folder) / c.name;
        Record r;
        r.index = i;
        r.exit_code = f.exit_code;
        std::map<std::string, std::string> strings;
        read_summary(folder, r, strings);
        // A scene's own early stop (a guard) is a result; a stop by a signal is not.
        const bool scene_stop = f.exit_code == core::exit_run_aborted && strings["run.status"] == "aborted" &&
                                strings["run.stop_reason"].rfind("stopped by signal", 0) != 0;
        const bool ok = !f.signalled && (f.exit_code == core::exit_ok || scene_stop) && !r.numbers.empty();
        r.status = ok ? "finished" : "failed";
        r.reason = f.signalled ? f.reason : strings.count("run.stop_reason") ? strings["run.stop_reason"] : "";
        if (!ok && r.reason.empty())
          r.reason = error_line(folder / "stderr.txt");
        write_atomically(folder / "case.json", case_json(c, commands[i], scene_hash, &r));
        if (!ok)
          {
            std::ostringstream report;
            report << "\nkolsky: sweep: case " << c.name << " failed (exit " << f.exit_code << "): " << r.reason
                   << "\n";
            for (const auto &line : tail(folder / "stderr.txt", 5))
              report << "  | " << line << "\n";
            std::cerr << report.str() << std::flush;
          }
        progress.case_ended(!ok);
        records.push_back(std::move(r));
      };
      pool.tick = [&](std::size_t running) { progress.show(running); };
      const bool completed = pool.run(to_run);
      progress.show(0, true);

      MPI_Ibarrier(comm, &request);
      wait_asleep(request);
      int stopped = completed ? 0 : 1, any_stopped = 0;
      MPI_Allreduce(&stopped, &any_stopped, 1, MPI_INT, MPI_MAX, comm);
      const std::vector<Record> all = gather_records(records, comm);
      if (any_stopped)
        {
          if (rank == 0)
            std::cerr << "kolsky: sweep stopped by a signal; the finished cases are kept: run the same command "
                         "again to go on"
                      << std::endl;
          return core::exit_run_aborted;
        }
      int code = core::exit_ok;
      if (rank == 0)
        {
          std::size_t failed = 0;
          for (const auto &r : all)
            failed += r.status != "finished";
          try
            {
              write_tables(spec, cases, all);
            }
          catch (const std::exception &e)
            {
              std::cerr << "kolsky: error: sweep: writing the table: " << e.what() << std::endl;
              code = core::exit_internal;
            }
          std::cerr << "kolsky: sweep: " << all.size() - failed << " of " << cases.size() << " cases finished, "
                    << failed << " failed; table in " << (fs::path(spec.folder) / "sweep.csv").string() << std::endl;
          if (failed && code == core::exit_ok)
            code = core::exit_internal;
        }
      MPI_Bcast(&code, 1, MPI_INT, 0, comm);
      return code;
    }
  } // namespace

  int run_sweep(int argc, char **argv)
  {
    // argv: kolsky sweep SWEEP.prm [--jobs N]
    std::string file;
    unsigned jobs = 0;
    bool validate_only = false;
    for (int i = 2; i < argc; ++i)
      {
        const std::string a = argv[i];
        if (a == "--validate")
          validate_only = true;
        else if (a == "--jobs")
          {
            const std::string v = i + 1 < argc ? argv[++i] : "";
            if (v.empty() || v.size() > 4 || v.find_first_not_of("0123456789") != std::string::npos || std::stoul(v) == 0)
              return sweep_usage_error("--jobs '" + v + "': expected a whole number from 1 to 9999");
            jobs = unsigned(std::stoul(v));
          }
        else if (a.rfind("--", 0) == 0)
          return sweep_usage_error("unknown option '" + a + "'");
        else if (file.empty())
          file = a;
        else
          return sweep_usage_error("a second sweep file '" + a + "'; give one");
      }
    if (file.empty())
      return sweep_usage_error("no sweep file given: kolsky sweep SWEEP.prm [--jobs N] [--validate]");
    // One thread: the sweep only waits for its cases.
    dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
    return sweep(file, jobs, validate_only, MPI_COMM_WORLD);
  }
} // namespace kolsky::scenes
