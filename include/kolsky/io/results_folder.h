#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace kolsky::io
{
  /// The run that holds a results folder, as its lock file says.
  struct FolderOwner
  {
    long pid = 0; ///< 0 when the file does not say (the owner is still writing it)
    std::string started_utc;
  };

  /// Thrown by FolderLock when a live process holds the folder.
  class FolderBusy : public std::runtime_error
  {
  public:
    FolderBusy(const std::filesystem::path &folder, FolderOwner owner);
    const FolderOwner &owner() const { return owner_; }

  private:
    FolderOwner owner_;
  };

  /// One run's exclusive claim on a results folder: an flock on
  /// <folder>/.kolsky.lock for the object's life, with the pid and the start
  /// time written inside. The kernel drops the lock when the process ends,
  /// however it ends, so the folder of a killed run is free again at once
  /// (the file itself stays: removing it would let two runs lock two files).
  class FolderLock
  {
  public:
    static constexpr const char *file_name = ".kolsky.lock";

    /// Locks an existing folder. Throws FolderBusy when a live run holds it,
    /// std::runtime_error when the lock file cannot be made.
    explicit FolderLock(const std::filesystem::path &folder);
    ~FolderLock();
    FolderLock(const FolderLock &) = delete;
    FolderLock &operator=(const FolderLock &) = delete;

    /// The live run holding `folder`, if any; for messages only (the probe
    /// takes and drops a shared lock).
    static std::optional<FolderOwner> live_owner(const std::filesystem::path &folder);

  private:
    int fd_ = -1;
  };

  /// The files an earlier run left in `folder` (not in its subfolders):
  /// run.h5, summary.json and their partial forms, checkpoints, VTU
  /// snapshots and their .pvd indexes, specimen maps, and <series>.csv for every name in `series`
  /// or in the earlier run.h5. Other files are the user's and are not listed.
  std::vector<std::filesystem::path> earlier_run_files(const std::filesystem::path &folder,
                                                       const std::vector<std::string> &series);
} // namespace kolsky::io
