#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace kolsky::io
{
  /// `s` as a JSON string literal, quotes and escapes included.
  std::string json_string(const std::string &s);

  /// The human-readable summary of a run's scalar results, written as JSON.
  /// Keys are dotted paths ("gauge.A.rel_l2_error") that become nested
  /// objects; insertion order is kept so that the file reads in the order the
  /// scene reports. Keys carry their unit as a suffix (`_Pa`, `_s`, `_J`).
  class Summary
  {
  public:
    using Value = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;

    void set(const std::string &key, double value) { put(key, value); }
    void set(const std::string &key, int value) { put(key, std::int64_t(value)); }
    void set(const std::string &key, std::int64_t value) { put(key, value); }
    void set(const std::string &key, std::size_t value) { put(key, std::int64_t(value)); }
    void set(const std::string &key, bool value) { put(key, value); }
    void set(const std::string &key, const char *value) { put(key, std::string(value)); }
    void set(const std::string &key, const std::string &value) { put(key, value); }
    void set(const std::string &key, const std::vector<double> &value) { put(key, value); }

    bool has(const std::string &key) const;
    /// The number stored at key; throws std::out_of_range naming the key.
    double number(const std::string &key) const;

    std::string to_json() const;
    /// Writes to a temporary file beside path, then renames it into place, so
    /// that a reader never sees half a summary.
    void write(const std::string &path) const;

  private:
    void put(const std::string &key, Value value);
    std::vector<std::pair<std::string, Value>> entries_;
  };
} // namespace kolsky::io
