#include <kolsky/io/results_file.h>

#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

using kolsky::io::ResultsFile;

namespace
{
  /// A file in a directory of its own that is removed with it.
  struct ScratchFile
  {
    explicit ScratchFile(const std::string &name)
      : dir(std::filesystem::temp_directory_path() / ("kolsky_io_test_" + std::to_string(::getpid())))
      , path((dir / name).string())
    {
      std::filesystem::create_directories(dir);
    }
    ~ScratchFile()
    {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
    const std::filesystem::path dir;
    const std::string path;
  };

  /// Reads a 1-D double dataset with the plain HDF5 API, independently of ResultsFile.
  std::vector<double> read_dataset(const std::string &file, const std::string &path)
  {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    EXPECT_GE(f, 0) << file;
    const hid_t ds = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    EXPECT_GE(ds, 0) << path;
    const hid_t space = H5Dget_space(ds);
    hsize_t n = 1; // a scalar dataspace has rank 0 and one value
    if (H5Sget_simple_extent_ndims(space) == 1)
      H5Sget_simple_extent_dims(space, &n, nullptr);
    std::vector<double> v(n);
    if (n)
      H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(space);
    H5Dclose(ds);
    H5Fclose(f);
    return v;
  }
} // namespace

TEST(ResultsFile, SeriesAndScalarsRoundTrip)
{
  const ScratchFile scratch("roundtrip.h5");
  const std::string &path = scratch.path;
  {
    ResultsFile results(path);
    auto &series = results.create_series("energy", {{"time", "s"}, {"kinetic", "J"}});
    for (int i = 0; i < 1500; ++i) // more than one chunk
      series.append({i * 1e-6, 0.5 * i * i});
    results.write_scalar("/results/peak", 29.5e6, "Pa");
    results.write_text("/input/parameters.prm", "set Scene = bar_wave\n");
    EXPECT_THROW(results.create_series("energy", {{"x", "m"}}), std::runtime_error);
    EXPECT_THROW(series.append({1.0}), std::runtime_error);
  }
  const auto t = read_dataset(path, "/series/energy/time");
  const auto k = read_dataset(path, "/series/energy/kinetic");
  ASSERT_EQ(t.size(), 1500u);
  ASSERT_EQ(k.size(), 1500u);
  EXPECT_DOUBLE_EQ(t[1499], 1499e-6);
  EXPECT_DOUBLE_EQ(k[1000], 0.5e6);
  EXPECT_DOUBLE_EQ(read_dataset(path, "/results/peak").at(0), 29.5e6);

  std::ostringstream csv;
  kolsky::io::export_series_csv(path, "energy", csv);
  std::istringstream lines(csv.str());
  std::string header, first;
  std::getline(lines, header);
  std::getline(lines, first);
  EXPECT_EQ(header, "time [s],kinetic [J]");
  EXPECT_EQ(first, "0,0");
  EXPECT_EQ(kolsky::io::list_series(path), std::vector<std::string>{"energy"});
  try
    {
      kolsky::io::export_series_csv(path, "nope", csv);
      FAIL();
    }
  catch (const std::runtime_error &e)
    {
      EXPECT_NE(std::string(e.what()).find("has no time series 'nope'; it has: energy"), std::string::npos);
    }
}

TEST(ResultsFile, UnwritablePathIsASentence)
{
  try
    {
      ResultsFile results("/nonexistent-folder/run.h5");
      FAIL();
    }
  catch (const std::runtime_error &e)
    {
      EXPECT_STREQ(e.what(), "cannot create the results file '/nonexistent-folder/run.h5': check that its folder "
                             "exists and is writable");
    }
}

// A writer killed with SIGKILL leaves a file that opens and holds every row up
// to its last flush.
TEST(ResultsFile, SurvivesSigkillAfterFlush)
{
  const ScratchFile scratch("killed.h5");
  const std::string &path = scratch.path;
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0)
    {
      ResultsFile results(path, 1e9);
      auto &series = results.create_series("signal", {{"time", "s"}, {"value", "Pa"}});
      for (int i = 0; i < 700; ++i)
        series.append({double(i), 2.0 * i});
      results.flush();
      for (int i = 700; i < 900; ++i) // buffered, never flushed
        series.append({double(i), 2.0 * i});
      const char byte = 1;
      if (write(ready[1], &byte, 1) != 1)
        _exit(1);
      for (;;)
        pause();
    }
  char byte = 0;
  ASSERT_EQ(read(ready[0], &byte, 1), 1);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const auto v = read_dataset(path, "/series/signal/value");
  ASSERT_EQ(v.size(), 700u);
  EXPECT_DOUBLE_EQ(v[699], 1398.0);
}
