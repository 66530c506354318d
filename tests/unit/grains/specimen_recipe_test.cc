#include <kolsky/core/input_error.h>
#include <kolsky/grains/disc_specimen.h>
#include <kolsky/grains/specimen_recipe.h>

#include <gtest/gtest.h>

using namespace kolsky;

namespace
{
  // A small disc: a few thousand particles, four minerals by default.
  const char *small_disc = "subsection Specimen\n  set Diameter = 0.008\n  set Seed = 3\nend\n";

  void parse(grains::SpecimenRecipe &recipe, grains::SpecimenSource *source, const std::string &text)
  {
    const auto file = core::ParameterFile::from_text(text, "recipe.prm");
    core::ParameterSet prm("test");
    grains::SpecimenRecipe::declare(prm);
    if (source)
      grains::SpecimenSource::declare(prm, "build|file", "");
    prm.parse(file);
    if (source)
      source->parse(prm, recipe);
    else
      recipe.parse(prm);
  }
} // namespace

// The recipe builds without a scene: statistics into the summary, the stop
// check called between the stages, and bonds that the model makes again.
TEST(SpecimenRecipe, BuildsAndReportsWithoutAScene)
{
  grains::SpecimenRecipe recipe;
  parse(recipe, nullptr, small_disc);
  io::Summary summary;
  int checks = 0;
  const grains::SpecimenContext context{summary, ".", 1, [&] { ++checks; }};
  const grains::SpecimenData d = recipe.build(context);
  EXPECT_EQ(checks, 2);
  EXPECT_GT(d.packing.size(), 1000u);
  EXPECT_EQ(summary.number("packing.particles"), double(d.packing.size()));
  EXPECT_EQ(summary.number("bonds.count"), double(d.bonds.size()));
  EXPECT_TRUE(summary.has("grains.count"));
  dem::ModelOptions o;
  o.thickness = d.thickness;
  dem::Model model(o, recipe.contact_parameters());
  EXPECT_EQ(grains::build_specimen_model(d, recipe.contact_parameters(), model), d.bonds.size());
  EXPECT_EQ(grains::bonds_of(model).tensile, d.bonds.tensile);
}

TEST(DiscSpecimen, FlattenedDiscReportsItsExtent)
{
  grains::SpecimenRecipe recipe;
  grains::SpecimenSource source;
  parse(recipe, &source, std::string(small_disc) + "subsection Specimen source\n  set Flattening angle = 20\nend\n");
  io::Summary summary;
  const auto disc = grains::make_disc_specimen({summary, ".", 1, {}}, source, recipe, dem::ModelOptions{});
  EXPECT_EQ(summary.number("specimen.flattening_angle_deg"), 20.0);
  EXPECT_EQ(summary.number("specimen.particles"), double(disc.model->particles().size()));
  // Between the flats the disc is narrower than across them.
  EXPECT_LT(disc.x_max - disc.x_min, disc.diameter);
  EXPECT_NEAR(disc.diameter, 0.008, 2e-5); // the rim row touches the arc near the poles
}
