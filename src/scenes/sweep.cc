#include <kolsky/core/input_error.h>
#include <kolsky/core/interrupt.h>
#include <kolsky/core/parameters.h>
#include <kolsky/io/results_file.h>
#include <kolsky/io/results_folder.h>
#include <kolsky/io/summary.h>
#include <kolsky/scenes/frame.h>
#include <kolsky/scenes/cases.h>
#include <kolsky/scenes/sweep.h>
#if KOLSKY_HAVE_RATE_FITS
#  include <kolsky/scenes/sweep_rate_fits.h>
#endif

#include <deal.II/base/mpi.h>

#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace kolsky::scenes
{
  namespace fs = std::filesystem;

  using cases::default_jobs;
  using cases::error_line;
  using cases::number_text;
  using cases::read_text;
  using cases::Record;
  using cases::split_list;
  using cases::trim;
  using cases::wait_asleep;
  using cases::write_atomically;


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
#if !KOLSKY_HAVE_RATE_FITS
            throw core::InputError(where(s) + ": this build has no analysis module, which Rate fits take their "
                                              "laws from; build it (KOLSKY_MODULES) or leave the subsection out");
#endif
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
        c.parameter_file = spec.parameter_file;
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
    std::vector<std::string> case_command(const SweepSpec &spec, const SweepCase &c, const std::string &exe)
    {
      return cases::case_command(c, fs::path(spec.folder) / c.name, exe);
    }

    /// InputError naming the sweep file, the line and the entry of the
    /// first value a scene refuses.
    void validate_cases(const SweepSpec &spec, const std::vector<SweepCase> &cases, const std::string &exe,
                        unsigned jobs, const fs::path &scratch)
    {
      const cases::ScratchFolder cleanup(scratch);
      const std::string sweep = spec.sweep_file;

      // The scene file alone first, so that its own errors are not blamed on a value.
      SweepCase plain;
      plain.parameter_file = spec.parameter_file;
      plain.name = cases.front().name;
      std::vector<std::vector<std::string>> commands = {case_command(spec, plain, exe)};
      if (cases::validate_commands(commands, scratch, jobs)[0] != 0)
        throw core::InputError(sweep + ":" + std::to_string(spec.parameter_file_line) + ": Parameter file = '" +
                               spec.parameter_file + "': " + error_line(scratch / "validate-0.err"));

      // Every case whole; for the first refused one, each of its values
      // alone, which names the entry and the line of the value refused.
      commands.clear();
      for (const auto &c : cases)
        commands.push_back(case_command(spec, c, exe));
      const auto codes = cases::validate_commands(commands, scratch, jobs);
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
          one.parameter_file = spec.parameter_file;
          one.name = plain.name;
          one.values = {value};
          commands.push_back(case_command(spec, one, exe));
        }
      const auto single = cases::validate_commands(commands, scratch, jobs);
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

      auto value_of = [](const Record &r, const std::string &key) { return r.value(key); };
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
#if KOLSKY_HAVE_RATE_FITS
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
#endif
          h5.flush();
        }
      }
    }

    /// Everything after MPI is up: rank 0 validates, every rank runs its
    /// share, rank 0 writes the table.
    int sweep(const std::string &sweep_file, unsigned jobs_option, bool validate_only, MPI_Comm comm)
    {
      int rank = 0, size = 1;
      MPI_Comm_rank(comm, &rank);
      MPI_Comm_size(comm, &size);
      install_stop_handlers();
      const std::string exe = cases::self_executable();

      // Rank 0 reads and validates; the others learn whether to go on.
      SweepSpec spec;
      std::vector<SweepCase> cases;
      std::unique_ptr<io::FolderLock> lock;
      int verdict = cases::exit_code_of_set_up(
        [&] {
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
        },
        "sweep", rank);
      MPI_Request request;
      MPI_Ibcast(&verdict, 1, MPI_INT, 0, comm, &request);
      wait_asleep(request);
      if (verdict != core::exit_ok || validate_only)
        return verdict;
      if (rank == 0)
        write_atomically(fs::path(spec.folder) / "sweep.prm", read_text(sweep_file));

      const unsigned jobs = jobs_option ? jobs_option : spec.jobs ? spec.jobs : default_jobs(comm);
      if (rank == 0)
        std::cerr << "kolsky: sweep of " << cases.size() << " cases of " << spec.parameter_file << " into "
                  << spec.folder << ", " << size << (size == 1 ? " rank" : " ranks") << ", " << jobs
                  << " at once a rank" << std::endl;
      bool any_stopped = false;
      const std::vector<Record> all = cases::run_batch(cases, {spec.folder, jobs, "sweep"}, comm, any_stopped);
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
    cases::CasesCommandLine line;
    if (!cases::read_cases_command_line(argc, argv, "sweep", "sweep file", "SWEEP.prm", line))
      return core::exit_input_error;
    // One thread: the sweep only waits for its cases.
    dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
    return sweep(line.file, line.jobs, line.validate_only, MPI_COMM_WORLD);
  }
} // namespace kolsky::scenes
