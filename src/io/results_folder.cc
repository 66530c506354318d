#include <kolsky/io/results_file.h>
#include <kolsky/io/results_folder.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <set>
#include <sstream>

namespace kolsky::io
{
  namespace
  {
    std::string utc_now()
    {
      const std::time_t now = std::time(nullptr);
      char buffer[32];
      std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
      return buffer;
    }

    FolderOwner read_owner(int fd)
    {
      std::string text(256, '\0');
      const ssize_t n = pread(fd, text.data(), text.size(), 0);
      text.resize(n > 0 ? std::size_t(n) : 0);
      FolderOwner owner;
      std::istringstream lines(text);
      for (std::string key; lines >> key;)
        if (key == "pid")
          lines >> owner.pid;
        else if (key == "started")
          lines >> owner.started_utc;
      return owner;
    }

    bool ends_with(const std::string &text, const std::string &end)
    {
      return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
    }

    /// A name that only a Kolsky run gives a file in its results folder.
    bool written_by_a_run(const std::string &name, const std::set<std::string> &csv_files)
    {
      static const std::set<std::string> fixed = {"run.h5",           "run.h5.partial",       "summary.json",
                                                  "summary.json.partial", "specimen_minerals.png", "specimen_grains.png",
                                                  "image_minerals.png", "image_grains.png"};
      return fixed.count(name) || csv_files.count(name) || ends_with(name, ".vtu") || ends_with(name, ".pvd") ||
             ends_with(name, ".vtu.partial") || ends_with(name, ".pvd.partial") ||
             name.find("checkpoint") != std::string::npos;
    }
  } // namespace

  FolderBusy::FolderBusy(const std::filesystem::path &folder, FolderOwner owner)
    : std::runtime_error("the results folder '" + folder.string() + "' is in use by another run")
    , owner_(std::move(owner))
  {}

  FolderLock::FolderLock(const std::filesystem::path &folder)
  {
    const std::string path = (folder / file_name).string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw std::runtime_error("cannot create the lock file '" + path + "': " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
      {
        const int error = errno;
        const FolderOwner owner = read_owner(fd_);
        ::close(fd_);
        fd_ = -1;
        if (error == EWOULDBLOCK)
          throw FolderBusy(folder, owner);
        throw std::runtime_error("cannot lock '" + path + "': " + std::strerror(error));
      }
    const std::string text = "pid " + std::to_string(::getpid()) + "\nstarted " + utc_now() + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, text.data(), text.size(), 0) != ssize_t(text.size()))
      {
        const int error = errno;
        ::close(fd_);
        throw std::runtime_error("cannot write the lock file '" + path + "': " + std::strerror(error));
      }
  }

  FolderLock::~FolderLock()
  {
    if (fd_ >= 0)
      ::close(fd_); // drops the flock
  }

  std::optional<FolderOwner> FolderLock::live_owner(const std::filesystem::path &folder)
  {
    const int fd = ::open((folder / file_name).c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
      return std::nullopt;
    std::optional<FolderOwner> owner;
    if (::flock(fd, LOCK_SH | LOCK_NB) != 0)
      {
        if (errno == EWOULDBLOCK)
          owner = read_owner(fd);
      }
    ::close(fd);
    return owner;
  }

  std::vector<std::filesystem::path> earlier_run_files(const std::filesystem::path &folder,
                                                       const std::vector<std::string> &series)
  {
    std::set<std::string> csv_files;
    for (const auto &name : series)
      csv_files.insert(name + ".csv");
    const auto earlier_results = folder / "run.h5";
    std::error_code ec;
    if (std::filesystem::is_regular_file(earlier_results, ec))
      try
        {
          for (const auto &name : list_series(earlier_results.string()))
            csv_files.insert(name + ".csv");
        }
      catch (const std::exception &)
        {
          // An unreadable earlier file (a run killed as it began) names no series.
        }
    std::vector<std::filesystem::path> files;
    for (const auto &entry : std::filesystem::directory_iterator(folder, ec))
      if (entry.is_regular_file(ec) && written_by_a_run(entry.path().filename().string(), csv_files))
        files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
  }
} // namespace kolsky::io
