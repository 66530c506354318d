#pragma once

#include <kolsky/grains/specimen_recipe.h>
#include <kolsky/scenes/scene.h>

#include <memory>

namespace kolsky::scenes
{
  /// `specimen`: builds a grain-based specimen once (grains::SpecimenRecipe:
  /// a dense packing, doc/model.md 2.1; grains from a tessellation or from an
  /// image, doc/model.md 2.2; bonds with per-class strengths, doc/model.md 2.3),
  /// saves it as an HDF5 specimen file and reports the packing, grain and bond
  /// statistics; PNG maps of the minerals and grains go beside the results.
  std::unique_ptr<Scene> make_specimen_scene();

  /// The specimen build's view of a run: its summary, results folder and
  /// threads, and the run's stop request checked between the build's stages.
  inline grains::SpecimenContext specimen_context(RunContext &ctx)
  {
    return {ctx.summary, ctx.output_folder, ctx.threads, &RunContext::throw_if_stop_requested};
  }
} // namespace kolsky::scenes
