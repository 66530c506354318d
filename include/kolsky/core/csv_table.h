#pragma once

#include <string>
#include <vector>

namespace kolsky::core
{
  /// The rules of every table Kolsky reads (pulse tables, three-wave records,
  /// mineral tables):
  /// - '#' starts a comment; blank lines are skipped.
  /// - Fields are separated by commas, semicolons or tabs, or, on a line with
  ///   none of these, by blanks. Blanks around a field are dropped; a field in
  ///   double quotes may hold separators and blanks ("" stands for a quote).
  /// - The first line is a header when its first field is not a number: one
  ///   name per column, each name one token (quote a name with blanks, or
  ///   join its words with '_').
  /// - Every row has as many fields as the header has names (as the first
  ///   row, without a header), and no field is empty.
  /// Each breach is a core::InputError of one line, "FILE:LINE: ...", naming
  /// the column and what was expected.
  struct CsvLayout
  {
    /// Fewest columns the caller needs.
    std::size_t minimum_columns = 1;
    /// Most columns the caller reads (0: any number): a table with more is
    /// refused, not read with the rest ignored.
    std::size_t maximum_columns = 0;
    /// The header is a caption for the reader (such as "time [s], stress
    /// [Pa]"), not names to find columns by: its text is not checked.
    bool header_is_caption = false;
    /// What the caller's columns are, added to messages about the count of
    /// fields (e.g. "a pulse table has two columns 'time [s], stress [Pa]'").
    std::string columns_meaning;
  };

  /// A table of text fields read by the rules above.
  class CsvFile
  {
  public:
    /// InputError naming the file when it cannot be opened.
    static CsvFile read(const std::string &path, const CsvLayout &layout = {});
    /// The same rules on text; `source` names it in messages.
    static CsvFile parse(const std::string &text, const std::string &source, const CsvLayout &layout = {});

    const std::string &source() const { return source_; }
    const std::vector<std::string> &header() const { return header_; }
    /// The header's names (empty without a header, or when it is a caption)
    /// and its file line (0 when there is none).
    unsigned header_line() const { return header_line_; }
    std::size_t rows() const { return line_.size(); }
    std::size_t columns() const { return columns_; }
    const std::string &text(std::size_t row, std::size_t column) const { return fields_[row * columns_ + column]; }
    unsigned line(std::size_t row) const { return line_[row]; }

    /// The field as a finite number; InputError "FILE:LINE: column C (name):
    /// 'x' is not a number" otherwise.
    double number(std::size_t row, std::size_t column) const;
    /// "FILE:LINE: column C (name)", to start a caller's own message about a field.
    std::string where(std::size_t row, std::size_t column) const;
    /// "FILE:LINE", to start a caller's own message about a row.
    std::string where(std::size_t row) const;
    /// The column of that header name, or of that 1-based number given as
    /// text; InputError naming the file otherwise.
    std::size_t column_index(const std::string &name_or_number) const;

  private:
    void add_line(const std::string &raw, unsigned number, const CsvLayout &layout);
    void check_count(std::size_t count, unsigned number, const CsvLayout &layout) const;
    std::string column_name(std::size_t column) const;

    std::string source_;
    std::vector<std::string> header_;
    bool header_split_on_blanks_ = false;
    unsigned header_line_        = 0;
    std::size_t columns_         = 0;
    std::vector<std::string> fields_; // row-major
    std::vector<unsigned> line_;      // file line of each row
  };

  /// A numeric table: a CsvFile whose every field is a number.
  struct CsvTable
  {
    std::vector<std::string> header;          // empty when the file has none
    std::vector<std::vector<double>> columns; // columns[c][row]
    std::vector<unsigned> line_of_row;        // file line of each row, for messages

    std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
    /// The column of that header name, or of that 1-based number given as
    /// text; InputError naming the file otherwise.
    std::size_t column_index(const std::string &name_or_number, const std::string &file) const;
    /// The sample interval of a time column that must be uniform, as a
    /// recorder's clock makes it: the median step, with every step within
    /// `tolerance` of it (a fraction; printed round-off of the times stays
    /// inside it, a dropped row or a gap doubles a step). InputError
    /// "FILE:LINE: ..." at the first row whose time does not increase or whose
    /// step departs, never a record stretched onto a uniform axis.
    double uniform_interval(std::size_t column, const std::string &file, double tolerance = 0.05) const;
  };

  /// Reads a numeric table of at least `minimum_columns` columns and one row.
  CsvTable read_csv_table(const std::string &path, std::size_t minimum_columns);
} // namespace kolsky::core
