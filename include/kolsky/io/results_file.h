#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace kolsky::io
{
  class ResultsFile;

  /// A table that grows by rows: one extendible 1-D dataset a column, each with
  /// its unit as an attribute, under /series/<name>. Rows are buffered in
  /// memory and written when the file is flushed, so that a run killed between
  /// flushes leaves a file that holds every row up to the last flush.
  class TimeSeries
  {
  public:
    struct Column
    {
      std::string name;
      std::string unit;
    };

    void append(const std::vector<double> &row);
    void append(std::initializer_list<double> row);

    const std::string &name() const { return name_; }
    const std::vector<Column> &columns() const { return columns_; }
    std::size_t rows_written() const { return rows_on_disk_; }
    std::size_t rows_buffered() const { return buffer_.size() / columns_.size(); }

    ~TimeSeries();
    TimeSeries(const TimeSeries &) = delete;
    TimeSeries &operator=(const TimeSeries &) = delete;

  private:
    friend class ResultsFile;
    TimeSeries(std::int64_t group, std::string name, std::vector<Column> columns,
               std::size_t chunk_rows);
    void write_buffer();

    std::string name_;
    std::vector<Column> columns_;
    std::vector<std::int64_t> datasets_;
    std::vector<double> buffer_; // row-major, columns_.size() values a row
    std::size_t rows_on_disk_ = 0;
  };

  /// The run.h5 of a results folder. Everything a run writes into HDF5 goes
  /// through this class; it owns the HDF5 handles.
  class ResultsFile
  {
  public:
    /// Creates the file as <path>.partial, which takes the name `path` at the
    /// first flush (replacing a file of that name). Throws std::runtime_error
    /// naming the path when it cannot be created.
    explicit ResultsFile(const std::string &path, double flush_interval_seconds = 5.0);
    ~ResultsFile();
    ResultsFile(const ResultsFile &) = delete;
    ResultsFile &operator=(const ResultsFile &) = delete;

    const std::string &path() const { return path_; }
    /// Where the file is until its first flush.
    std::string partial_path() const { return path_ + ".partial"; }

    /// A UTF-8 string dataset (the prm text, a log) at an absolute path; the
    /// intermediate groups are created.
    void write_text(const std::string &dataset_path, const std::string &text);
    /// A scalar double dataset with a unit attribute.
    void write_scalar(const std::string &dataset_path, double value, const std::string &unit);
    /// A 1-D double dataset with a unit attribute.
    void write_vector(const std::string &dataset_path, const std::vector<double> &values,
                      const std::string &unit);
    /// A 1-D integer dataset.
    void write_vector(const std::string &dataset_path, const std::vector<std::int64_t> &values,
                      const std::string &unit);
    /// A 1-D dataset of UTF-8 strings (a table's text column).
    void write_strings(const std::string &dataset_path, const std::vector<std::string> &values);
    /// A string attribute on an existing group or dataset ("/" for the root).
    void write_attribute(const std::string &object_path, const std::string &name,
                         const std::string &value);

    /// Creates /series/<name> with the given columns. The returned reference
    /// lives as long as this file.
    TimeSeries &create_series(const std::string &name, std::vector<TimeSeries::Column> columns);
    bool has_series(const std::string &name) const;
    /// The series created so far, in creation order.
    std::vector<std::string> series_names() const;

    /// Writes buffered rows and flushes the file to disk now.
    void flush();
    /// Flushes when the configured wall-clock interval has passed since the
    /// last flush. Cheap to call every step.
    void flush_if_due();

  private:
    std::int64_t ensure_group(const std::string &group_path);
    std::string path_;
    std::int64_t file_ = -1;
    double flush_interval_;
    std::chrono::steady_clock::time_point last_flush_;
    std::vector<std::unique_ptr<TimeSeries>> series_;
    std::int64_t series_group_ = -1;
    bool in_place_ = false; ///< renamed to path_ (after the first flush)
  };

  /// Reads /series/<name> of an existing file and writes it as CSV with a
  /// header "column [unit],...". Throws std::runtime_error with a sentence when
  /// the file or the series does not exist.
  void export_series_csv(const std::string &h5_path, const std::string &series_name,
                         std::ostream &out);
  /// Names of the series in a file, for error messages and listings.
  std::vector<std::string> list_series(const std::string &h5_path);
} // namespace kolsky::io
