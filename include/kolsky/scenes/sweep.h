#pragma once

#include <kolsky/scenes/cases.h>

#include <map>
#include <string>
#include <vector>

namespace kolsky::scenes
{
  /// One varied entry of a sweep file: `Sub/Entry` and its values as written.
  struct SweepEntry
  {
    std::string entry;
    std::vector<std::string> values;
    unsigned line = 0; ///< where the sweep file sets it
  };

  /// A sweep file's `subsection Rate fits`: the paper's rate study over the
  /// sweep's cases (analysis::fit_rate_study), with the static test's results
  /// beside them.
  struct SweepRateFits
  {
    bool requested = false;
    std::string strain_rate_key = "strain_rate_secant_per_s";
    std::string strength_key = "dynamic_tensile_strength_Pa";
    std::string static_strength_key = "static_tensile_strength_Pa";
    /// results folders of the static test, absolute: each a run's folder
    /// (summary.json) or a sweep's folder (its finished cases)
    std::vector<std::string> static_results;
    unsigned static_results_line = 0;
  };

  /// What a sweep file (doc/sweep.md) asks: one scene file, the entries to
  /// vary and how their lists combine, the seeds, the folder.
  struct SweepSpec
  {
    std::string sweep_file;      ///< as named on the command line
    std::string parameter_file;  ///< the scene's file, absolute
    unsigned parameter_file_line = 0;
    std::string folder;          ///< the sweep folder, absolute
    bool zip = false;            ///< Combine = zip (else product)
    std::vector<SweepEntry> vary;
    SweepEntry seeds;            ///< entry = Seed entry; values empty without seeds
    unsigned jobs = 0;           ///< 0: the cores of this machine shared among its ranks
    SweepRateFits rate_fits;
  };

  /// One case: its index in the sweep's order, its values (one a varied
  /// entry, then the seed) and its folder name made from them.
  using SweepCase = cases::Case;

  /// Reads a sweep file; core::InputError, one line naming the file, the line
  /// and the entry, when it is malformed.
  SweepSpec read_sweep_file(const std::string &path);

  /// The cases of a sweep in their order: the product (first entry slowest)
  /// or the zip of the varied lists, each crossed with every seed.
  std::vector<SweepCase> expand_sweep(const SweepSpec &spec);

  /// `kolsky sweep SWEEP.prm [--jobs N]`: runs every case as a child kolsky
  /// process, several at once, spread over the MPI ranks when started under
  /// mpirun, and writes sweep.h5, sweep.csv and sweep.json. Initialises MPI
  /// itself; returns the exit code.
  int run_sweep(int argc, char **argv);
} // namespace kolsky::scenes
