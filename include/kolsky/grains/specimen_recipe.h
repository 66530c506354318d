#pragma once

#include <kolsky/core/parameters.h>
#include <kolsky/dem/model.h>
#include <kolsky/grains/specimen_file.h>
#include <kolsky/io/summary.h>

#include <filesystem>
#include <functional>
#include <memory>

namespace kolsky::grains
{
  /// What a specimen build reports to and may use: the summary its statistics
  /// go to, the folder for its image maps, the threads of the model that makes
  /// the bonds, and a check between its stages that throws to stop the build
  /// (a run's stop request; empty: none).
  struct SpecimenContext
  {
    io::Summary &summary;
    std::filesystem::path output_folder;
    unsigned threads = 1;
    std::function<void()> check_stop;
  };

  /// The parameter subsections of a grain-based specimen (Specimen, Grains,
  /// Minerals, Intergranular) and the build they describe: packing
  /// (doc/model.md 2.1), grains from a tessellation or an image (doc/model.md
  /// 2.2) and bonds with per-class strengths (doc/model.md 2.3). The specimen
  /// scene saves what it builds; the SHPB and Brazilian scenes build it in place.
  class SpecimenRecipe
  {
  public:
    SpecimenRecipe();
    ~SpecimenRecipe();
    static void declare(core::ParameterSet &prm);
    void parse(const core::ParameterSet &prm);
    /// Packs the disc of subsection Specimen into its flattened outline of
    /// loading angle 2 alpha (degrees), with the rim row along the flats, so
    /// each flat is as smooth as a wall row can be. Throws core::InputError,
    /// led by `setting` (the angle's "FILE:LINE: Sub/Entry = 'value'"), when
    /// the Specimen shape is not a disc.
    void flatten(double loading_angle_deg, const std::string &setting);
    /// Builds the specimen; packing, grain and bond statistics go to the
    /// summary, image maps (if the grains come from an image) to the output
    /// folder.
    SpecimenData build(const SpecimenContext &context) const;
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
  std::size_t build_specimen_model(const SpecimenData &data, const dem::ContactParameters &parameters,
                                   dem::Model &model);

  /// The bonds of a model (intact bonded contacts) as the specimen file holds them.
  SpecimenData::Bonds bonds_of(const dem::Model &model);
} // namespace kolsky::grains
