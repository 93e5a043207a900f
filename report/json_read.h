#pragma once
// A small JSON reader: the run records and sweep records this program writes (`blocksim rerun`,
// `blocksim sweep`), the report's model and facts files (report/model.h, report/facts.h).

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace report {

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

/// Deepest nesting of arrays and objects parse_json accepts (the records this program writes
/// nest a few levels).
inline constexpr int kMaxJsonDepth = 256;
/// Most values (numbers, strings, arrays, ... each counts) in one document parse_json accepts:
/// a record this program writes holds one value per ~30 bytes, so 2 million is a record near
/// the 64 MiB limit of engine::kMaxRecordFileBytes; a tree of them takes ~200 MB.
inline constexpr std::size_t kMaxJsonValues = 2000000;

/// A syntax error (or a limit exceeded) at byte `offset` of the text.
class JsonError : public std::runtime_error {
 public:
  JsonError(const std::string& what, std::size_t at) : std::runtime_error(what), offset(at) {}
  std::size_t offset;
};

/// Parse `text`; throws JsonError ("JSON: expected ':' at offset 40"), also for nesting deeper
/// than kMaxJsonDepth or more than kMaxJsonValues values.
Json parse_json(const std::string& text);

/// Read `path` (a regular file of at most engine::kMaxRecordFileBytes; `what` names it in
/// messages: "run record") and parse it. Throws engine::FileReadError, or std::runtime_error
/// "PATH:LINE:COLUMN: JSON: expected ':'" for a syntax error.
Json parse_json_file(const std::string& path, const std::string& what);

}  // namespace report
