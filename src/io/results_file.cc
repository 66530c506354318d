#include <kolsky/io/results_file.h>
#include <kolsky/io/results_folder.h>

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

static_assert(sizeof(hid_t) == sizeof(std::int64_t), "hid_t is expected to be 64-bit (HDF5 >= 1.10)");

namespace kolsky::io
{
  namespace
  {
    [[noreturn]] void fail(const std::string &what)
    {
      throw std::runtime_error(what);
    }

    void check(herr_t status, const std::string &what)
    {
      if (status < 0)
        fail("HDF5 could not " + what);
    }

    hid_t check_id(hid_t id, const std::string &what)
    {
      if (id < 0)
        fail("HDF5 could not " + what);
      return id;
    }

    /// Silences HDF5's own error stack printing while alive: we report errors
    /// as one sentence ourselves.
    struct QuietHdf5
    {
      QuietHdf5() { H5Eget_auto2(H5E_DEFAULT, &func, &data), H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
      ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func, data); }
      H5E_auto2_t func = nullptr;
      void *data = nullptr;
    };

    /// Variable-length UTF-8 strings: h5py reads them as str, h5dump as text.
    hid_t utf8_string_type()
    {
      const hid_t type = H5Tcopy(H5T_C_S1);
      H5Tset_size(type, H5T_VARIABLE);
      H5Tset_cset(type, H5T_CSET_UTF8);
      return type;
    }

    void set_string_attribute(hid_t object, const std::string &name, const std::string &value)
    {
      const hid_t type = utf8_string_type();
      const hid_t space = H5Screate(H5S_SCALAR);
      if (H5Aexists(object, name.c_str()) > 0)
        H5Adelete(object, name.c_str());
      const hid_t attr = check_id(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                                  "create attribute '" + name + "'");
      const char *data = value.c_str();
      check(H5Awrite(attr, type, &data), "write attribute '" + name + "'");
      H5Aclose(attr);
      H5Sclose(space);
      H5Tclose(type);
    }

    std::string parent_of(const std::string &path)
    {
      const auto slash = path.find_last_of('/');
      return slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
    }

