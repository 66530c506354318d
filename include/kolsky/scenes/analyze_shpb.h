#pragma once

#include <kolsky/scenes/scene.h>

namespace kolsky::scenes
{
  /// The three-wave analysis of a recorded SHPB test (lab or simulation):
  /// gauge signals from CSV, bar and specimen from the parameter file.
  /// `kolsky analyze-shpb RECORD.csv SETUP.prm` runs it with Record/File set.
  std::unique_ptr<Scene> make_analyze_shpb_scene();
} // namespace kolsky::scenes
