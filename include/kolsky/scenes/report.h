#pragma once

namespace kolsky::scenes
{
  /// `kolsky report RESULTS [--out DIR] [--x KEY]` (doc/report.md): the
  /// figures and the HTML page of a run's or a sweep's results folder.
  /// The drawing is Python's (tools/kolsky_report.py under the interpreter
  /// CMake found with numpy, h5py and matplotlib); this checks the folder
  /// and the interpreter, then becomes the script, so that its exit code is
  /// the command's. argv as main received it.
  int run_report(int argc, char **argv);
} // namespace kolsky::scenes
