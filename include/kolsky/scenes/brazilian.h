#pragma once

#include <kolsky/scenes/scene.h>

#include <memory>

namespace kolsky::scenes
{
  /// `brazilian`: the static Brazilian test of the grain-based disc
  /// (doc/model.md 5: 13.3 MPa). The disc the SHPB scene loads (built or
  /// loaded, plain or flattened) between two rigid platens that close at a
  /// constant speed under local damping, along x as the bars do. No bars are built. Reports
  /// the static tensile strength 2 P / (pi D t), how static the loading was
  /// (platen forces' agreement and kinetic share at the peak), E and nu from
  /// the gauges on the axis, cracks, damage, fragments and the energy
  /// balance, with the paper's static figures beside them.
  std::unique_ptr<Scene> make_brazilian_scene();

  /// `uniaxial_compression`: the same platens closing on a rectangular block
  /// of the grain-based rock along x, the test the paper calibrated E, nu
  /// and the uniaxial compressive strength against (42.3 GPa, 0.21, 129.6
  /// MPa). E and nu come from gauges in the block's uniform middle, where
  /// sigma_xx = -P / (H t) and sigma_yy = 0, fitted from 10 % to 50 % of the
  /// peak; the platens' closure gives a second, softer modulus (it includes
  /// the platen contacts and the end zones).
  std::unique_ptr<Scene> make_uniaxial_compression_scene();
} // namespace kolsky::scenes
