#include <kolsky/grains/disc_specimen.h>
#include <kolsky/grains/specimen_file.h>

#include <algorithm>
#include <cmath>

namespace kolsky::grains
{
  using dealii::Patterns::Anything;
  using dealii::Patterns::Double;
  using dealii::Patterns::Selection;

  void SpecimenSource::declare(core::ParameterSet &prm, const std::string &choices, const std::string &none_meaning)
  {
    auto s = prm.subsection("Specimen source");
    prm.declare("Source", "build", Selection(choices),
                "build: make the specimen from the subsections Specimen, Grains, Minerals and Intergranular (as "
                "the specimen scene does); file: load a specimen file the specimen scene wrote (the contact "
                "parameters still come from Minerals and Intergranular)" +
                  (none_meaning.empty() ? std::string(".") : "; none: " + none_meaning));
    prm.declare("File", "", Anything(), "The specimen file for Source = file, relative to this file.");
    prm.declare("Flattening angle", "0", Double(0, 60),
                "Loading angle 2 alpha of a flattened Brazilian disc (Wang et al.): two flats normal to the "
                "loading axis, each subtending 2 alpha, so the faces load the disc over a flat 2 R sin(alpha) "
                "wide instead of a line; degrees, 0 keeps the full disc. Source = build packs the flattened "
                "outline, with its rim row of particles along each flat; Source = file cuts the loaded disc "
                "at the flats, which leaves them rough at the particle scale. The reported stress stays "
                "2 P / (pi D t); Hondros' solution, with P the resultant of the pressure on each flat, puts "
                "the centre's stress at (sin 2 alpha - alpha) / sin alpha times that: 0.96 at 20 deg, 0.86 at "
                "40 deg.");
  }

  void SpecimenSource::parse(const core::ParameterSet &prm, SpecimenRecipe &recipe)
  {
    std::string flattening_setting;
    {
      auto s = prm.subsection("Specimen source");
      source = prm.get("Source");
      if (source == "file")
        file = prm.get_input_file("File");
      flattening_deg = prm.get_double("Flattening angle");
      flattening_setting = prm.setting("Flattening angle");
    }
    recipe.parse(prm);
    if (flattening_deg > 0 && source == "build")
      recipe.flatten(flattening_deg, flattening_setting);
  }

  DiscSpecimen make_disc_specimen(const SpecimenContext &ctx, const SpecimenSource &source,
                                  const SpecimenRecipe &recipe, dem::ModelOptions options)
  {
    SpecimenData data;
    if (source.source == "file")
      {
        data = load_specimen(source.file);
        ctx.summary.set("specimen.file", source.file);
      }
    else
      data = recipe.build(ctx);
    if (source.flattening_deg > 0)
      ctx.summary.set("specimen.flattening_angle_deg", source.flattening_deg);
    if (source.flattening_deg > 0 && source.source == "file")
      {
        // A loaded disc is cut at the flats: keep the particles wholly
        // inside the flattened outline of the disc they fill. (A built one
        // was packed to the flats.)
        double radius = 0;
        for (std::size_t i = 0; i < data.packing.size(); ++i)
          radius = std::max(radius, data.packing.centres[i].norm() + data.packing.radii[i]);
        Packing kept;
        kept.shape = SpecimenShape::flattened(radius, source.flattening_deg);
        std::vector<std::uint32_t> grain_of;
        for (std::size_t i = 0; i < data.packing.size(); ++i)
          if (kept.shape.holds(data.packing.centres[i], data.packing.radii[i]))
            {
              kept.centres.push_back(data.packing.centres[i]);
              kept.radii.push_back(data.packing.radii[i]);
              grain_of.push_back(data.grains.particle_grain[i]);
            }
        ctx.summary.set("specimen.particles_cut_by_flats", data.packing.size() - kept.size());
        data.packing = std::move(kept);
        data.grains.particle_grain = std::move(grain_of);
        data.bonds = {}; // made anew on the cut disc
      }
    options.thickness = data.thickness;
    DiscSpecimen disc;
    disc.model = std::make_unique<dem::Model>(options, recipe.contact_parameters());
    build_specimen_model(data, recipe.contact_parameters(), *disc.model);
    disc.grains = data.grains.grains();
    disc.rectangle = data.packing.shape.kind == SpecimenShape::Kind::rectangle;
    ctx.summary.set("specimen.particles", disc.model->particles().size());
    ctx.summary.set("specimen.bonds", disc.model->bond_count());
    ctx.summary.set("specimen.grains", disc.grains);
    ctx.summary.set("specimen.thickness_m", data.thickness);

    const auto &p = disc.model->particles();
    disc.x_min = disc.y_min = INFINITY;
    disc.x_max = disc.y_max = -INFINITY;
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        disc.x_min = std::min(disc.x_min, p.x[i] - p.radius[i]);
        disc.x_max = std::max(disc.x_max, p.x[i] + p.radius[i]);
        disc.y_min = std::min(disc.y_min, p.y[i] - p.radius[i]);
        disc.y_max = std::max(disc.y_max, p.y[i] + p.radius[i]);
      }
    // A flattened disc is D across its flats' normal, less between them.
    disc.diameter = source.flattening_deg > 0 ? disc.y_max - disc.y_min : disc.x_max - disc.x_min;
    if (!disc.rectangle)
      ctx.summary.set("specimen.diameter_m", disc.diameter);
    ctx.summary.set("specimen.height_m", disc.y_max - disc.y_min);
    ctx.summary.set("specimen.distance_between_faces_m", disc.x_max - disc.x_min);
    return disc;
  }
} // namespace kolsky::grains
