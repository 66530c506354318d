#include <kolsky/core/input_error.h>
#include <kolsky/core/parameters.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace kolsky::core
{
  namespace
  {
    std::string trim(const std::string &s)
    {
      const auto first = s.find_first_not_of(" \t\r");
      if (first == std::string::npos)
        return {};
      const auto last = s.find_last_not_of(" \t\r");
      return s.substr(first, last - first + 1);
    }

    std::string join(const std::vector<std::string> &parts, const std::string &sep)
    {
      std::string out;
      for (std::size_t i = 0; i < parts.size(); ++i)
        out += (i ? sep : "") + parts[i];
      return out;
    }

    std::size_t edit_distance(const std::string &a, const std::string &b)
    {
      std::vector<std::size_t> row(b.size() + 1);
      for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
      for (std::size_t i = 1; i <= a.size(); ++i)
        {
          std::size_t diagonal = row[0];
          row[0] = i;
          for (std::size_t j = 1; j <= b.size(); ++j)
            {
              const std::size_t up = row[j];
              const bool same = std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
              row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
              diagonal = up;
            }
        }
      return row[b.size()];
    }

    /// "; did you mean 'X'?" when a known name is close to the unknown one.
    template <typename Names>
    std::string suggestion(const std::string &unknown, const Names &known)
    {
      std::string best;
      std::size_t best_distance = std::max<std::size_t>(3, unknown.size() / 3) + 1;
      for (const std::string &k : known)
        if (const auto d = edit_distance(unknown, k); d < best_distance)
          best = k, best_distance = d;
      return best.empty() ? "" : "; did you mean '" + best + "'?";
    }

    /// deal.II's pattern description, as the end of a sentence: "a floating
    /// point number v such that 0 <= v" rather than "A floating point number v
    /// such that 0 <= v <= MAX_DOUBLE".
    std::string describe(const dealii::Patterns::PatternBase &pattern)
    {
      std::string s = pattern.description(dealii::Patterns::PatternBase::OutputStyle::Text);
      std::replace(s.begin(), s.end(), '\n', ' ');
      for (const std::string unbounded : {" <= MAX_DOUBLE", " <= MAX_INT", "-MAX_DOUBLE <= ", "-MAX_INT <= "})
        for (auto at = s.find(unbounded); at != std::string::npos; at = s.find(unbounded))
          s.erase(at, unbounded.size());
      if (!s.empty())
        s[0] = char(std::tolower(s[0]));
      return s;
    }
  } // namespace

  // --------------------------------------------------------------------------

  ParameterFile ParameterFile::read(const std::string &path)
  {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
      throw InputError(path + ": this is a folder, not a parameter file: give the .prm file to run");
    std::ifstream in(path);
    if (!in)
      throw InputError(path + ": cannot read the parameter file: check the path and its permissions");
    std::stringstream text;
    text << in.rdbuf();
    ParameterFile file = from_text(text.str(), path);
    file.directory_ = std::filesystem::absolute(path).parent_path();
    return file;
  }

  ParameterFile ParameterFile::from_text(const std::string &text, const std::string &name)
  {
    ParameterFile file;
    file.name_ = name;
    file.text_ = text;
    // A UTF-8 byte order mark, which some editors put first, is no part of
    // the first statement.
    const std::string byte_order_mark = "\xEF\xBB\xBF";
    if (file.text_.compare(0, byte_order_mark.size(), byte_order_mark) == 0)
      file.text_.erase(0, byte_order_mark.size());
    file.directory_ = std::filesystem::current_path();
    file.scan();
    return file;
  }

  void ParameterFile::scan()
  {
    std::vector<std::string> path;
    std::vector<unsigned> opened_at;
    std::istringstream in(text_);
    std::string raw;
    unsigned number = 0;
    while (std::getline(in, raw))
      {
        ++number;
        const unsigned line_number = number;
        // A NUL byte would end every message that quotes the line.
        if (raw.find('\0') != std::string::npos)
          throw InputError(name_ + ":" + std::to_string(line_number) +
                           ": the line holds a NUL byte: expected a text file (save it as plain text)");
        // A trailing backslash continues the statement on the next line.
        std::string line = raw.substr(0, raw.find('#'));
        while (!trim(line).empty() && trim(line).back() == '\\' && std::getline(in, raw))
          {
            ++number;
            line = trim(line);
            line.pop_back();
            line += " " + trim(raw.substr(0, raw.find('#')));
          }
        line = trim(line);
        if (line.empty())
          continue;
        const std::string where = name_ + ":" + std::to_string(line_number) + ": ";
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword == "subsection")
          {
            const std::string name = trim(line.substr(keyword.size()));
            if (name.empty())
              throw InputError(where + "'subsection' needs a name: write 'subsection NAME'");
            path.push_back(name);
            opened_at.push_back(line_number);
          }
        else if (keyword == "end")
          {
            if (trim(line.substr(3)) != "")
              throw InputError(where + "'" + line + "': expected 'end' alone on its line");
            if (path.empty())
              throw InputError(where + "'end' without an open subsection: remove it or add the 'subsection' it closes");
            path.pop_back();
            opened_at.pop_back();
          }
        else if (keyword == "set")
          {
            const auto equals = line.find('=');
            if (equals == std::string::npos)
              throw InputError(where + "'" + line + "': expected 'set ENTRY = VALUE'");
            Statement s;
            s.subsections = path;
            s.entry = trim(line.substr(3, equals - 3));
            s.value = trim(line.substr(equals + 1));
            s.line = line_number;
            if (s.entry.empty())
              throw InputError(where + "'" + line + "': the entry name is missing: expected 'set ENTRY = VALUE'");
            statements_.push_back(std::move(s));
          }
        else if (keyword == "include")
          throw InputError(where + "'include' is not supported: put the entries in this file");
        else
          throw InputError(where + "cannot read '" + line +
                           "': expected 'set ENTRY = VALUE', 'subsection NAME' or 'end'");
      }
    if (!path.empty())
      throw InputError(name_ + ":" + std::to_string(opened_at.back()) + ": subsection '" + path.back() +
                       "' is never closed: add 'end' after its entries");
  }

  std::string ParameterFile::top_level_value(const std::string &entry) const
  {
    for (const Statement &s : statements_)
      if (s.subsections.empty() && s.entry == entry)
        return s.value;
    return {};
  }

  void ParameterFile::add_override(const std::string &assignment)
  {
    const auto equals = assignment.find('=');
    if (equals == std::string::npos)
      throw InputError("command line: --set '" + assignment + "': expected --set Subsection/Entry=VALUE");
    Statement s;
    std::stringstream parts(trim(assignment.substr(0, equals)));
    for (std::string part; std::getline(parts, part, '/');)
      s.subsections.push_back(trim(part));
    s.entry = s.subsections.empty() ? "" : s.subsections.back();
    if (!s.subsections.empty())
      s.subsections.pop_back();
    s.value = trim(assignment.substr(equals + 1));
    s.line = 0;
    if (s.entry.empty())
      throw InputError("command line: --set '" + assignment + "': the entry name is missing");
    overrides_.push_back(s);
    overrides_text_ += "--set " + trim(assignment.substr(0, equals)) + "=" + s.value + "\n";
  }

  // --------------------------------------------------------------------------

  ParameterSet::Scope::Scope(const ParameterSet &owner, const std::string &name) : owner_(owner)
  {
    owner_.enter_subsection(name);
  }

  ParameterSet::Scope::~Scope()
  {
    owner_.leave_subsection();
  }

  ParameterSet::ParameterSet(std::string context) : context_(std::move(context))
  {
    declared_[""];
  }

  std::string ParameterSet::path_key(const std::vector<std::string> &subsections) const
  {
    return join(subsections, "/");
  }

  void ParameterSet::enter_subsection(const std::string &name) const
  {
    path_.push_back(name);
    prm_.enter_subsection(name);
  }

  void ParameterSet::leave_subsection() const
  {
    path_.pop_back();
    prm_.leave_subsection();
  }

  bool ParameterSet::has_subsection(const std::string &name) const
  {
    auto p = path_;
    p.push_back(name);
    return declared_.count(path_key(p)) > 0;
  }

  void ParameterSet::declare(const std::string &entry, const std::string &default_value,
                             const dealii::Patterns::PatternBase &pattern, const std::string &documentation)
  {
    auto &entries = declared_[path_key(path_)];
    if (entries.count(entry))
      throw std::logic_error("parameter '" + qualified(entry) + "' declared twice in " + context_);
    if (!pattern.match(default_value))
      throw std::logic_error("the default '" + default_value + "' of parameter '" + qualified(entry) +
                             "' does not match its own pattern");
    entries[entry] = Declaration{default_value, pattern.clone()};
    prm_.declare_entry(entry, default_value, pattern, documentation);
  }

  std::string ParameterSet::preview(const std::string &entry, const std::string &fallback) const
  {
    if (!preview_)
      return fallback;
    std::string value = fallback;
    for (const auto *list : {&preview_->statements(), &preview_->overrides()})
      for (const auto &s : *list)
        if (s.subsections == path_ && s.entry == entry)
          value = s.value;
    return value;
  }

  void ParameterSet::parse(const ParameterFile &file)
  {
    file_ = &file;
    auto apply = [&](const ParameterFile::Statement &s, bool from_command_line) {
      const std::string where = from_command_line ? "command line: --set " + join(s.subsections, "/") +
                                                      (s.subsections.empty() ? "" : "/") + s.entry + ": "
                                                  : file.name() + ":" + std::to_string(s.line) + ": ";
      const std::string key = path_key(s.subsections);
      const auto section = declared_.find(key);
      if (section == declared_.end())
        {
          std::vector<std::string> known;
          for (const auto &d : declared_)
            if (!d.first.empty())
              known.push_back(d.first);
          throw InputError(where + "there is no subsection '" + key + "' in " + context_ +
                           suggestion(key, known) + " (`kolsky --print-params` lists them)");
        }
      const auto declaration = section->second.find(s.entry);
      if (declaration == section->second.end())
        {
          std::vector<std::string> known;
          for (const auto &d : section->second)
            known.push_back(d.first);
          throw InputError(where + "'" + s.entry + "' is not an entry of " +
                           (key.empty() ? std::string("the top level") : "subsection '" + key + "'") + " in " +
                           context_ + suggestion(s.entry, known));
        }
      const std::string full = (key.empty() ? "" : key + "/") + s.entry;
      if (!declaration->second.pattern->match(s.value))
        throw InputError(where + full + " = '" + s.value + "': expected " + describe(*declaration->second.pattern));
      if (!from_command_line)
        {
          const auto [it, fresh] = set_lines_.emplace(full, s.line);
          if (!fresh)
            throw InputError(where + full + " is set a second time (first at line " + std::to_string(it->second) +
                             "): keep one of them");
        }
      else
        set_lines_[full] = 0;
      for (const auto &sub : s.subsections)
        prm_.enter_subsection(sub);
      prm_.set(s.entry, s.value);
      for (std::size_t i = 0; i < s.subsections.size(); ++i)
        prm_.leave_subsection();
    };
    for (const auto &s : file.statements())
      apply(s, false);
    for (const auto &s : file.overrides())
      apply(s, true);
  }

  std::string ParameterSet::qualified(const std::string &entry) const
  {
    return path_.empty() ? entry : path_key(path_) + "/" + entry;
  }

  std::string ParameterSet::location(const std::string &entry) const
  {
    const std::string name = file_ ? file_->name() : std::string("parameters");
    const auto it = set_lines_.find(qualified(entry));
    if (it == set_lines_.end())
      return name + " (" + qualified(entry) + " left at its default)";
    if (it->second == 0)
      return "command line (--set " + qualified(entry) + ")";
    return name + ":" + std::to_string(it->second);
  }

  std::string ParameterSet::setting(const std::string &entry) const
  {
    return location(entry) + ": " + qualified(entry) + " = '" + prm_.get(entry) + "'";
  }

  void ParameterSet::fail(const std::string &entry, const std::string &expected) const
  {
    throw InputError(setting(entry) + ": " + expected);
  }

  std::string ParameterSet::get(const std::string &entry) const
  {
    return prm_.get(entry);
  }

  double ParameterSet::get_double(const std::string &entry) const
  {
    double v = 0;
    try
      {
        v = prm_.get_double(entry);
      }
    catch (const dealii::ExceptionBase &)
      {
        // The pattern takes 1e-400, which no double holds.
        fail(entry, "expected a number a double holds (magnitude between 2.2e-308 and 1.8e308, or 0)");
      }
    require(std::isfinite(v), entry, "expected a finite number");
    return v;
  }

  double ParameterSet::get_positive(const std::string &entry) const
  {
    const double v = get_double(entry);
    require(v > 0, entry, "expected a positive number");
    return v;
  }

  long ParameterSet::get_integer(const std::string &entry) const
  {
    return prm_.get_integer(entry);
  }

  bool ParameterSet::get_bool(const std::string &entry) const
  {
    return prm_.get_bool(entry);
  }

  std::vector<std::string> ParameterSet::get_list(const std::string &entry) const
  {
    std::vector<std::string> items;
    std::stringstream ss(prm_.get(entry));
    for (std::string item; std::getline(ss, item, ',');)
      if (const auto t = trim(item); !t.empty())
        items.push_back(t);
    return items;
  }

  std::vector<double> ParameterSet::get_double_list(const std::string &entry) const
  {
    std::vector<double> values;
    for (const auto &item : get_list(entry))
      {
        std::size_t used = 0;
        double v = 0;
        try
          {
            v = std::stod(item, &used);
          }
        catch (const std::exception &)
          {
            used = 0;
          }
        if (used != item.size())
          fail(entry, "expected a comma-separated list of numbers, and '" + item + "' is not a number");
        // std::stod reads "inf" and "nan", which no entry means.
        if (!std::isfinite(v))
          fail(entry, "expected a comma-separated list of finite numbers, and '" + item + "' is not finite");
        values.push_back(v);
      }
    return values;
  }

  std::string ParameterSet::get_input_file(const std::string &entry, bool optional) const
  {
    const std::string value = trim(prm_.get(entry));
    if (value.empty())
      {
        if (optional)
          return {};
        fail(entry, "expected the name of an input file");
      }
    std::filesystem::path path(value);
    if (path.is_relative() && file_)
      path = file_->directory() / path;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      fail(entry, "no such file (looked for '" + path.string() + "'; relative paths start at the parameter file's folder)");
    std::ifstream probe(path);
    if (!probe)
      fail(entry, "the file '" + path.string() + "' exists but cannot be read: check its permissions");
    input_files_.push_back(path.string());
    return path.string();
  }

  void ParameterSet::print_declarations(std::ostream &out) const
  {
    prm_.print_parameters(out, dealii::ParameterHandler::OutputStyle(dealii::ParameterHandler::PRM |
                                                                     dealii::ParameterHandler::KeepDeclarationOrder));
  }

  std::string ParameterSet::resolved_text() const
  {
    std::ostringstream out;
    prm_.print_parameters(out, dealii::ParameterHandler::OutputStyle(dealii::ParameterHandler::PRM |
                                                                     dealii::ParameterHandler::Short |
                                                                     dealii::ParameterHandler::KeepDeclarationOrder));
    return out.str();
  }
} // namespace kolsky::core
