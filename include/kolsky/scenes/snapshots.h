#pragma once

// Field snapshots, as every scene with fields writes them: the request
// (`Snapshot times`, on the scene's own clock), the clock that takes each
// snapshot once, and one ParaView index (.pvd) a series (particles.pvd,
// cracks.pvd, bar.pvd, ...), rewritten after every snapshot so that a run
// killed at any point leaves an index of the files it wrote. doc/fields.md
// lists the series and their fields.

#include <kolsky/core/binary_record.h>
#include <kolsky/core/checkpoint_file.h>
#include <kolsky/core/parameters.h>
#include <kolsky/io/pvd.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace kolsky::scenes
{
  /// The entry `Snapshot times` in the subsection the caller has open: a
  /// list of times on the scene's clock, s, none by default.
  struct SnapshotRequest
  {
    std::vector<double> times; ///< increasing, s

    /// `clock` says what the scene's clock counts from, for the entry's
    /// documentation ("from the start of the run").
    static void declare(core::ParameterSet &prm, const std::string &clock, const std::string &series);
    /// prm.fail naming the entry for times that repeat.
    void parse(const core::ParameterSet &prm);
    bool empty() const { return times.empty(); }
  };

  /// The snapshots of one run: for each requested time, once the scene's
  /// clock has reached it, every series writes one file, <series>_<k>.vtu,
  /// and its index <series>.pvd is written again with it.
  class Snapshots
  {
  public:
    /// Writes the series' file at `path` with the state at scene time t.
    using Writer = std::function<void(const std::string &path, double t)>;

    Snapshots(SnapshotRequest request, std::filesystem::path folder);

    /// A series, before the first snapshot; each takes a file a snapshot.
    void add_series(const std::string &name, Writer writer);

    /// Takes every snapshot whose time the scene's clock `t` has reached and
    /// that is not yet taken: call after every step.
    void sample(double t);

    unsigned taken() const { return taken_; }
    bool requested() const { return !request_.empty(); }

    /// The clock and every series' index, as a checkpoint's section
    /// `section_name`; a run restored from it goes on with the same clock
    /// and indexes.
    static constexpr const char *section_name = "snapshots";
    void save(core::Checkpoint &checkpoint) const;
    /// Restores the clock and the indexes saved in `checkpoint` (none when
    /// it has no snapshot section) and brings the files they list into this
    /// run's folder: copied from `checkpoint_folder` when that is another
    /// folder. A listed file that is no longer there leaves the index, with
    /// a note on stdout. Call after add_series.
    void restore(const core::Checkpoint &checkpoint, const std::filesystem::path &checkpoint_folder);
    /// The snapshot files a checkpoint's indexes list, under
    /// `checkpoint_folder`: a restart into that folder keeps them.
    static std::vector<std::string> files_of(const core::Checkpoint &checkpoint,
                                             const std::filesystem::path &checkpoint_folder);

  private:
    struct Series
    {
      std::string name;
      Writer writer;
      std::vector<io::PvdEntry> entries;
    };
    void write_index(const Series &series) const;

    SnapshotRequest request_;
    std::filesystem::path folder_;
    std::vector<Series> series_;
    unsigned taken_ = 0;
  };
} // namespace kolsky::scenes
