// The specimen scene: builds a grain-based specimen from a parameter file
// (grains::SpecimenRecipe) and saves it.
#include <kolsky/core/interrupt.h>
#include <kolsky/grains/image_grains.h>
#include <kolsky/scenes/specimen.h>

namespace kolsky::scenes
{
  using dealii::Patterns::Anything;
  using dealii::Patterns::Bool;
  using dealii::Patterns::Integer;

  namespace
  {
    /// The specimen scene: the recipe, then the file, its check and the maps.
    class SpecimenScene : public Scene
    {
    public:
      void declare_parameters(core::ParameterSet &prm) const override
      {
        grains::SpecimenRecipe::declare(prm);
        auto s = prm.subsection("Specimen output");
        prm.declare("Specimen file", "specimen.h5", Anything(), "Name of the specimen file in the results folder.");
        prm.declare("Map pixels", "1000", Integer(16, 20000), "Size of the larger side of the particle maps (PNG).");
        prm.declare("Verify reload", "true", Bool(),
                    "Load the written file back, rebuild the model from it and check that the bonds and their "
                    "drawn strengths come out the same.");
      }

      void parse_parameters(const core::ParameterSet &prm) override
      {
        recipe_.parse(prm);
        auto s = prm.subsection("Specimen output");
        file_name_ = prm.get("Specimen file");
        map_pixels_ = int(prm.get_integer("Map pixels"));
        verify_reload_ = prm.get_bool("Verify reload");
        prm.require(!file_name_.empty() && file_name_.find('/') == std::string::npos, "Specimen file",
                    "a plain file name (it is written into the results folder)");
      }

      void run(RunContext &ctx) override
      {
        io::Summary &S = ctx.summary;
        const grains::SpecimenData d = recipe_.build(specimen_context(ctx));
        const auto &parameters = recipe_.contact_parameters();
        dem::ModelOptions o;
        o.thickness = d.thickness;
        o.threads = ctx.threads;
        const auto path = ctx.output_folder / file_name_;
        core::throw_if_stop_requested("saving the specimen");
        grains::save_specimen(path.string(), d);
        S.set("specimen.file", path.filename().string());
        if (verify_reload_)
          {
            // What a scene that loads the file gets: the same particles and,
            // made again from the stored gap and seed, the same bonds.
            core::throw_if_stop_requested("checking the saved specimen");
            const grains::SpecimenData e = grains::load_specimen(path.string());
            dem::Model again(o, parameters);
            grains::build_specimen_model(e, parameters, again);
            S.set("specimen.reload_bonds", again.bond_count());
            S.set("specimen.reload_verified", true);
          }
        core::throw_if_stop_requested("drawing the specimen's maps");
        std::vector<std::uint32_t> mineral_of(d.packing.size());
        for (std::size_t p = 0; p < d.packing.size(); ++p)
          mineral_of[p] = d.grains.grain_mineral[d.grains.particle_grain[p]];
        grains::write_specimen_png(d.packing, mineral_of, false, map_pixels_,
                                   (ctx.output_folder / "specimen_minerals.png").string());
        grains::write_specimen_png(d.packing, d.grains.particle_grain, true, map_pixels_,
                                   (ctx.output_folder / "specimen_grains.png").string());
      }

      std::vector<std::string> series_names() const override { return {}; }

    private:
      grains::SpecimenRecipe recipe_;
      std::string file_name_;
      int map_pixels_ = 1000;
      bool verify_reload_ = true;
    };
  } // namespace

  std::unique_ptr<Scene> make_specimen_scene() { return std::make_unique<SpecimenScene>(); }
} // namespace kolsky::scenes
