#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace kolsky::io
{
  /// The numbers and strings of a JSON document such as a run's summary.json,
  /// flattened to dotted keys ("energy.kinetic_J"), numbers in document
  /// order. Booleans read as 1 and 0 and null as NaN; arrays are skipped.
  /// Reads what io::Summary writes: objects, numbers, strings, booleans and
  /// arrays. Throws std::runtime_error on text that is not such JSON.
  void flatten_json(const std::string &text, std::vector<std::pair<std::string, double>> &numbers,
                    std::map<std::string, std::string> &strings);
} // namespace kolsky::io
