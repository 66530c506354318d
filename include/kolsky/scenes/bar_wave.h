#pragma once

#include <kolsky/scenes/scene.h>

#include <memory>

namespace kolsky::scenes
{
  /// `bar_wave`: one FEM bar (fem1d, fem2d or axisymmetric), a pulse at its
  /// x = 0 end (half-sine, trapezoid, smooth ramp, CSV table or a striker
  /// impact) and strain gauges. Writes every gauge's strain, stress and the
  /// two theories (the model's own dispersion relation -- d'Alembert,
  /// Rayleigh-Lamb plane stress or Pochhammer-Chree -- and elementary rod
  /// theory) to run.h5, and reports each gauge's errors against both.
  std::unique_ptr<Scene> make_bar_wave_scene();
} // namespace kolsky::scenes
