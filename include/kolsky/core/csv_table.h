#pragma once

#include <string>
#include <vector>

namespace kolsky::core
{
  /// A numeric table read from a CSV file: comma, semicolon, tab or blank
  /// separated; '#' starts a comment; one optional header line of names.
  struct CsvTable
  {
    std::vector<std::string> header;          // empty when the file has none
    std::vector<std::vector<double>> columns; // columns[c][row]
    std::vector<unsigned> line_of_row;        // file line of each row, for messages

    std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
    /// The column of that header name, or of that 1-based number given as
    /// text; InputError naming the file otherwise.
    std::size_t column_index(const std::string &name_or_number, const std::string &file) const;
  };

  /// Reads a table with at least `minimum_columns` columns in every row.
  /// InputError "FILE:LINE: ..." on a missing column or a non-number.
  CsvTable read_csv_table(const std::string &path, std::size_t minimum_columns);
} // namespace kolsky::core
