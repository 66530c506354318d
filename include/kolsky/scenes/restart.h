#pragma once

// What a scene's checkpoints belong to, and the check of one it restarts
// from: the scene's name and the run's parameters (core/checkpoint_file.h
// holds the file, its header and its checksum).

#include <kolsky/core/binary_record.h>
#include <kolsky/core/checkpoint_file.h>
#include <kolsky/core/parameters.h>

#include <cstdint>
#include <string>
#include <vector>

namespace kolsky::dem
{
  class Model;
}

namespace kolsky::scenes
{
  /// The parameters a checkpoint belongs to: every resolved entry, one
  /// "Sub/Entry = value" a line, but those that only say where and how a
  /// run writes and how many threads it takes (Output/..., Threads) and the
  /// scene's `free_entries` ("Sub/Entry": its checkpoint and restart entries,
  /// its end time), which a restart may change.
  std::string checkpoint_parameters(const core::ParameterSet &prm, const std::vector<std::string> &free_entries);

  /// Restores the DEM state of `checkpoint` into `model`, whose particles the
  /// scene has built again (core::InputError, led by `what`, when their
  /// number or the contacts' differ: `built` names them, "this lattice"),
  /// and returns the reader of the scene's own section.
  core::BinaryReader restore_dem_state(const core::Checkpoint &checkpoint, dem::Model &model, const std::string &what,
                                       const std::string &built);

  /// A scene's identity in its checkpoints, taken from its parameters at
  /// parse time.
  class RestartIdentity
  {
  public:
    RestartIdentity() = default;
    /// Call at the top level of the parameters (outside any subsection).
    RestartIdentity(std::string scene, const core::ParameterSet &prm, const std::vector<std::string> &free_entries);

    /// A checkpoint with this run's scene, parameter digest and parameters
    /// (section "parameters"); the caller adds the state and the counts.
    core::Checkpoint new_checkpoint(const core::CheckpointHeader &counts) const;

    /// Reads the checkpoint the entry `entry` of the current subsection names
    /// (its resolved path `path`) and checks that this scene with these
    /// parameters wrote it; prm.fail naming the file, line and entry and why
    /// not (damaged, another scene, which parameter differs) otherwise.
    core::Checkpoint read(const core::ParameterSet &prm, const std::string &entry, const std::string &path) const;

  private:
    std::string scene_;
    std::string parameters_;
    std::uint64_t digest_ = 0;
  };
} // namespace kolsky::scenes
