#pragma once
// A small JSON reader for `blocksim rerun` (the run records this program writes).

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace cli {

struct Json {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<Json> array;
  std::vector<std::pair<std::string, Json>> object;
  /// Member by key, nullptr if absent (or not an object).
  const Json* get(const std::string& key) const;
};

/// Parse `text`; throws std::runtime_error with the offset of the problem.
Json parse_json(const std::string& text);

}  // namespace cli
