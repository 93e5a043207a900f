#pragma once
// A small JSON reader for `blocksim rerun` (the run records this program writes).

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace cli {

struct Json {
  struct Member;  // (key, value); a std::pair here would need Json complete (clang rejects it)
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<Json> array;
  std::vector<Member> object;
  /// Member by key, nullptr if absent (or not an object).
  const Json* get(const std::string& key) const;
};

struct Json::Member {
  std::string first;
  Json second;
};

/// Parse `text`; throws std::runtime_error with the offset of the problem.
Json parse_json(const std::string& text);

}  // namespace cli
