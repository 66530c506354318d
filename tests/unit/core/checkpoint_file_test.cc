// Checkpoint files: what is written is read back; a damaged, truncated or
// foreign file is refused with its reason.
#include <kolsky/core/binary_record.h>
#include <kolsky/core/checkpoint_file.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace kolsky::core;

namespace
{
  std::string temp_path(const std::string &name)
  {
    return (std::filesystem::temp_directory_path() / ("kolsky_" + name)).string();
  }

  Checkpoint example()
  {
    Checkpoint c;
    c.header.scene = "dem_lattice";
    c.header.particles = 600, c.header.contacts = 1700, c.header.parameters_digest = 0x1234abcd;
    c.header.step = 7000, c.header.time = 1e-4;
    BinaryWriter w;
    w.pod(3.5), w.vec(std::vector<float>{1, 2, 3}), w.str("text");
    c.add("state", w.bytes());
    c.add("parameters", "Lattice/Columns = 30\n");
    return c;
  }

  std::string reason_of(const std::string &path)
  {
    try
      {
        read_checkpoint(path);
      }
    catch (const CheckpointError &e)
      {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        return e.reason();
      }
    return "accepted";
  }
} // namespace

TEST(CheckpointFile, RoundTripsHeaderAndSections)
{
  const std::string path = temp_path("checkpoint_round_trip.bin");
  write_checkpoint(path, example());
  const Checkpoint c = read_checkpoint(path);
  EXPECT_EQ(c.header.scene, "dem_lattice");
  EXPECT_EQ(c.header.particles, 600u);
  EXPECT_EQ(c.header.contacts, 1700u);
  EXPECT_EQ(c.header.parameters_digest, 0x1234abcdu);
  EXPECT_EQ(c.header.step, 7000u);
  EXPECT_EQ(c.header.time, 1e-4);
  EXPECT_EQ(c.section("parameters"), "Lattice/Columns = 30\n");
  BinaryReader r(c.section("state"), "state");
  double x = 0;
  std::vector<float> v;
  std::string s;
  r.pod(x), r.vec(v), r.str(s);
  r.expect_end();
  EXPECT_EQ(x, 3.5);
  EXPECT_EQ(v, (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(s, "text");
  EXPECT_THROW(c.section("none"), InputError);
  std::remove(path.c_str());
}

TEST(CheckpointFile, RefusesDamagedTruncatedAndForeignFiles)
{
  const std::string path = temp_path("checkpoint_damaged.bin");
  write_checkpoint(path, example());
  const auto size = std::filesystem::file_size(path);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(std::streamoff(size / 2));
    f.write("\xde\xad\xbe\xef", 4);
  }
  EXPECT_NE(reason_of(path).find("damaged"), std::string::npos);

  write_checkpoint(path, example());
  std::filesystem::resize_file(path, size - 10);
  EXPECT_NE(reason_of(path).find("truncated"), std::string::npos);

  std::ofstream(path) << "set Scene = dem_lattice\n";
  EXPECT_NE(reason_of(path).find("not a Kolsky checkpoint"), std::string::npos);

  std::remove(path.c_str());
  EXPECT_NE(reason_of(path).find("cannot be opened"), std::string::npos);
}

TEST(CheckpointFile, ReaderRefusesBytesThatEndEarly)
{
  BinaryWriter w;
  w.vec(std::vector<double>{1, 2, 3});
  const std::string cut = w.bytes().substr(0, w.bytes().size() - 1);
  BinaryReader r(cut, "section 'state'");
  std::vector<double> v;
  EXPECT_THROW(r.vec(v), InputError);
}
