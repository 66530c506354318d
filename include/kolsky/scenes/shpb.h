#pragma once

#include <kolsky/scenes/scene.h>

#include <memory>

namespace kolsky::scenes
{
  /// `shpb`: the split Hopkinson pressure bar. An incident and a transmitted
  /// FEM bar (fem1d, fem2d or axisymmetric) coupled at their end faces to the
  /// grain-based DEM disc (SPEC 3.3), a pulse or a striker at the free end of
  /// the incident bar, non-reflecting far ends, bar gauges A and B, specimen
  /// gauges SG1-SG3 on the loading axis. The DEM sleeps until the incident
  /// front is about to reach the specimen; the bars run on until the gauges
  /// have recorded what the faces saw. Then the three-wave analysis (SPEC 4),
  /// cracks, damage, energies and fragments go to run.h5 and the summary,
  /// with the paper's Test 1 beside them.
  std::unique_ptr<Scene> make_shpb_scene();
} // namespace kolsky::scenes
