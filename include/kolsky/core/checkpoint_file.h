#pragma once

// The file a checkpoint is kept in: a header that says what run it belongs
// to, named sections of bytes (the DEM model's state, a scene's own
// accumulators, the parameters it was written with) and a checksum over
// all of it. A restart reads the header and the checksum before it restores
// anything, so that a checkpoint of another run, or a damaged one, is
// refused with a sentence instead of being read as this run's state.

#include <kolsky/core/input_error.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace kolsky::core
{
  /// What a checkpoint belongs to and where in its run it was taken.
  struct CheckpointHeader
  {
    std::string scene;                   ///< the scene that wrote it
    std::uint64_t particles = 0;         ///< DEM particles at the checkpoint
    std::uint64_t contacts = 0;          ///< DEM contacts at the checkpoint
    std::uint64_t parameters_digest = 0; ///< fnv1a_64 of the run's parameters (checkpoint_parameters)
    std::uint64_t step = 0;              ///< steps done
    double time = 0.0;                   ///< simulated time reached, s
  };

  struct Checkpoint
  {
    CheckpointHeader header;
    std::vector<std::pair<std::string, std::string>> sections; ///< name, bytes

    void add(const std::string &name, std::string bytes) { sections.emplace_back(name, std::move(bytes)); }
    /// The bytes of a section; InputError when there is none of that name.
    const std::string &section(const std::string &name) const;
  };

  /// A checkpoint that cannot be used: reason() says why in words ("it is
  /// damaged: its checksum does not match its contents"), what() adds the
  /// file ("checkpoint 'PATH': REASON").
  class CheckpointError : public InputError
  {
  public:
    CheckpointError(const std::string &path, const std::string &reason)
      : InputError("checkpoint '" + path + "': " + reason)
      , reason_(reason)
    {}
    const std::string &reason() const { return reason_; }

  private:
    std::string reason_;
  };

  /// 64-bit FNV-1a hash of the bytes (the checksum and the parameters' digest).
  std::uint64_t fnv1a_64(std::string_view bytes);

  /// Writes the checkpoint to PATH.tmp and renames it into place, so that a
  /// crash never leaves half a checkpoint under the real name. InputError
  /// when the file cannot be written.
  void write_checkpoint(const std::string &path, const Checkpoint &checkpoint);
  /// Reads a checkpoint; CheckpointError when the file cannot be read, is
  /// not a Kolsky checkpoint, is truncated or fails its checksum.
  Checkpoint read_checkpoint(const std::string &path);
} // namespace kolsky::core
