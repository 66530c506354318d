#include <kolsky/core/input_error.h>
#include <kolsky/grains/specimen_file.h>

#include <gtest/gtest.h>

#include <hdf5.h>

#include <cstdint>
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

// A flattened disc keeps its shape through a file; a shape code this build
// does not know (a newer file) is refused with a message, not misread.
TEST(SpecimenFile, FlattenedShapeAndUnknownShapeCode)
{
  PackingParameters P;
  P.shape = SpecimenShape::flattened(0.003, 20);
  SpecimenData d;
  d.packing = build_packing(P);
  d.grains.minerals = {"quartz"};
  d.grains.grain_mineral = {0};
  d.grains.particle_grain.assign(d.packing.size(), 0);
  d.mineral_density = {2650};
  const auto path = (std::filesystem::temp_directory_path() / "kolsky_specimen_flat_test.h5").string();
  save_specimen(path, d);
  const SpecimenData e = load_specimen(path);
  EXPECT_EQ(e.packing.shape.kind, SpecimenShape::Kind::flattened_disc);
  EXPECT_EQ(e.packing.shape.flat_x, P.shape.flat_x);
  EXPECT_EQ(e.packing.shape.radius, P.shape.radius);
  EXPECT_DOUBLE_EQ(e.packing.shape.area(), P.shape.area());

  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t attr = H5Aopen(file, "shape", H5P_DEFAULT);
    ASSERT_GE(attr, 0);
    const std::uint8_t unknown = 7;
    ASSERT_GE(H5Awrite(attr, H5T_NATIVE_UINT8, &unknown), 0);
    H5Aclose(attr);
    H5Fclose(file);
  }
  try
    {
      load_specimen(path);
      FAIL() << "no error";
    }
  catch (const kolsky::core::InputError &error)
    {
      EXPECT_NE(std::string(error.what()).find("unknown specimen shape code 7"), std::string::npos) << error.what();
    }
  std::filesystem::remove(path);
}
