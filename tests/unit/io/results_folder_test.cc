#include <kolsky/io/results_file.h>
#include <kolsky/io/results_folder.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

using kolsky::io::FolderBusy;
using kolsky::io::FolderLock;

namespace
{
  /// A folder of its own, removed with everything in it.
  struct ScratchFolder
  {
    explicit ScratchFolder(const std::string &name)
      : path(std::filesystem::temp_directory_path() / ("kolsky_folder_test_" + std::to_string(::getpid())) / name)
    {
      std::filesystem::remove_all(path);
      std::filesystem::create_directories(path);
    }
    ~ScratchFolder()
    {
      std::error_code ignored;
      std::filesystem::remove_all(path.parent_path(), ignored);
    }
    void touch(const std::string &name) const { std::ofstream(path / name) << "x\n"; }
    const std::filesystem::path path;
  };
} // namespace

// A second claim on a held folder is refused and names the holder's pid; the
// folder is free again once the holder lets go.
TEST(FolderLock, OneHolderAtATime)
{
  const ScratchFolder folder("lock");
  {
    const FolderLock first(folder.path);
    EXPECT_EQ(FolderLock::live_owner(folder.path)->pid, long(::getpid()));
    try
      {
        const FolderLock second(folder.path);
        FAIL() << "a second lock on a held folder";
      }
    catch (const FolderBusy &e)
      {
        EXPECT_EQ(e.owner().pid, long(::getpid()));
        EXPECT_FALSE(e.owner().started_utc.empty());
      }
  }
  EXPECT_FALSE(FolderLock::live_owner(folder.path).has_value());
  EXPECT_NO_THROW(FolderLock again(folder.path));
}

// Only the names a run gives its files are an earlier run's; the user's
// files, and CSVs of series nobody named, stay.
TEST(EarlierRunFiles, NamesOnlyWhatARunWrites)
{
  const ScratchFolder folder("earlier");
  for (const char *name : {"run.h5", "run.h5.partial", "summary.json", "dem_checkpoint.bin", "particles_2.vtu",
                           "particles.pvd", "cracks_3.vtu.partial", "energy.csv", "specimen_grains.png", "notes.txt",
                           "mine.csv", "photo.png"})
    folder.touch(name);
  std::vector<std::string> names;
  for (const auto &p : kolsky::io::earlier_run_files(folder.path, {"energy"}))
    names.push_back(p.filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"cracks_3.vtu.partial", "dem_checkpoint.bin", "energy.csv",
                                             "particles.pvd", "particles_2.vtu", "run.h5", "run.h5.partial",
                                             "specimen_grains.png", "summary.json"}));
}

// The results file takes its name at its first flush, when its structure is
// all on disk.
TEST(ResultsFile, NamedAtTheFirstFlush)
{
  const ScratchFolder folder("named");
  const auto path = (folder.path / "run.h5").string();
  kolsky::io::ResultsFile results(path, 1e9);
  results.write_text("/input/parameters.prm", "set Scene = bar_wave\n");
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::exists(results.partial_path()));
  results.flush();
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(results.partial_path()));
}
