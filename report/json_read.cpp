#include "report/json_read.h"

#include <algorithm>
#include <cstdlib>

#include "engine/infra/file_read.h"

namespace report {

const Json* Json::get(const std::string& key) const {
  for (const auto& [k, v] : object)
    if (k == key) return &v;
  return nullptr;
}

namespace {

class Parser {
 public:
  explicit Parser(const std::string& t) : t_(t) {}
  Json document() {
    Json v = value();
    ws();
    if (i_ != t_.size()) fail("trailing text");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw JsonError("JSON: " + what + " at offset " + std::to_string(i_), i_);
  }
  void ws() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\n' || t_[i_] == '\t' || t_[i_] == '\r')) ++i_;
  }
  bool eat(char c) {
    ws();
    if (i_ < t_.size() && t_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  std::string str() {
    if (!eat('"')) fail("expected a string");
    std::string s;
    while (i_ < t_.size() && t_[i_] != '"') {
      char c = t_[i_++];
      if (c == '\\') {
        if (i_ >= t_.size()) fail("bad escape");
        const char e = t_[i_++];
        switch (e) {
          case 'n': s += '\n'; break;
          case 't': s += '\t'; break;
          case 'r': s += '\r'; break;
          case 'b': s += '\b'; break;
          case 'f': s += '\f'; break;
          case 'u': {
            const auto hex4 = [&] {
              if (i_ + 4 > t_.size()) fail("bad \\u escape");
              const std::string h = t_.substr(i_, 4);
              if (h.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
                fail("bad \\u escape");
              i_ += 4;
              return static_cast<unsigned>(std::strtoul(h.c_str(), nullptr, 16));
            };
            unsigned cp = hex4();
            if (cp >= 0xD800 && cp <= 0xDBFF && t_.compare(i_, 2, "\\u") == 0) {
              const std::size_t back = i_;
              i_ += 2;
              const unsigned lo = hex4();
              if (lo >= 0xDC00 && lo <= 0xDFFF)
                cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
              else
                i_ = back;  // a lone high surrogate, then another escape
            }
            if (cp >= 0xDC80 && cp <= 0xDCFF) {
              // A byte that was not UTF-8, as engine::json_string writes it ("surrogateescape").
              s += static_cast<char>(cp - 0xDC00);
            } else if (cp < 0x80) {
              s += static_cast<char>(cp);
            } else if (cp < 0x800) {
              s += static_cast<char>(0xC0 | (cp >> 6));
              s += static_cast<char>(0x80 | (cp & 0x3F));
            } else if (cp < 0x10000) {
              s += static_cast<char>(0xE0 | (cp >> 12));
              s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
              s += static_cast<char>(0x80 | (cp & 0x3F));
            } else {
              s += static_cast<char>(0xF0 | (cp >> 18));
              s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
              s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
              s += static_cast<char>(0x80 | (cp & 0x3F));
            }
            break;
          }
          default: s += e;
        }
      } else {
        s += c;
      }
    }
    if (i_ >= t_.size()) fail("unterminated string");
    ++i_;
    return s;
  }
  // One level per array or object: the parse, and later the destruction of the tree, recurse
  // once per level, so the depth is bounded before the stack is.
  struct Nest {
    Parser& p;
    explicit Nest(Parser& parser) : p(parser) {
      if (++p.depth_ > kMaxJsonDepth)
        p.fail("arrays and objects nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    ~Nest() { --p.depth_; }
  };

  Json value() {
    ws();
    if (i_ >= t_.size()) fail("unexpected end");
    // Each value costs a node of ~100 bytes: "[0,0,0,...]" would cost 50 times its text.
    if (++values_ > kMaxJsonValues)
      fail("more than " + std::to_string(kMaxJsonValues) + " values in one document");
    Json v;
    const char c = t_[i_];
    if (c == '{' || c == '[') {
      const Nest nest(*this);
      container(v, c);
    } else if (c == '"') {
      v.kind = Json::Kind::kString;
      v.string = str();
    } else if (t_.compare(i_, 4, "true") == 0 || t_.compare(i_, 5, "false") == 0) {
      v.kind = Json::Kind::kBool;
      v.boolean = t_[i_] == 't';
      i_ += v.boolean ? 4 : 5;
    } else if (t_.compare(i_, 4, "null") == 0) {
      i_ += 4;
    } else {
      char* end = nullptr;
      v.kind = Json::Kind::kNumber;
      v.number = std::strtod(t_.c_str() + i_, &end);
      if (end == t_.c_str() + i_) fail("unexpected character");
      i_ = static_cast<std::size_t>(end - t_.c_str());
    }
    return v;
  }

  void container(Json& v, char c) {
    if (c == '{') {
      ++i_;
      v.kind = Json::Kind::kObject;
      if (eat('}')) return;
      do {
        std::string k = str();
        if (!eat(':')) fail("expected ':'");
        v.object.push_back(Json::Member{std::move(k), value()});
      } while (eat(','));
      if (!eat('}')) fail("expected '}'");
    } else if (c == '[') {
      ++i_;
      v.kind = Json::Kind::kArray;
      if (eat(']')) return;
      do v.array.push_back(value());
      while (eat(','));
      if (!eat(']')) fail("expected ']'");
    }
  }

  const std::string& t_;
  std::size_t i_ = 0;
  int depth_ = 0;
  std::size_t values_ = 0;
};

}  // namespace

Json parse_json(const std::string& text) { return Parser(text).document(); }

Json parse_json_file(const std::string& path, const std::string& what) {
  const std::string text = engine::read_regular_file(path, engine::kMaxRecordFileBytes, what);
  try {
    return parse_json(text);
  } catch (const JsonError& e) {
    const std::size_t at = std::min(e.offset, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t k = 0; k < at; ++k) {
      if (text[k] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string msg = e.what();
    msg = msg.substr(0, msg.rfind(" at offset "));
    throw std::runtime_error(path + ":" + std::to_string(line) + ":" + std::to_string(column) +
                             ": " + msg + " (the " + what + ")");
  }
}

}  // namespace report
