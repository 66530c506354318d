#pragma once

// The index of a time series of VTK files: a ParaView collection (.pvd),
// one DataSet element a snapshot with its time and file. ParaView opens a
// .pvd as one object whose time steps are its snapshots.

#include <string>
#include <vector>

namespace kolsky::io
{
  struct PvdEntry
  {
    double time = 0;  ///< s
    std::string file; ///< relative to the index's folder
  };

  /// Writes the collection to PATH.partial and renames it into place, so
  /// that a run killed while it writes leaves the previous index whole.
  /// std::runtime_error naming the path on failure.
  void write_pvd(const std::string &path, const std::vector<PvdEntry> &entries);

  /// The entries of a collection write_pvd wrote (for tests and restarts);
  /// std::runtime_error naming the path when it cannot be read.
  std::vector<PvdEntry> read_pvd(const std::string &path);
} // namespace kolsky::io
