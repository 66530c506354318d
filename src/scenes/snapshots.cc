#include <kolsky/core/input_error.h>
#include <kolsky/scenes/snapshots.h>

#include <algorithm>
#include <iostream>

namespace kolsky::scenes
{
  void SnapshotRequest::declare(core::ParameterSet &prm, const std::string &clock, const std::string &series)
  {
    prm.declare("Snapshot times", "", dealii::Patterns::List(dealii::Patterns::Double(0)),
                "Times " + clock + " at which field snapshots are written, s: " + series +
                  ", each a VTU file a time (<series>_<k>.vtu) with one index a series (<series>.pvd) that "
                  "ParaView opens as a time series. Empty (the default) writes none.");
  }

  void SnapshotRequest::parse(const core::ParameterSet &prm)
  {
    times = prm.get_double_list("Snapshot times");
    std::sort(times.begin(), times.end());
    prm.require(std::adjacent_find(times.begin(), times.end()) == times.end(), "Snapshot times",
                "distinct times (each is one snapshot of every series)");
  }

  Snapshots::Snapshots(SnapshotRequest request, std::filesystem::path folder)
    : request_(std::move(request))
    , folder_(std::move(folder))
  {}

  void Snapshots::add_series(const std::string &name, Writer writer)
  {
    series_.push_back({name, std::move(writer), {}});
  }

  void Snapshots::write_index(const Series &series) const
  {
    io::write_pvd((folder_ / (series.name + ".pvd")).string(), series.entries);
  }

  void Snapshots::sample(double t)
  {
    while (taken_ < request_.times.size() && t >= request_.times[taken_])
      {
        const std::string k = std::to_string(taken_);
        for (Series &s : series_)
          {
            const std::string file = s.name + "_" + k + ".vtu";
            s.writer((folder_ / file).string(), t);
            s.entries.push_back({t, file});
            write_index(s);
          }
        ++taken_;
      }
  }

  namespace
  {
    struct SavedSeries
    {
      std::string name;
      std::vector<io::PvdEntry> entries;
    };

    std::vector<SavedSeries> read_section(const core::Checkpoint &checkpoint, std::uint32_t &taken)
    {
      taken = 0;
      const auto &sections = checkpoint.sections;
      if (std::none_of(sections.begin(), sections.end(),
                       [](const auto &s) { return s.first == Snapshots::section_name; }))
        return {};
      core::BinaryReader r(checkpoint.section(Snapshots::section_name), "the checkpoint's snapshot index");
      r.pod(taken);
      std::uint64_t n = 0;
      r.pod(n);
      std::vector<SavedSeries> saved(std::size_t(std::min<std::uint64_t>(n, 1000)));
      for (SavedSeries &s : saved)
        {
          r.str(s.name);
          std::vector<double> times;
          r.vec(times);
          for (const double t : times)
            {
              io::PvdEntry e;
              e.time = t;
              r.str(e.file);
              s.entries.push_back(e);
            }
        }
      r.expect_end();
      return saved;
    }
  } // namespace

  void Snapshots::save(core::Checkpoint &checkpoint) const
  {
    core::BinaryWriter w;
    w.pod(std::uint32_t(taken_));
    w.pod(std::uint64_t(series_.size()));
    for (const Series &s : series_)
      {
        w.str(s.name);
        std::vector<double> times;
        for (const io::PvdEntry &e : s.entries)
          times.push_back(e.time);
        w.vec(times);
        for (const io::PvdEntry &e : s.entries)
          w.str(e.file);
      }
    checkpoint.add(section_name, w.bytes());
  }

  void Snapshots::restore(const core::Checkpoint &checkpoint, const std::filesystem::path &checkpoint_folder)
  {
    namespace fs = std::filesystem;
    std::uint32_t taken = 0;
    const auto saved = read_section(checkpoint, taken);
    taken_ = taken;
    std::error_code ec;
    const bool same_folder = fs::equivalent(checkpoint_folder, folder_, ec);
    for (const SavedSeries &from : saved)
      for (Series &s : series_)
        if (s.name == from.name)
          {
            s.entries.clear();
            for (const io::PvdEntry &e : from.entries)
              {
                const fs::path source = checkpoint_folder / e.file, target = folder_ / e.file;
                if (!same_folder && fs::is_regular_file(source, ec))
                  fs::copy_file(source, target, fs::copy_options::overwrite_existing, ec);
                if (ec || !fs::is_regular_file(target))
                  {
                    std::cout << "kolsky: note: the snapshot '" << source.string()
                              << "' of the checkpoint's index is gone; this run's " << s.name
                              << ".pvd goes on without it" << std::endl;
                    ec.clear();
                    continue;
                  }
                s.entries.push_back(e);
              }
            write_index(s);
          }
  }

  std::vector<std::string> Snapshots::files_of(const core::Checkpoint &checkpoint,
                                               const std::filesystem::path &checkpoint_folder)
  {
    std::uint32_t taken = 0;
    std::vector<std::string> files;
    for (const SavedSeries &s : read_section(checkpoint, taken))
      for (const io::PvdEntry &e : s.entries)
        files.push_back((checkpoint_folder / e.file).string());
    return files;
  }
} // namespace kolsky::scenes
