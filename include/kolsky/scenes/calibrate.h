#pragma once

#include <string>
#include <utility>
#include <vector>

namespace kolsky::scenes
{
  /// One scene entry a calibration parameter acts on.
  struct CalibrationUse
  {
    std::string entry;      ///< Sub/Entry of the scenes
    bool multiplies = true; ///< multiplies the scene's value (element-wise for a list), or sets it
    unsigned line = 0;      ///< the line of the Multiplies or Sets that names it
  };

  /// A micro-parameter the calibration adjusts: a scale on scene entries or
  /// a value it sets, with its start and bounds (> 0: the steps are in ln p).
  struct CalibrationParameter
  {
    std::string name;
    double start = 1, lower = 0, upper = 0;
    std::vector<CalibrationUse> uses;
    unsigned line = 0; ///< where the calibration file opens its subsection
  };

  /// A summary key of one scene, the value it should reach, and the
  /// exponents d ln y / d ln p the first step assumes.
  struct CalibrationTarget
  {
    std::string name;
    std::string scene; ///< the label of a scene of the calibration
    std::string key;   ///< a dotted summary key
    double value = 0, tolerance = 0; ///< the target (> 0) and its relative tolerance
    std::vector<std::pair<std::string, double>> exponents; ///< parameter name, initial exponent
    unsigned line = 0, key_line = 0;
  };

  /// A scene of the calibration: its file, the --set changes every one of its
  /// runs takes (not written into the calibrated file), and the calibrated
  /// file to write.
  struct CalibrationScene
  {
    std::string label;
    std::string parameter_file; ///< absolute
    std::vector<std::pair<std::string, std::string>> overrides;
    std::string calibrated_file; ///< absolute
    unsigned line = 0;           ///< the line of its Parameter file
  };

  /// What a calibration file (doc/calibrate.md) asks.
  struct CalibrationSpec
  {
    std::string file;   ///< as named on the command line
    std::string folder; ///< absolute
    std::vector<CalibrationScene> scenes;
    std::vector<CalibrationParameter> parameters;
    std::vector<CalibrationTarget> targets;
    std::string seed_entry;
    std::vector<std::string> seeds;
    unsigned seeds_line = 0;
    unsigned maximum_iterations = 8;
    double largest_step = 2.0; ///< the factor a parameter changes by at most in one iteration
    unsigned jobs = 0;
  };

  /// Reads a calibration file; core::InputError, one line naming the file,
  /// the line and the entry, when it is malformed. The scenes are not read.
  CalibrationSpec read_calibration_file(const std::string &path);

  /// `kolsky calibrate CALIBRATION.prm [--jobs N] [--validate]`: adjusts the
  /// parameters until the scenes' summary keys reach the targets, runs the
  /// result over the seeds, and writes calibration.json and the calibrated
  /// scene files. Initialises MPI itself; returns the exit code.
  int run_calibrate(int argc, char **argv);
} // namespace kolsky::scenes
