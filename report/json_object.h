#pragma once
// One JSON object of a file the report reads (its model, a facts file), member by member.

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "report/json_read.h"

namespace report {

// Reads the members of one JSON object, each at most once, and rejects any member nobody read
// (a misspelt key is an error, as in the XML loader).
class ObjectReader {
 public:
  ObjectReader(const Json& j, std::string where) : j_(j), where_(std::move(where)) {
    if (j.kind != Json::Kind::kObject) fail("expected an object");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(where_ + ": " + what);
  }
  const Json* get(const std::string& key) {
    read_.push_back(key);
    return j_.get(key);
  }
  std::string str(const std::string& key, bool required, const std::string& what = "") {
    const Json* v = get(key);
    if (!v) {
      if (required) fail("missing \"" + key + "\"" + (what.empty() ? "" : " (" + what + ")"));
      return "";
    }
    if (v->kind != Json::Kind::kString) fail("\"" + key + "\" must be a string");
    return v->string;
  }
  std::optional<double> num(const std::string& key) {
    const Json* v = get(key);
    if (!v) return std::nullopt;
    if (v->kind != Json::Kind::kNumber) fail("\"" + key + "\" must be a number");
    return v->number;
  }
  std::optional<bool> boolean(const std::string& key) {
    const Json* v = get(key);
    if (!v) return std::nullopt;
    if (v->kind != Json::Kind::kBool) fail("\"" + key + "\" must be true or false");
    return v->boolean;
  }
  /// Whether the object has `key` (not counted as read).
  bool has(const std::string& key) const { return j_.get(key) != nullptr; }
  std::vector<std::string> strings(const std::string& key) {
    std::vector<std::string> out;
    const Json* v = get(key);
    if (!v) return out;
    if (v->kind != Json::Kind::kArray) fail("\"" + key + "\" must be an array of strings");
    for (const Json& e : v->array) {
      if (e.kind != Json::Kind::kString) fail("\"" + key + "\" must be an array of strings");
      out.push_back(e.string);
    }
    return out;
  }
  void finish() const {
    for (const auto& m : j_.object) {
      bool known = false;
      for (const auto& k : read_) known = known || k == m.first;
      if (!known) {
        std::string list;
        for (const auto& k : read_) list += (list.empty() ? "" : ", ") + k;
        fail("unknown member \"" + m.first + "\" (known: " + list + ")");
      }
    }
  }
  const std::string& where() const { return where_; }

 private:
  const Json& j_;
  std::string where_;
  std::vector<std::string> read_;
};

}  // namespace report