    std::string read_string_attribute(hid_t object, const char *name)
    {
      if (H5Aexists(object, name) <= 0)
        return {};
      const hid_t attr = H5Aopen(object, name, H5P_DEFAULT);
      const hid_t type = utf8_string_type();
      char *data = nullptr;
      std::string value;
      if (H5Aread(attr, type, &data) >= 0 && data)
        value = data;
      H5free_memory(data);
      H5Tclose(type);
      H5Aclose(attr);
      return value;
    }
  } // namespace

  // ------------------------------------------------------------------------

  TimeSeries::TimeSeries(std::int64_t group, std::string name, std::vector<Column> columns,
                         std::size_t chunk_rows)
    : name_(std::move(name)), columns_(std::move(columns))
  {
    if (columns_.empty())
      fail("time series '" + name_ + "' needs at least one column");
    const hid_t series_group = check_id(H5Gcreate2(group, name_.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                                        "create group /series/" + name_);
    const hsize_t initial = 0, unlimited = H5S_UNLIMITED, chunk = chunk_rows;
    for (const Column &c : columns_)
      {
        const hid_t space = H5Screate_simple(1, &initial, &unlimited);
        const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
        H5Pset_chunk(plist, 1, &chunk);
        const hid_t ds = check_id(H5Dcreate2(series_group, c.name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                             plist, H5P_DEFAULT),
                                  "create dataset /series/" + name_ + "/" + c.name);
        set_string_attribute(ds, "unit", c.unit);
        datasets_.push_back(ds);
        H5Pclose(plist);
        H5Sclose(space);
      }
    std::string order;
    for (const Column &c : columns_)
      order += (order.empty() ? "" : ",") + c.name;
    set_string_attribute(series_group, "columns", order);
    H5Gclose(series_group);
  }

  TimeSeries::~TimeSeries()
  {
    for (const std::int64_t ds : datasets_)
      H5Dclose(ds);
  }

  void TimeSeries::append(const std::vector<double> &row)
  {
    if (row.size() != columns_.size())
      fail("time series '" + name_ + "': a row of " + std::to_string(row.size()) + " values for " +
           std::to_string(columns_.size()) + " columns");
    buffer_.insert(buffer_.end(), row.begin(), row.end());
  }

  void TimeSeries::append(std::initializer_list<double> row)
  {
    append(std::vector<double>(row));
  }

  void TimeSeries::write_buffer()
  {
    const std::size_t n = rows_buffered();
    if (n == 0)
      return;
    std::vector<double> column(n);
    const hsize_t new_size = rows_on_disk_ + n, start = rows_on_disk_, count = n;
    for (std::size_t c = 0; c < columns_.size(); ++c)
      {
        for (std::size_t r = 0; r < n; ++r)
          column[r] = buffer_[r * columns_.size() + c];
        const hid_t ds = datasets_[c];
        check(H5Dset_extent(ds, &new_size), "extend /series/" + name_);
        const hid_t file_space = H5Dget_space(ds);
        H5Sselect_hyperslab(file_space, H5S_SELECT_SET, &start, nullptr, &count, nullptr);
        const hid_t mem_space = H5Screate_simple(1, &count, nullptr);
        check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem_space, file_space, H5P_DEFAULT, column.data()),
              "write /series/" + name_ + "/" + columns_[c].name);
        H5Sclose(mem_space);
        H5Sclose(file_space);
      }
    rows_on_disk_ += n;
    buffer_.clear();
  }

  // ------------------------------------------------------------------------

  ResultsFile::ResultsFile(const std::string &path, double flush_interval_seconds)
    : path_(path), flush_interval_(flush_interval_seconds), last_flush_(std::chrono::steady_clock::now())
  {
    QuietHdf5 quiet;
    file_ = H5Fcreate(partial_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0)
      fail("cannot create the results file '" + path + "': check that its folder exists and is writable");
    series_group_ = check_id(H5Gcreate2(file_, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /series");
  }

  ResultsFile::~ResultsFile()
  {
    try
      {
        flush();
      }
    catch (...)
      {
        // A destructor must not throw; the last flush is best effort.
      }
    series_.clear();
    if (series_group_ >= 0)
      H5Gclose(series_group_);
    if (file_ >= 0)
      H5Fclose(file_);
  }

  std::int64_t ResultsFile::ensure_group(const std::string &group_path)
  {
    if (group_path == "/")
      return H5Gopen2(file_, "/", H5P_DEFAULT);
    std::string so_far;
    std::stringstream parts(group_path);
    std::string part;
    while (std::getline(parts, part, '/'))
      {
        if (part.empty())
          continue;
        so_far += "/" + part;
        if (H5Lexists(file_, so_far.c_str(), H5P_DEFAULT) <= 0)
          H5Gclose(check_id(H5Gcreate2(file_, so_far.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                            "create group " + so_far));
      }
    return check_id(H5Gopen2(file_, group_path.c_str(), H5P_DEFAULT), "open group " + group_path);
  }

  void ResultsFile::write_text(const std::string &dataset_path, const std::string &text)
  {
    const hid_t group = ensure_group(parent_of(dataset_path));
    const hid_t type = utf8_string_type();
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t ds = check_id(H5Dcreate2(file_, dataset_path.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT,
                                         H5P_DEFAULT),
                              "create dataset " + dataset_path);
    const char *data = text.c_str();
    check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &data), "write " + dataset_path);
    H5Dclose(ds);
    H5Sclose(space);
    H5Tclose(type);
    H5Gclose(group);
  }

  void ResultsFile::write_scalar(const std::string &dataset_path, double value, const std::string &unit)
  {
    const hid_t group = ensure_group(parent_of(dataset_path));
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t ds = check_id(H5Dcreate2(file_, dataset_path.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                         H5P_DEFAULT, H5P_DEFAULT),
                              "create dataset " + dataset_path);
    check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value), "write " + dataset_path);
    set_string_attribute(ds, "unit", unit);
    H5Dclose(ds);
    H5Sclose(space);
    H5Gclose(group);
  }

  namespace
  {
    template <typename T>
    void write_1d(hid_t file, const std::string &dataset_path, hid_t type, const std::vector<T> &values,
                  const std::string &unit)
    {
      const hsize_t n = values.size();
      const hid_t space = H5Screate_simple(1, &n, nullptr);
      const hid_t ds = check_id(H5Dcreate2(file, dataset_path.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT,
                                           H5P_DEFAULT),
                                "create dataset " + dataset_path);
      if (n > 0)
        check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "write " + dataset_path);
      set_string_attribute(ds, "unit", unit);
      H5Dclose(ds);
      H5Sclose(space);
    }
  } // namespace

  void ResultsFile::write_vector(const std::string &dataset_path, const std::vector<double> &values,
                                 const std::string &unit)
  {
    H5Gclose(ensure_group(parent_of(dataset_path)));
    write_1d(file_, dataset_path, H5T_NATIVE_DOUBLE, values, unit);
  }

  void ResultsFile::write_vector(const std::string &dataset_path, const std::vector<std::int64_t> &values,
                                 const std::string &unit)
  {
    H5Gclose(ensure_group(parent_of(dataset_path)));
    write_1d(file_, dataset_path, H5T_NATIVE_INT64, values, unit);
  }

  void ResultsFile::write_strings(const std::string &dataset_path, const std::vector<std::string> &values)
  {
    const hid_t group = ensure_group(parent_of(dataset_path));
    const hid_t type = utf8_string_type();
    const hsize_t size = values.size();
    const hid_t space = H5Screate_simple(1, &size, nullptr);
    const hid_t ds = check_id(H5Dcreate2(file_, dataset_path.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT,
                                         H5P_DEFAULT),
                              "create dataset " + dataset_path);
    std::vector<const char *> data;
    for (const auto &v : values)
      data.push_back(v.c_str());
    if (!data.empty())
      check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write " + dataset_path);
    H5Dclose(ds);
    H5Sclose(space);
    H5Tclose(type);
    H5Gclose(group);
  }

  void ResultsFile::write_attribute(const std::string &object_path, const std::string &name,
                                    const std::string &value)
  {
    const hid_t object = check_id(H5Oopen(file_, object_path.c_str(), H5P_DEFAULT), "open " + object_path);
    set_string_attribute(object, name, value);
    H5Oclose(object);
  }

  TimeSeries &ResultsFile::create_series(const std::string &name, std::vector<TimeSeries::Column> columns)
  {
    if (has_series(name))
      fail("time series '" + name + "' was created twice");
    // Chunks of about 4 KiB a column: small enough for short series, large
    // enough that long ones are not dominated by chunk bookkeeping.
    series_.emplace_back(new TimeSeries(series_group_, name, std::move(columns), 512));
    return *series_.back();
  }

  bool ResultsFile::has_series(const std::string &name) const
  {
    return std::any_of(series_.begin(), series_.end(), [&](const auto &s) { return s->name() == name; });
  }

  std::vector<std::string> ResultsFile::series_names() const
  {
    std::vector<std::string> names;
    for (const auto &s : series_)
      names.push_back(s->name());
    return names;
  }

  void ResultsFile::flush()
  {
    for (auto &s : series_)
      s->write_buffer();
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush " + path_);
    // Until its first flush the file's structure is not all on disk: it
    // takes its name only then, so that a run killed at any moment leaves
    // no run.h5 or a readable one. HDF5 keeps writing to the renamed file.
    if (!in_place_)
      {
        if (std::rename(partial_path().c_str(), path_.c_str()) != 0)
          fail("cannot move the results file into place at '" + path_ + "'");
        in_place_ = true;
      }
    last_flush_ = std::chrono::steady_clock::now();
  }

  void ResultsFile::flush_if_due()
  {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_flush_).count() >= flush_interval_)
      flush();
  }

  // ------------------------------------------------------------------------

  namespace
  {
    herr_t note_lock_error(unsigned, const H5E_error2_t *error, void *found)
    {
      if (error->min_num == H5E_CANTLOCKFILE)
        *static_cast<bool *>(found) = true;
      return 0;
    }

    /// Whether the HDF5 call that just failed failed on the file's lock.
    bool failed_on_file_lock()
    {
      bool found = false;
      H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, note_lock_error, &found);
      return found;
    }

    /// A run still going holds HDF5's lock on its run.h5: the message says
    /// so, with the run's pid when its folder's lock names it.
    [[noreturn]] void fail_on_live_file(const std::string &path)
    {
      const auto folder = std::filesystem::absolute(path).parent_path();
      const auto owner = FolderLock::live_owner(folder);
      const std::string who =
        owner && owner->pid > 0 ? "the run with pid " + std::to_string(owner->pid) : "a run that is still going";
      fail("'" + path + "' is still being written by " + who +
           " (HDF5 locks the file while it writes): wait until the run ends, or read the rows flushed so far with "
           "HDF5_USE_FILE_LOCKING=FALSE in the environment");
    }

    struct ReadFile
    {
      explicit ReadFile(const std::string &path)
      {
        QuietHdf5 quiet;
        id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        if (id < 0 && failed_on_file_lock())
          fail_on_live_file(path);
        if (id < 0)
          fail("cannot open '" + path + "' as an HDF5 results file");
      }
      ~ReadFile() { H5Fclose(id); }
      hid_t id;
    };

    herr_t collect_name(hid_t, const char *name, const H5L_info_t *, void *names)
    {
      static_cast<std::vector<std::string> *>(names)->push_back(name);
      return 0;
    }

    std::vector<std::string> children(hid_t group)
    {
      std::vector<std::string> names;
      H5Literate(group, H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr, collect_name, &names);
      if (names.empty())
        H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names);
      return names;
    }
  } // namespace

  std::vector<std::string> list_series(const std::string &h5_path)
  {
    ReadFile file(h5_path);
    QuietHdf5 quiet;
    const hid_t group = H5Gopen2(file.id, "/series", H5P_DEFAULT);
    if (group < 0)
      return {};
    auto names = children(group);
    H5Gclose(group);
    return names;
  }

  void export_series_csv(const std::string &h5_path, const std::string &series_name, std::ostream &out)
  {
    ReadFile file(h5_path);
    QuietHdf5 quiet;
    const std::string group_path = "/series/" + series_name;
    const hid_t group = H5Gopen2(file.id, group_path.c_str(), H5P_DEFAULT);
    if (group < 0)
      {
        std::string known;
        for (const auto &n : list_series(h5_path))
          known += (known.empty() ? "" : ", ") + n;
        fail("'" + h5_path + "' has no time series '" + series_name + "'; it has: " +
             (known.empty() ? "none" : known));
      }
    std::vector<std::string> names;
    std::stringstream order(read_string_attribute(group, "columns"));
    for (std::string c; std::getline(order, c, ',');)
      names.push_back(c);
    if (names.empty())
      names = children(group);

    std::vector<std::vector<double>> data;
    std::vector<std::string> units;
    std::size_t rows = 0;
    for (const auto &n : names)
      {
        const hid_t ds = check_id(H5Dopen2(group, n.c_str(), H5P_DEFAULT), "open " + group_path + "/" + n);
        const hid_t space = H5Dget_space(ds);
        hsize_t size = 0;
        H5Sget_simple_extent_dims(space, &size, nullptr);
        std::vector<double> values(size);
        if (size > 0)
          check(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
                "read " + group_path + "/" + n);
        units.push_back(read_string_attribute(ds, "unit"));
        rows = data.empty() ? size : std::min<std::size_t>(rows, size);
        data.push_back(std::move(values));
        H5Sclose(space);
        H5Dclose(ds);
      }
    H5Gclose(group);

    for (std::size_t c = 0; c < names.size(); ++c)
      out << (c ? "," : "") << names[c] << " [" << units[c] << "]";
    out << '\n' << std::setprecision(17);
    for (std::size_t r = 0; r < rows; ++r)
      {
        for (std::size_t c = 0; c < names.size(); ++c)
          out << (c ? "," : "") << data[c][r];
        out << '\n';
      }
  }
} // namespace kolsky::io
