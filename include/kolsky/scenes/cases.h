#pragma once

// Child kolsky runs, each into its own folder under a batch folder, several
// at once and spread over MPI ranks: what `kolsky sweep` and
// `kolsky calibrate` share. Each case is the executable itself started on
// one thread, so that a case that crashes or is killed takes only itself
// down; a case that finished for the same command and scene file text is
// kept when the batch runs again, which makes a batch resumable.

#include <mpi.h>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace kolsky::scenes::cases
{
  /// One case: a scene file run with some entries set, into the folder
  /// <batch folder>/<name>.
  struct Case
  {
    std::size_t index = 0;      ///< its place in the batch
    std::string parameter_file; ///< the scene's file, absolute
    std::vector<std::pair<std::string, std::string>> values; ///< Sub/Entry, value (passed as --set)
    std::string name;           ///< its folder's name
  };

  /// How a case ended, and the numbers of its summary.json.
  struct Record
  {
    std::size_t index = 0;
    int exit_code = 0;
    std::string status; ///< finished or failed
    std::string reason;
    std::vector<std::pair<std::string, double>> numbers; ///< dotted summary keys, booleans as 0 and 1

    /// The value of a summary key, NaN when the case lacks it.
    double value(const std::string &key) const;
    bool has(const std::string &key) const;
  };

  /// Where each case writes and how many run at once.
  struct Batch
  {
    std::filesystem::path folder; ///< holds one folder a case
    unsigned jobs = 1;            ///< cases at once on this rank
    std::string name;             ///< what runs it, in its progress and failure lines ("sweep")
  };

  /// Runs the cases of the batch that an earlier batch has not finished,
  /// rank r of `comm` taking cases r, r + R, ...; a failed case is reported
  /// on stderr and the others go on. Returns every case's record in case
  /// order on every rank; `stopped` says a signal stopped the batch (then
  /// the records are those finished).
  std::vector<Record> run_batch(const std::vector<Case> &cases, const Batch &batch, MPI_Comm comm, bool &stopped);

  /// The command line of a case (exe, the file, --quiet, one thread, its
  /// folder, its values).
  std::vector<std::string> case_command(const Case &c, const std::filesystem::path &folder, const std::string &exe);
  /// A command as a shell reads it.
  std::string command_text(const std::vector<std::string> &args);

  /// Runs each command with --validate (after the executable), `jobs` at
  /// once, stderr into scratch/validate-<i>.err; the exit codes.
  std::vector<int> validate_commands(const std::vector<std::vector<std::string>> &commands,
                                     const std::filesystem::path &scratch, unsigned jobs);
  /// The last error line of a case's stderr, without its "kolsky: error: ".
  std::string error_line(const std::filesystem::path &stderr_path);

  /// The path of this executable.
  std::string self_executable();

  /// A scratch folder made now and removed with everything in it when the
  /// object goes, also when a validation throws.
  struct ScratchFolder
  {
    explicit ScratchFolder(std::filesystem::path folder);
    ~ScratchFolder();
    ScratchFolder(const ScratchFolder &) = delete;
    ScratchFolder &operator=(const ScratchFolder &) = delete;
    std::filesystem::path path;
  };
  /// Cases at once a rank: the cores of its machine shared among the ranks
  /// on that machine.
  unsigned default_jobs(MPI_Comm comm);
  /// Waits for a non-blocking collective asleep: a rank blocked in MPI
  /// polls at full speed, which takes a core from the cases of the others.
  void wait_asleep(MPI_Request &request);

  /// The command line of a command that runs cases: `kolsky WORD FILE.prm
  /// [--jobs N] [--validate]`.
  struct CasesCommandLine
  {
    std::string file;
    unsigned jobs = 0; ///< 0: not given
    bool validate_only = false;
  };
  /// Reads argv[2...]; on bad usage prints one line ("kolsky: error: WORD:
  /// ...") and returns false. `what` names the file in the messages
  /// ("sweep file"), `placeholder` in the usage ("SWEEP.prm").
  bool read_cases_command_line(int argc, char **argv, const std::string &word, const std::string &what,
                               const std::string &placeholder, CasesCommandLine &out);

  /// Runs `set_up` (the reading and checking before any case runs) and
  /// returns the exit code it comes to: 0, or for an input error, a stop by
  /// a signal or any other failure the code and, on rank 0, one line
  /// ("kolsky: error: ...", "kolsky: WORD stopped: ...").
  int exit_code_of_set_up(const std::function<void()> &set_up, const std::string &word, int rank);

  std::string read_text(const std::filesystem::path &path);
  /// Writes through a .partial file renamed into place, so that a reader
  /// never sees half a file.
  void write_atomically(const std::filesystem::path &path, const std::string &text);
  /// The shortest of 15 to 17 digits that reads back as the same double; ""
  /// for a NaN or an infinity.
  std::string number_text(double v);
  /// The entries of a comma-separated list, trimmed.
  std::vector<std::string> split_list(const std::string &text, char separator = ',');
  std::string trim(const std::string &s);
} // namespace kolsky::scenes::cases
