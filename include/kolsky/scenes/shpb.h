#pragma once

#include <kolsky/scenes/scene.h>

#include <memory>

namespace kolsky::scenes
{
  /// `shpb`: the split Hopkinson pressure bar. An incident and a transmitted
  /// FEM bar (fem1d, fem2d or axisymmetric) coupled at their end faces to the
  /// grain-based DEM disc (doc/model.md 3.3), a prescribed pulse at the free
  /// end of the incident bar, non-reflecting far ends, bar gauges A and B,
  /// specimen gauges SG1-SG3 on the loading axis. The run's phases: bars
  /// alone until the incident front is about to reach the specimen, bars and
  /// disc coupled for the specimen time, bars alone until the gauges have
  /// recorded what the faces saw. Then the three-wave analysis (doc/model.md
  /// 4), cracks, damage, energies and fragments go to run.h5 and the summary,
  /// with the paper's Test 1 beside them.
  std::unique_ptr<Scene> make_shpb_scene();
} // namespace kolsky::scenes
