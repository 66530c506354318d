#include <kolsky/core/input_error.h>
#include <kolsky/core/interrupt.h>
#include <kolsky/io/flat_json.h>
#include <kolsky/io/summary.h>
#include <kolsky/scenes/cases.h>
#include <kolsky/scenes/progress.h>

#include <fcntl.h>
#include <omp.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <thread>

extern char **environ;

namespace kolsky::scenes::cases
{
  namespace fs = std::filesystem;

  // ------------------------------------------------------------------------
  // Text.

  std::string trim(const std::string &s)
  {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? "" : s.substr(b, e - b + 1);
  }

  std::vector<std::string> split_list(const std::string &text, char separator)
  {
    std::vector<std::string> items;
    std::string item;
    std::istringstream in(text);
    while (std::getline(in, item, separator))
      items.push_back(trim(item));
    if (!text.empty() && text.back() == separator)
      items.push_back("");
    return items;
  }

  std::string number_text(double v)
  {
    if (!std::isfinite(v))
      return "";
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

  ScratchFolder::ScratchFolder(fs::path folder)
    : path(std::move(folder))
  {
    fs::create_directories(path);
  }

  ScratchFolder::~ScratchFolder()
  {
    std::error_code ec;
    fs::remove_all(path, ec);
  }

  int exit_code_of_set_up(const std::function<void()> &set_up, const std::string &word, int rank)
  {
    try
      {
        set_up();
        return core::exit_ok;
      }
    catch (const core::InputError &e)
      {
        if (rank == 0)
          std::cerr << "kolsky: error: " << e.what() << std::endl;
        return core::exit_input_error;
      }
    catch (const core::RunAborted &e)
      {
        if (rank == 0)
          std::cerr << "kolsky: " << word << " stopped: " << e.what() << std::endl;
        return core::exit_run_aborted;
      }
    catch (const std::exception &e)
      {
        if (rank == 0)
          std::cerr << "kolsky: error: " << word << ": " << e.what() << std::endl;
        return core::exit_internal;
      }
  }

  bool read_cases_command_line(int argc, char **argv, const std::string &word, const std::string &what,
                               const std::string &placeholder, CasesCommandLine &out)
  {
    auto refuse = [&](const std::string &message) {
      std::cerr << "kolsky: error: " << word << ": " << message << " (kolsky --help shows the usage)" << std::endl;
      return false;
    };
    for (int i = 2; i < argc; ++i)
      {
        const std::string a = argv[i];
        if (a == "--validate")
          out.validate_only = true;
        else if (a == "--jobs")
          {
            const std::string v = i + 1 < argc ? argv[++i] : "";
            if (v.empty() || v.size() > 4 || v.find_first_not_of("0123456789") != std::string::npos || std::stoul(v) == 0)
              return refuse("--jobs '" + v + "': expected a whole number from 1 to 9999");
            out.jobs = unsigned(std::stoul(v));
          }
        else if (a.rfind("--", 0) == 0)
          return refuse("unknown option '" + a + "'");
        else if (out.file.empty())
          out.file = a;
        else
          return refuse("a second " + what + " '" + a + "'; give one");
      }
    if (out.file.empty())
      return refuse("no " + what + " given: kolsky " + word + " " + placeholder + " [--jobs N] [--validate]");
    return true;
  }

  std::string self_executable()
  {
    std::error_code ec;
    const auto p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("/proc/self/exe") : p.string();
  }

  double Record::value(const std::string &key) const
  {
    for (const auto &[k, v] : numbers)
      if (k == key)
        return v;
    return std::nan("");
  }

  bool Record::has(const std::string &key) const
  {
    return std::any_of(numbers.begin(), numbers.end(), [&](const auto &n) { return n.first == key; });
  }

  namespace
  {
    // ----------------------------------------------------------------------
    // Child processes.

    /// The environment a case runs in: this one without the MPI launcher's
    /// variables, so that a case never joins the batch's MPI job.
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

    /// case.json: the case's values and command line, and once it has ended,
    /// how. A batch reads it back to know which cases a rerun keeps.
    std::string case_json(const Case &c, const std::string &command, const std::string &scene_text_hash,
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

    /// A case an earlier batch finished, with the same command and the same
    /// scene file: its record, read back; otherwise nothing.
    bool kept_case(const fs::path &folder, const std::string &expected_json_head, Record &record)
    {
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
    class BatchProgress
    {
    public:
      BatchProgress(std::string prefix, std::size_t total, std::size_t kept)
        : prefix_(std::move(prefix)), total_(total), kept_(kept), terminal_(::isatty(STDERR_FILENO))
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
      bool terminal_, changed_ = true;
      std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
    };

    // ----------------------------------------------------------------------
    // MPI: the records to every rank.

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

    /// Every rank's records, on every rank.
    std::vector<Record> share_records(const std::vector<Record> &mine, MPI_Comm comm)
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
      long total = long(all.size());
      MPI_Bcast(&total, 1, MPI_LONG, 0, comm);
      all.resize(std::size_t(total));
      MPI_Bcast(all.data(), int(total), MPI_CHAR, 0, comm);
      return deserialise(all);
    }

  } // namespace

  std::vector<std::string> case_command(const Case &c, const fs::path &folder, const std::string &exe)
  {
    std::vector<std::string> args = {exe,
                                     c.parameter_file,
                                     "--quiet",
                                     "--set",
                                     "Threads=1",
                                     "--set",
                                     "Output/Folder=" + folder.string(),
                                     "--set",
                                     "Output/If folder holds a run=replace"};
    for (const auto &[entry, value] : c.values)
      args.push_back("--set"), args.push_back(entry + "=" + value);
    return args;
  }

  std::string command_text(const std::vector<std::string> &args)
  {
    std::string text;
    for (const auto &a : args)
      text += (text.empty() ? "" : " ") + shell_quote(a);
    return text;
  }

  std::string error_line(const fs::path &stderr_path)
  {
    const auto lines = tail(stderr_path, 1);
    std::string line = lines.empty() ? std::string("refused without a message") : lines.back();
    const std::string prefix = "kolsky: error: ";
    if (line.rfind(prefix, 0) == 0)
      line = line.substr(prefix.size());
    return line;
  }

  std::vector<int> validate_commands(const std::vector<std::vector<std::string>> &commands, const fs::path &scratch,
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

  void wait_asleep(MPI_Request &request)
  {
    int done = 0;
    while (MPI_Test(&request, &done, MPI_STATUS_IGNORE), !done)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  unsigned default_jobs(MPI_Comm comm)
  {
    MPI_Comm node;
    MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
    int on_node = 1;
    MPI_Comm_size(node, &on_node);
    MPI_Comm_free(&node);
    return unsigned(std::max(1, omp_get_num_procs() / std::max(1, on_node)));
  }

  std::vector<Record> run_batch(const std::vector<Case> &cases, const Batch &batch, MPI_Comm comm, bool &stopped)
  {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const std::string exe = self_executable();
    std::map<std::string, std::string> hashes; // parameter file -> hash of its text
    for (const auto &c : cases)
      if (!hashes.count(c.parameter_file))
        hashes[c.parameter_file] = std::to_string(std::hash<std::string>{}(read_text(c.parameter_file)));

    // This rank's share, round-robin; the cases an earlier batch finished are kept.
    std::vector<Record> records;
    std::vector<std::size_t> to_run;
    std::map<std::size_t, std::string> commands;
    for (std::size_t i = std::size_t(rank); i < cases.size(); i += std::size_t(size))
      {
        const Case &c = cases[i];
        const fs::path folder = batch.folder / c.name;
        commands[i] = command_text(case_command(c, folder, "kolsky"));
        const std::string full = case_json(c, commands[i], hashes[c.parameter_file], nullptr);
        const std::string head = full.substr(0, full.find("  \"state\""));
        Record r;
        r.index = c.index;
        if (kept_case(folder, head, r))
          records.push_back(std::move(r));
        else
          to_run.push_back(i);
      }
    BatchProgress progress(batch.name + (size > 1 ? " rank " + std::to_string(rank) : std::string()) + ": ",
                           records.size() + to_run.size(), records.size());

    Pool pool;
    pool.jobs = batch.jobs;
    pool.start = [&](std::size_t i) {
      const Case &c = cases[i];
      const fs::path folder = batch.folder / c.name;
      fs::create_directories(folder);
      write_atomically(folder / "case.json", case_json(c, commands[i], hashes[c.parameter_file], nullptr));
      return spawn(case_command(c, folder, exe), folder / "stdout.txt", folder / "stderr.txt");
    };
    pool.done = [&](std::size_t i, const Finished &f) {
      const Case &c = cases[i];
      const fs::path folder = batch.folder / c.name;
      Record r;
      r.index = c.index;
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
      write_atomically(folder / "case.json", case_json(c, commands[i], hashes[c.parameter_file], &r));
      if (!ok)
        {
          std::ostringstream report;
          report << "\nkolsky: " << batch.name << ": case " << c.name << " failed (exit " << f.exit_code
                 << "): " << r.reason << "\n";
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

    MPI_Request request;
    MPI_Ibarrier(comm, &request);
    wait_asleep(request);
    int mine_stopped = completed ? 0 : 1, any_stopped = 0;
    MPI_Allreduce(&mine_stopped, &any_stopped, 1, MPI_INT, MPI_MAX, comm);
    stopped = any_stopped != 0;
    std::vector<Record> all = share_records(records, comm);
    std::sort(all.begin(), all.end(), [](const Record &a, const Record &b) { return a.index < b.index; });
    return all;
  }
} // namespace kolsky::scenes::cases
