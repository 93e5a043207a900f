// A compiled model is shared by many simulations at once, so no block keeps run state in itself:
// no `mutable` member, no `thread_local`, no static variable that is not const (engine/model/block.h).
// This guard reads the block sources (blocks/) with comments and string literals removed.

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

// `text` with comments, string and character literals replaced by spaces (newlines kept).
std::string code_only(const std::string& text) {
  std::string out = text;
  enum { kCode, kLine, kBlock, kString, kChar } state = kCode;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const char c = text[i], next = i + 1 < text.size() ? text[i + 1] : '\0';
    switch (state) {
      case kCode:
        if (c == '/' && next == '/') state = kLine;
        else if (c == '/' && next == '*') state = kBlock;
        else if (c == '"') state = kString;
        else if (c == '\'') state = kChar;
        if (state != kCode) out[i] = ' ';
        break;
      case kLine:
        if (c == '\n') state = kCode;
        else out[i] = ' ';
        break;
      case kBlock:
        if (c == '*' && next == '/') {
          out[i] = out[i + 1] = ' ';
          ++i;
          state = kCode;
        } else if (c != '\n') {
          out[i] = ' ';
        }
        break;
      case kString:
      case kChar:
        if (c == '\\') {
          out[i] = ' ';
          if (i + 1 < out.size() && text[i + 1] != '\n') out[++i] = ' ';
        } else {
          if (c == (state == kString ? '"' : '\'')) state = kCode;
          if (c != '\n') out[i] = ' ';
        }
        break;
    }
  }
  return out;
}

// Each declaration in `code` (comments and literals removed) that can hold run state: the line
// and the declaration's start.
std::vector<std::string> state_holders(const std::string& code) {
  std::vector<std::string> found;
  auto line_of = [&](std::size_t pos) {
    return 1 + static_cast<int>(std::count(code.begin(), code.begin() + pos, '\n'));
  };
  const std::regex keyword(R"(\b(mutable|thread_local|static)\b)");
  const std::regex qualified(R"(\b(const|constexpr)\b)");
  for (std::sregex_iterator it(code.begin(), code.end(), keyword), end; it != end; ++it) {
    const std::size_t pos = static_cast<std::size_t>(it->position());
    const std::string word = (*it)[1];
    // The declaration up to its first '=', ';', '{' or '(' (a '(' first: a function).
    const std::size_t stop = code.find_first_of("=;{(", pos);
    const std::string decl = code.substr(pos, stop == std::string::npos ? 80 : stop - pos);
    if (word == "static") {
      if (stop == std::string::npos || code[stop] == '(') continue;  // a static function
      if (std::regex_search(decl, qualified)) continue;              // a constant
    }
    std::string shown = decl.substr(0, 80);
    for (char& c : shown)
      if (c == '\n') c = ' ';
    found.push_back("line " + std::to_string(line_of(pos)) + ": " + shown);
  }
  return found;
}

}  // namespace

TEST_CASE("block state guard: flags mutable, thread_local and non-const statics, nothing else") {
  const std::string flagged = R"(
struct B { mutable double cache_; };
double f() { static int calls = 0; return ++calls; }
thread_local int tl;
static std::vector<double> table;
)";
  CHECK(state_holders(code_only(flagged)).size() == 4);
  const std::string clean = R"(
// a mutable comment, /* static int x = 0; */ and "static int y;" in a string
static const int kOne = 1;
static constexpr double kTwo = 2.0;
static int helper(int x) { return static_cast<int>(x * 2.0); }
static_assert(sizeof(int) >= 4);
const char c = '\'';
struct A { static A make(); static const char* const kNames[]; };
)";
  const auto found = state_holders(code_only(clean));
  CAPTURE(found.empty() ? std::string() : found.front());
  CHECK(found.empty());
}

TEST_CASE("no block keeps run state in itself: no mutable member, no non-const static") {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(BLOCKSIM_SOURCE_DIR) / "blocks";
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const auto ext = entry.path().extension();
    if (ext != ".cpp" && ext != ".h") continue;
    std::ifstream f(entry.path());
    std::stringstream ss;
    ss << f.rdbuf();
    ++files;
    for (const std::string& where : state_holders(code_only(ss.str()))) {
      CAPTURE(entry.path().string());
      FAIL_CHECK("a block source can hold run state (" << where << ")");
    }
  }
  CHECK(files > 50);  // the scan found the block library
}
