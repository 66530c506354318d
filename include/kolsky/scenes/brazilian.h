#pragma once

#include <kolsky/scenes/scene.h>

#include <memory>

namespace kolsky::scenes
{
  /// `brazilian`: the static Brazilian test of the grain-based disc (SPEC 5's
  /// 13.3 MPa). The disc the SHPB scene loads (built or loaded, plain or
  /// flattened) between two rigid platens that close at a constant speed
  /// under local damping, along x as the bars do. No bars are built. Reports
  /// the static tensile strength 2 P / (pi D t), how static the loading was
  /// (platen forces' agreement and kinetic share at the peak), E and nu from
  /// the gauges on the axis, cracks, damage, fragments and the energy
  /// balance, with the paper's static figures beside them.
  std::unique_ptr<Scene> make_brazilian_scene();
} // namespace kolsky::scenes
