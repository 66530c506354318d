#pragma once

// The grain-based disc the SHPB and Brazilian scenes load (with bars, with
// platens; both along x): where it comes from (built or loaded, plain or
// flattened) and its extent.

#include <kolsky/dem/model.h>
#include <kolsky/grains/specimen_recipe.h>

#include <memory>
#include <string>

namespace kolsky::grains
{
  /// Subsection "Specimen source": build the disc from the recipe, or load a
  /// specimen file, and the flattening angle of its loaded flats.
  struct SpecimenSource
  {
    std::string source = "build"; ///< build, file (or none where the scene allows it)
    std::string file;
    double flattening_deg = 0;    ///< loading angle 2 alpha of the flats; 0 = plain disc

    /// `choices` is the Selection pattern of Source ("build|file" or
    /// "build|file|none"); `none_meaning` documents none when allowed.
    static void declare(core::ParameterSet &prm, const std::string &choices, const std::string &none_meaning);
    /// Reads the entries; a built flattened disc is packed to its flats
    /// (recipe.flatten).
    void parse(const core::ParameterSet &prm, SpecimenRecipe &recipe);
  };

  /// A disc in a DEM model, with the extent the loading faces and the
  /// measurements are placed by.
  struct DiscSpecimen
  {
    std::unique_ptr<dem::Model> model;
    std::size_t grains = 0;
    double x_min = 0, x_max = 0, y_min = 0, y_max = 0; ///< bounding box of the particles [m]
    double diameter = 0; ///< D of the stress formula (across the flats' normal if flattened) [m]
    bool rectangle = false; ///< a rectangular block (the uniaxial test's), not a disc

    /// The bounding-box centre [m].
    dem::Vec2 centre() const { return {0.5 * (x_min + x_max), 0.5 * (y_min + y_max)}; }
    /// The loaded faces sit at x = centre().x +- this [m].
    double face_half_distance() const { return 0.5 * (x_max - x_min); }
  };

  /// Builds (or loads and, when flattened, cuts) the disc into a new model
  /// with `options` (thickness from the specimen). Reports the specimen's
  /// counts and extent under "specimen." in the context's summary.
  DiscSpecimen make_disc_specimen(const SpecimenContext &context, const SpecimenSource &source,
                                  const SpecimenRecipe &recipe, dem::ModelOptions options);
} // namespace kolsky::grains
