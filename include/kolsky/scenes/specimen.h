#pragma once

#include <kolsky/dem/model.h>
#include <kolsky/grains/specimen_file.h>
#include <kolsky/scenes/scene.h>

#include <memory>

namespace kolsky::scenes
{
  /// `specimen`: builds a grain-based specimen once -- a dense packing
  /// (SPEC 2.1), grains from a tessellation or from an image (SPEC 2.2), bonds
  /// with per-class strengths (SPEC 2.3) -- saves it as an HDF5 specimen file
  /// and reports the packing, grain and bond statistics; PNG maps of the
  /// minerals and grains go beside the results.
  std::unique_ptr<Scene> make_specimen_scene();

  /// The parameter subsections of a grain-based specimen (Specimen, Grains,
  /// Minerals, Intergranular) and the build they describe: packing, grains
  /// (tessellation or image) and bonds. The specimen scene saves what it
  /// builds; the SHPB scene builds it in place.
  class SpecimenRecipe
  {
  public:
    SpecimenRecipe();
    ~SpecimenRecipe();
    static void declare(core::ParameterSet &prm);
    void parse(const core::ParameterSet &prm);
    /// Packs the disc of subsection Specimen into its flattened outline of
    /// loading angle 2 alpha (degrees), with the rim row along the flats, so
    /// each flat is as smooth as a wall row can be. Throws core::InputError
    /// when the Specimen shape is not a disc.
    void flatten(double loading_angle_deg);
    /// Builds the specimen; packing, grain and bond statistics go to the
    /// summary, image maps (if the grains come from an image) to the results
    /// folder.
    grains::SpecimenData build(RunContext &ctx) const;
    const dem::ContactParameters &contact_parameters() const;
    double thickness() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
  };

  /// Puts a specimen into an empty model: its particles (density of their
  /// mineral, mineral and grain ids), then its bonds, made again with the
  /// file's gap tolerance and seed under `parameters` (transgranular set m is
  /// mineral m of the file). Throws core::InputError when the bonds made
  /// differ from the file's (another packing, parameters or DEM version).
  /// Returns the number of bonds.
  std::size_t build_specimen_model(const grains::SpecimenData &data, const dem::ContactParameters &parameters,
                                   dem::Model &model);

  /// The bonds of a model (intact bonded contacts) as the specimen file holds them.
  grains::SpecimenData::Bonds bonds_of(const dem::Model &model);
} // namespace kolsky::scenes
