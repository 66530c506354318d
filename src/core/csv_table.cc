#include <kolsky/core/csv_table.h>
#include <kolsky/core/input_error.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace kolsky::core
{
  namespace
  {
    /// Fields separated by any run of commas, semicolons, tabs or blanks.
    std::vector<std::string> split_fields(const std::string &line)
    {
      std::vector<std::string> fields;
      std::string field;
      for (const char c : line + ",")
        if (c == ',' || c == ';' || c == '\t' || c == ' ' || c == '\r')
          {
            if (!field.empty())
              fields.push_back(field);
            field.clear();
          }
        else
          field += c;
      return fields;
    }

    bool to_number(const std::string &text, double &value)
    {
      std::size_t used = 0;
      try
        {
          value = std::stod(text, &used);
        }
      catch (const std::exception &)
        {
          return false;
        }
      return used == text.size() && std::isfinite(value);
    }
  } // namespace

  std::size_t CsvTable::column_index(const std::string &name_or_number, const std::string &file) const
  {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name_or_number)
        return c;
    double number = 0;
    if (to_number(name_or_number, number) && number >= 1 && number <= double(columns.size()) &&
        number == std::floor(number))
      return std::size_t(number) - 1;
    std::string names;
    for (const auto &h : header)
      names += (names.empty() ? "" : ", ") + h;
    throw InputError(file + ": no column '" + name_or_number + "': expected a column number from 1 to " +
                     std::to_string(columns.size()) + (names.empty() ? "" : " or one of: " + names));
  }

  CsvTable read_csv_table(const std::string &path, std::size_t minimum_columns)
  {
    std::ifstream in(path);
    if (!in)
      throw InputError(path + ": cannot read the table: check the path and its permissions");
    CsvTable table;
    std::string raw;
    unsigned number = 0;
    while (std::getline(in, raw))
      {
        ++number;
        const auto fields = split_fields(raw.substr(0, raw.find('#')));
        if (fields.empty())
          continue;
        std::vector<double> values(fields.size());
        bool numeric = true;
        for (std::size_t i = 0; i < fields.size() && numeric; ++i)
          numeric = to_number(fields[i], values[i]);
        if (!numeric)
          {
            if (table.rows() == 0 && table.header.empty())
              {
                table.header = fields;
                continue;
              }
            for (std::size_t i = 0; i < fields.size(); ++i)
              if (double v; !to_number(fields[i], v))
                throw InputError(path + ":" + std::to_string(number) + ": column " + std::to_string(i + 1) + " is '" +
                                 fields[i] + "': expected a number");
          }
        if (fields.size() < minimum_columns || (!table.columns.empty() && fields.size() < table.columns.size()))
          throw InputError(path + ":" + std::to_string(number) + ": " + std::to_string(fields.size()) +
                           " columns: expected at least " +
                           std::to_string(std::max(minimum_columns, table.columns.size())));
        if (table.columns.empty())
          table.columns.resize(fields.size());
        for (std::size_t c = 0; c < table.columns.size(); ++c)
          table.columns[c].push_back(values[c]);
        table.line_of_row.push_back(number);
      }
    if (table.rows() == 0)
      throw InputError(path + ": the table has no rows of numbers");
    return table;
  }
} // namespace kolsky::core
