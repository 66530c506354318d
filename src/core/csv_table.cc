#include <kolsky/core/csv_table.h>
#include <kolsky/core/input_error.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace kolsky::core
{
  namespace
  {
    bool is_blank(char c) { return c == ' ' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }
    bool is_separator(char c) { return c == ',' || c == ';' || c == '\t'; }

    std::string trim(const std::string &s)
    {
      std::size_t b = 0, e = s.size();
      while (b < e && is_blank(s[b]))
        ++b;
      while (e > b && is_blank(s[e - 1]))
        --e;
      return s.substr(b, e - b);
    }

    /// One field of a line, and whether it was quoted.
    struct Field
    {
      std::string text;
      bool quoted = false;
    };

    bool to_number(const std::string &text, double &value)
    {
      if (text.empty())
        return false;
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

    std::string plural(std::size_t n, const char *word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

    /// Splits a line (comment already cut) by the separators of the rules;
    /// `on_blanks` tells whether blanks separated it. Throws with `where` on
    /// an unclosed quote.
    std::vector<Field> split(const std::string &line, const std::string &where, bool &on_blanks)
    {
      bool quote_outside = false; // separators inside quotes do not decide the rule
      for (std::size_t i = 0, q = 0; i < line.size(); ++i)
        {
          if (line[i] == '"')
            ++q;
          else if (q % 2 == 0 && is_separator(line[i]))
            quote_outside = true;
        }
      on_blanks = !quote_outside;
      std::vector<Field> fields;
      Field field;
      bool in_quotes = false, had_text = false;
      auto finish = [&] {
        if (!field.quoted)
          field.text = trim(field.text);
        fields.push_back(field);
        field    = Field{};
        had_text = false;
      };
      for (std::size_t i = 0; i < line.size(); ++i)
        {
          const char c = line[i];
          if (in_quotes)
            {
              if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
                field.text += '"', ++i;
              else if (c == '"')
                in_quotes = false;
              else
                field.text += c;
              continue;
            }
          const bool splits = on_blanks ? (is_blank(c) || c == '\t') : is_separator(c);
          if (splits)
            {
              if (on_blanks && !had_text)
                continue; // runs of blanks are one separator
              finish();
              continue;
            }
          if (c == '"' && trim(field.text).empty() && !field.quoted)
            {
              in_quotes = field.quoted = had_text = true;
              field.text.clear();
              continue;
            }
          if (field.quoted && !is_blank(c))
            throw InputError(where + ": column " + std::to_string(fields.size() + 1) +
                             ": text after the closing quote: expected a separator");
          if (!field.quoted)
            field.text += c;
          had_text = had_text || !is_blank(c);
        }
      if (in_quotes)
        throw InputError(where + ": column " + std::to_string(fields.size() + 1) +
                         ": the quote is not closed on this line");
      if (!on_blanks || had_text)
        finish();
      return fields;
    }
  } // namespace

  CsvFile CsvFile::read(const std::string &path, const CsvLayout &layout)
  {
    std::ifstream in(path);
    if (!in)
      throw InputError(path + ": cannot open the table: check the path and its permissions");
    std::stringstream text;
    text << in.rdbuf();
    if (in.bad())
      throw InputError(path + ": cannot read the table (a folder, or a read error)");
    return parse(text.str(), path, layout);
  }

  CsvFile CsvFile::parse(const std::string &text, const std::string &source, const CsvLayout &layout)
  {
    CsvFile file;
    file.source_ = source;
    std::stringstream in(text);
    std::string raw;
    unsigned number = 0;
    while (std::getline(in, raw))
      file.add_line(raw, ++number, layout);
    return file;
  }

  void CsvFile::add_line(const std::string &raw, unsigned number, const CsvLayout &layout)
  {
    const std::string where = source_ + ":" + std::to_string(number);
    // A '#' inside quotes is text, not a comment.
    std::size_t cut = raw.size();
    for (std::size_t i = 0, q = 0; i < raw.size(); ++i)
      if (raw[i] == '"')
        ++q;
      else if (raw[i] == '#' && q % 2 == 0)
        {
          cut = i;
          break;
        }
    const std::string content = raw.substr(0, cut);
    if (content.find_first_not_of(" \t\r\n\v\f") == std::string::npos)
      return;
    bool on_blanks      = false;
    const auto fields   = split(content, where, on_blanks);
    const bool first    = header_line_ == 0 && line_.empty();
    double value        = 0;
    const bool is_header = first && !(fields.front().quoted == false && to_number(fields.front().text, value));
    if (is_header)
      {
        header_line_            = number;
        header_split_on_blanks_ = on_blanks;
        for (std::size_t c = 0; c < fields.size(); ++c)
          {
            const Field &f = fields[c];
            if (layout.header_is_caption)
              continue;
            if (f.text.empty())
              throw InputError(where + ": column " + std::to_string(c + 1) +
                               " of the header has no name: expected one name per column");
            if (!f.quoted && f.text.find_first_of(" \t") != std::string::npos)
              throw InputError(where + ": column " + std::to_string(c + 1) + " is named '" + f.text +
                               "': a name is one token: quote it (\"" + f.text + "\") or join its words with '_'");
          }
        if (layout.header_is_caption)
          return;
        for (const Field &f : fields)
          header_.push_back(f.text);
        columns_ = fields.size();
        check_count(columns_, number, layout);
        return;
      }
    for (std::size_t c = 0; c < fields.size(); ++c)
      if (fields[c].text.empty())
        throw InputError(where + ": column " + std::to_string(c + 1) + column_name(c) + " is empty: expected a value");
    if (columns_ == 0)
      columns_ = fields.size();
    check_count(fields.size(), number, layout);
    for (const Field &f : fields)
      fields_.push_back(f.text);
    line_.push_back(number);
  }

  void CsvFile::check_count(std::size_t count, unsigned number, const CsvLayout &layout) const
  {
    const std::string where   = source_ + ":" + std::to_string(number);
    const std::string meaning = layout.columns_meaning.empty() ? "" : "; " + layout.columns_meaning;
    if (count == columns_)
      {
        // The header or the first row sets the columns; the caller needs so many.
        if (count < layout.minimum_columns)
          throw InputError(where + ": " + plural(count, "column") + ": expected at least " +
                           std::to_string(layout.minimum_columns) + meaning);
        if (layout.maximum_columns > 0 && count > layout.maximum_columns)
          throw InputError(where + ": " + plural(count, "field") + ": expected " +
                           std::to_string(layout.maximum_columns) + meaning +
                           " (a field beyond them would be ignored: remove it)");
        return;
      }
    const bool named = !header_.empty();
    std::string names;
    for (const auto &h : header_)
      names += (names.empty() ? "" : ", ") + h;
    if (named && line_.empty() && count < columns_)
      // No row has as many fields as the header names: the header is wrong
      // as likely as the rows.
      throw InputError(where + ": " + plural(count, "field") + ", but the header (line " +
                       std::to_string(header_line_) + ") names " + std::to_string(columns_) + " columns (" + names +
                       "): expected a field for each name" +
                       (header_split_on_blanks_ ? " (blanks separate the header's names: a name is one token: quote it "
                                                  "or join its words with '_')"
                                                : "") +
                       meaning);
    throw InputError(where + ": " + plural(count, "field") + ": expected " + std::to_string(columns_) +
                     (named ? " (" + names + ")" : " like the first row") + meaning);
  }

  std::string CsvFile::column_name(std::size_t column) const
  {
    return column < header_.size() ? " (" + header_[column] + ")" : "";
  }

  std::string CsvFile::where(std::size_t row) const { return source_ + ":" + std::to_string(line_[row]); }

  std::string CsvFile::where(std::size_t row, std::size_t column) const
  {
    return where(row) + ": column " + std::to_string(column + 1) + column_name(column);
  }

  double CsvFile::number(std::size_t row, std::size_t column) const
  {
    double value = 0;
    if (!to_number(text(row, column), value))
      throw InputError(where(row, column) + ": '" + text(row, column) + "' is not a number");
    return value;
  }

  std::size_t CsvFile::column_index(const std::string &name_or_number) const
  {
    for (std::size_t c = 0; c < header_.size(); ++c)
      if (header_[c] == name_or_number)
        return c;
    double number = 0;
    if (to_number(name_or_number, number) && number >= 1 && number <= double(columns_) && number == std::floor(number))
      return std::size_t(number) - 1;
    std::string names;
    for (std::size_t c = 0; c < header_.size(); ++c)
      names += (names.empty() ? "" : ", ") + header_[c];
    throw InputError(source_ + ": no column '" + name_or_number + "': expected a column number from 1 to " +
                     std::to_string(columns_) + (names.empty() ? "" : " or one of: " + names));
  }

  std::size_t CsvTable::column_index(const std::string &name_or_number, const std::string &file) const
  {
    for (std::size_t c = 0; c < header.size() && c < columns.size(); ++c)
      if (header[c] == name_or_number)
        return c;
    double number = 0;
    if (to_number(name_or_number, number) && number >= 1 && number <= double(columns.size()) &&
        number == std::floor(number))
      return std::size_t(number) - 1;
    std::string names;
    for (std::size_t c = 0; c < header.size() && c < columns.size(); ++c)
      names += (names.empty() ? "" : ", ") + header[c];
    throw InputError(file + ": no column '" + name_or_number + "': expected a column number from 1 to " +
                     std::to_string(columns.size()) + (names.empty() ? "" : " or one of: " + names));
  }

  double CsvTable::uniform_interval(std::size_t column, const std::string &file, double tolerance) const
  {
    const auto &t = columns.at(column);
    const std::string name = column < header.size() ? " (" + header[column] + ")" : "";
    std::vector<double> steps;
    for (std::size_t i = 1; i < t.size(); ++i)
      {
        if (!(t[i] > t[i - 1]))
          throw InputError(file + ":" + std::to_string(line_of_row[i]) + ": column " + std::to_string(column + 1) +
                           name + ": time does not increase: expected times in increasing order");
        steps.push_back(t[i] - t[i - 1]);
      }
    if (steps.empty())
      return 0.0;
    std::vector<double> sorted = steps;
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
    const double dt = sorted[sorted.size() / 2];
    for (std::size_t i = 0; i < steps.size(); ++i)
      if (std::abs(steps[i] - dt) > tolerance * dt)
        {
          std::ostringstream m;
          m.precision(6);
          m << file << ":" << line_of_row[i + 1] << ": column " << column + 1 << name << ": the time step changes from "
            << dt << " to " << steps[i] << " (line " << line_of_row[i] << " to " << line_of_row[i + 1]
            << "): expected a uniform time column (within " << tolerance * 100
            << " % of the step); a dropped row or a gap is not resampled: resample the record or cut it there";
          throw InputError(m.str());
        }
    return dt;
  }

  CsvTable read_csv_table(const std::string &path, std::size_t minimum_columns)
  {
    CsvLayout layout;
    layout.minimum_columns = minimum_columns;
    const CsvFile file     = CsvFile::read(path, layout);
    if (file.rows() == 0)
      throw InputError(path + ": the table has no rows of numbers");
    CsvTable table;
    table.header = file.header();
    table.columns.assign(file.columns(), std::vector<double>(file.rows()));
    for (std::size_t r = 0; r < file.rows(); ++r)
      for (std::size_t c = 0; c < file.columns(); ++c)
        table.columns[c][r] = file.number(r, c);
    for (std::size_t r = 0; r < file.rows(); ++r)
      table.line_of_row.push_back(file.line(r));
    return table;
  }
} // namespace kolsky::core
