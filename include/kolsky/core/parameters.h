#pragma once

#include <kolsky/core/input_error.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace kolsky::core
{
  /// The text of a parameter file as given, and where each of its `set`
  /// lines stands, so that every error raised later can name the file and
  /// the line.
  class ParameterFile
  {
  public:
    /// Reads a file; InputError naming the path when it cannot be read.
    static ParameterFile read(const std::string &path);
    /// A file held in memory (tests, `--print-params`); `name` is what error
    /// messages call it.
    static ParameterFile from_text(const std::string &text, const std::string &name);

    const std::string &name() const { return name_; }
    const std::string &text() const { return text_; }
    /// The folder relative to which the file's input-file entries resolve.
    const std::filesystem::path &directory() const { return directory_; }

    /// The value of a top-level `set ENTRY = VALUE`, or "" when absent. Used
    /// to pick the scene before the full declaration exists.
    std::string top_level_value(const std::string &entry) const;

    struct Statement
    {
      std::vector<std::string> subsections;
      std::string entry;
      std::string value;
      unsigned line = 0;
    };
    /// Every `set` statement, in file order; the file's structure (balanced
    /// subsections, statement syntax) is checked while reading.
    const std::vector<Statement> &statements() const { return statements_; }

    /// A command-line override "Sub/Sub/Entry=VALUE", applied after the file's
    /// statements (and allowed to replace them). InputError when malformed.
    void add_override(const std::string &assignment);
    const std::vector<Statement> &overrides() const { return overrides_; }
    /// The overrides as given, one "--set ..." a line, for the record in run.h5.
    const std::string &overrides_text() const { return overrides_text_; }

  private:
    void scan();
    std::string name_;
    std::string text_;
    std::filesystem::path directory_;
    std::vector<Statement> statements_;
    std::vector<Statement> overrides_;
    std::string overrides_text_;
  };

  /// A deal.II ParameterHandler with the declarations recorded beside it, so
  /// that parsing can name the file, the line, the entry, the value and the
  /// expected pattern in one sentence, and reading can check values across
  /// entries with the same precision.
  ///
  /// The same enter/leave calls serve declaring and reading:
  ///   auto output = prm.subsection("Output");
  ///   prm.declare("Folder", "results", Patterns::FileName(), "where ...");
  ///   ... later ...
  ///   const std::string folder = prm.get("Folder");
  class ParameterSet
  {
  public:
    /// `context` names what the declarations belong to ("scene 'bar_wave'")
    /// in messages about unknown entries.
    explicit ParameterSet(std::string context);

    /// RAII scope of a subsection; leaves it when destroyed.
    class Scope
    {
    public:
      Scope(const ParameterSet &owner, const std::string &name);
      ~Scope();
      Scope(const Scope &) = delete;
      Scope &operator=(const Scope &) = delete;

    private:
      const ParameterSet &owner_;
    };
    [[nodiscard]] Scope subsection(const std::string &name) const { return Scope(*this, name); }
    void enter_subsection(const std::string &name) const;
    void leave_subsection() const;

    void declare(const std::string &entry, const std::string &default_value,
                 const dealii::Patterns::PatternBase &pattern, const std::string &documentation);

    /// The file about to be parsed, attached before the declarations so that
    /// a component can shape its declarations by a value in it (the mineral
    /// list declares one subsection a mineral).
    void attach(const ParameterFile &file) { preview_ = &file; }
    /// The raw value the attached file (or a --set override) gives the entry
    /// of the current subsection, or `fallback` when there is none.
    std::string preview(const std::string &entry, const std::string &fallback) const;
    /// Whether the current subsection path exists in the declarations.
    bool has_subsection(const std::string &name) const;

    /// Sets the declared entries from the file. InputError, one line, on: an
    /// unknown subsection or entry, a value that does not match its pattern, an
    /// entry set twice, unbalanced subsections.
    void parse(const ParameterFile &file);

    std::string get(const std::string &entry) const;
    double get_double(const std::string &entry) const;
    /// get_double, and InputError unless the value is > 0 (deal.II's Double
    /// pattern has only inclusive bounds).
    double get_positive(const std::string &entry) const;
    long get_integer(const std::string &entry) const;
    bool get_bool(const std::string &entry) const;
    /// A comma-separated list of doubles.
    std::vector<double> get_double_list(const std::string &entry) const;
    std::vector<std::string> get_list(const std::string &entry) const;
    /// An input file named by the entry, resolved against the parameter
    /// file's folder when relative; InputError unless it exists and can be
    /// read. Returns "" when the entry is empty and `optional`.
    std::string get_input_file(const std::string &entry, bool optional = false) const;
    /// Every file get_input_file resolved, so that clearing a reused results
    /// folder keeps the files the run reads from it.
    const std::vector<std::string> &input_files() const { return input_files_; }
    /// A file the run reads that no entry names itself (the snapshots a
    /// checkpoint's index lists beside it), kept as input_files() are.
    void keep_input_file(const std::string &path) const { input_files_.push_back(path); }

    /// "FILE:LINE: Sub/Entry = 'value'" (or "command line (--set Sub/Entry):
    /// ..."), to start a message about the entry raised after parsing, when
    /// the scene has the consequences of its value (a step, a count).
    std::string setting(const std::string &entry) const;
    /// Returns read(), which reads the file the entry names; an InputError
    /// it throws about that file ("table.csv:4: ...") gets "(the file of
    /// Sub/Entry, FILE:LINE)" added, so that it names the entry too.
    template <typename Read>
    auto read_referenced(const std::string &entry, Read &&read) const -> decltype(read())
    {
      try
        {
          return read();
        }
      catch (const InputError &e)
        {
          throw InputError(std::string(e.what()) + " (the file of " + qualified(entry) + ", " + location(entry) + ")");
        }
    }
    /// Throws InputError: "FILE:LINE: Sub/Entry = 'value': EXPECTED".
    [[noreturn]] void fail(const std::string &entry, const std::string &expected) const;
    void require(bool condition, const std::string &entry, const std::string &expected) const
    {
      if (!condition)
        fail(entry, expected);
    }
    /// "FILE:LINE" where the entry is set, or "FILE (default of Sub/Entry)"
    /// when the file leaves it at its default.
    std::string location(const std::string &entry) const;
    /// "Sub/Sub/Entry" for an entry of the current subsection.
    std::string qualified(const std::string &entry) const;

    /// Every parameter with its default and documentation, as a valid prm.
    void print_declarations(std::ostream &out) const;
    /// Every parameter with the value the run uses, as a valid prm.
    std::string resolved_text() const;

    dealii::ParameterHandler &handler() { return prm_; }
    const ParameterFile *file() const { return file_; }

  private:
    struct Declaration
    {
      std::string default_value;
      std::unique_ptr<dealii::Patterns::PatternBase> pattern;
    };
    std::string path_key(const std::vector<std::string> &subsections) const;

    std::string context_;
    mutable dealii::ParameterHandler prm_;
    mutable std::vector<std::string> path_;
    std::map<std::string, std::map<std::string, Declaration>> declared_; // path key -> entry -> decl
    std::map<std::string, unsigned> set_lines_; // "path/entry" -> line
    const ParameterFile *file_ = nullptr;
    const ParameterFile *preview_ = nullptr;
    mutable std::vector<std::string> input_files_;
  };
} // namespace kolsky::core
