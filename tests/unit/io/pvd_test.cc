#include <kolsky/io/pvd.h>
#include <kolsky/io/vtu.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace
{
  fs::path scratch(const std::string &name)
  {
    const fs::path p = fs::temp_directory_path() / ("kolsky_pvd_test_" + std::to_string(::getpid())) / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }
} // namespace

TEST(Pvd, ReadsBackTheTimesAndFilesItWrote)
{
  const fs::path folder = scratch("round_trip");
  const std::string index = (folder / "particles.pvd").string();
  // a time no short decimal holds, and a name with a character XML escapes
  const std::vector<kolsky::io::PvdEntry> entries{{0.1 + 0.2, "particles_0.vtu"}, {1.0 / 3.0, "a&b_1.vtu"}};
  kolsky::io::write_pvd(index, entries);
  const auto read = kolsky::io::read_pvd(index);
  ASSERT_EQ(read.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
    {
      EXPECT_EQ(read[k].time, entries[k].time);
      EXPECT_EQ(read[k].file, entries[k].file);
    }
  EXPECT_FALSE(fs::exists(index + ".partial")) << "the temporary stays behind";
  fs::remove_all(folder.parent_path());
}

TEST(Pvd, ARewriteReplacesTheIndexWhole)
{
  const fs::path folder = scratch("rewrite");
  const std::string index = (folder / "bar.pvd").string();
  kolsky::io::write_pvd(index, {{0.0, "bar_0.vtu"}, {1e-6, "bar_1.vtu"}, {2e-6, "bar_2.vtu"}});
  // a half-written temporary of a killed writer does not touch the index
  std::ofstream(index + ".partial") << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"";
  EXPECT_EQ(kolsky::io::read_pvd(index).size(), 3u);
  kolsky::io::write_pvd(index, {{0.0, "bar_0.vtu"}});
  const auto read = kolsky::io::read_pvd(index);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].file, "bar_0.vtu");
  fs::remove_all(folder.parent_path());
}

TEST(Pvd, RefusesAnIndexCutShort)
{
  const fs::path folder = scratch("cut");
  const std::string index = (folder / "cut.pvd").string();
  std::ofstream(index) << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\">\n<Collection>\n";
  EXPECT_THROW(kolsky::io::read_pvd(index), std::runtime_error);
  fs::remove_all(folder.parent_path());
}

TEST(Vtu, LeavesNoTemporaryAndWholeFile)
{
  const fs::path folder = scratch("vtu");
  kolsky::io::PointCloud cloud;
  cloud.x = {0.0, 1.0};
  cloud.y = {0.0, 0.0};
  cloud.scalars = {{"radius", {0.5, 0.5}}};
  const std::string path = (folder / "particles_0.vtu").string();
  kolsky::io::write_vtu(path, cloud, 1e-6);
  EXPECT_FALSE(fs::exists(path + ".partial"));
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
  fs::remove_all(folder.parent_path());
}
