#include <kolsky/core/input_error.h>
#include <kolsky/grains/specimen_file.h>

#include <gtest/gtest.h>

#include <filesystem>

using namespace kolsky::grains;

TEST(SpecimenFile, RoundTripIsExact)
{
  PackingParameters P;
  P.shape.radius = 0.003;
  SpecimenData d;
  d.packing = build_packing(P);
  d.grains.minerals = {"quartz", "feldspar"};
  d.grains.grain_mineral = {0, 1, 1};
  for (std::size_t p = 0; p < d.packing.size(); ++p)
    d.grains.particle_grain.push_back(std::uint32_t(p % 3));
  d.mineral_density = {2650, 2600};
  d.thickness       = 0.025;
  d.bond_gap        = 1e-6;
  d.bond_seed       = 42;
  d.bonds.i         = {0, 1, 2};
  d.bonds.j         = {1, 2, 3};
  d.bonds.klass     = {0, 1, 2};
  d.bonds.tensile   = {23e6f, 105e6f, 90e6f};
  d.bonds.cohesion  = {50e6f, 196e6f, 142e6f};
  const auto path   = (std::filesystem::temp_directory_path() / "kolsky_specimen_test.h5").string();
  save_specimen(path, d);
  const SpecimenData e = load_specimen(path);
  std::filesystem::remove(path);
  EXPECT_EQ(e.packing.radii, d.packing.radii);
  ASSERT_EQ(e.packing.centres.size(), d.packing.centres.size());
  for (std::size_t p = 0; p < d.packing.size(); ++p)
    EXPECT_EQ(e.packing.centres[p], d.packing.centres[p]);
  EXPECT_EQ(e.packing.shape.radius, d.packing.shape.radius);
  EXPECT_EQ(e.grains.minerals, d.grains.minerals);
  EXPECT_EQ(e.grains.grain_mineral, d.grains.grain_mineral);
  EXPECT_EQ(e.grains.particle_grain, d.grains.particle_grain);
  EXPECT_EQ(e.mineral_density, d.mineral_density);
  EXPECT_EQ(e.bonds.i, d.bonds.i);
  EXPECT_EQ(e.bonds.klass, d.bonds.klass);
  EXPECT_EQ(e.bonds.tensile, d.bonds.tensile);
  EXPECT_EQ(e.bonds.cohesion, d.bonds.cohesion);
  EXPECT_EQ(e.bond_seed, 42u);
  EXPECT_EQ(e.thickness, 0.025);
}

TEST(SpecimenFile, BadFile)
{
  try
    {
      load_specimen(std::string(KOLSKY_TEST_DATA_DIR) + "/geomac/LICENSE");
      FAIL() << "no error";
    }
  catch (const kolsky::core::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos) << e.what();
    }
}
