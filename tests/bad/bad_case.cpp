#include "tests/bad/bad_case.h"

#include <glob.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace badcorpus {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void fail_at(const std::string& file, int line, const std::string& msg) {
  throw std::runtime_error(file + ":" + std::to_string(line) + ": " + msg);
}

long long to_int(const std::string& s, const std::string& file, int line, const std::string& what) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size()) fail_at(file, line, what + ": expected an integer, got '" + s + "'");
  return v;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  f << text;
  if (!f.flush()) throw std::runtime_error("cannot write " + path);
}

constexpr const char* kRoot =
    R"(<diagram name="generated" t_end="1" solver="rk4" step="0.5" output_step="0.5">)";

// Generators. Each writes a diagram that is valid except for the one flaw it exists for, so
// the message a case expects is about that flaw and nothing else.

void gen_nest_inline(long long n, const std::string& path) {
  std::string s;
  s.reserve(static_cast<std::size_t>(n) * 120 + 400);
  s += "<?xml version=\"1.0\"?>\n<!-- generated: inline subsystems nested " + std::to_string(n) +
       " deep, a Gain at the bottom -->\n";
  s += kRoot;
  s += "\n<block id=\"src\" type=\"Constant\" value=\"1\"/>\n";
  for (long long i = 1; i <= n; ++i) s += "<subsystem id=\"s" + std::to_string(i) + "\"><inport name=\"u\"/>\n";
  s += "<block id=\"g\" type=\"Gain\" k=\"2\"/><connect from=\"u\" to=\"g.in\"/><outport name=\"y\" from=\"g.out\"/>\n";
  for (long long i = n; i >= 1; --i) {
    s += "</subsystem>";
    if (i > 1) {
      const std::string inner = "s" + std::to_string(i);
      s += "<connect from=\"u\" to=\"" + inner + ".u\"/><outport name=\"y\" from=\"" + inner + ".y\"/>";
    }
    s += "\n";
  }
  if (n >= 1) s += "<connect from=\"src.out\" to=\"s1.u\"/>\n<log signal=\"s1.y\" name=\"y\"/>\n";
  s += "</diagram>\n";
  write_text(path, s);
}

void gen_nest_files(long long n, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const std::string stem = p.stem().string();
  auto sub = [&](long long i) { return stem + "_sub" + std::to_string(i) + ".xml"; };
  std::string top = "<?xml version=\"1.0\"?>\n<!-- generated: " + std::to_string(n) +
                    " subsystem files, each including the next -->\n";
  top += kRoot;
  top += "\n<block id=\"src\" type=\"Constant\" value=\"1\"/>\n";
  if (n >= 1) {
    top += "<subsystem id=\"s1\" file=\"" + sub(1) + "\"/>\n";
    top += "<connect from=\"src.out\" to=\"s1.u\"/>\n<log signal=\"s1.y\" name=\"y\"/>\n";
  }
  top += "</diagram>\n";
  write_text(path, top);
  for (long long i = 1; i <= n; ++i) {
    std::string s = "<diagram><inport name=\"u\"/>\n";
    if (i < n) {
      s += "<subsystem id=\"s\" file=\"" + sub(i + 1) + "\"/><connect from=\"u\" to=\"s.u\"/>"
           "<outport name=\"y\" from=\"s.y\"/>\n";
    } else {
      s += "<block id=\"g\" type=\"Gain\" k=\"2\"/><connect from=\"u\" to=\"g.in\"/>"
           "<outport name=\"y\" from=\"g.out\"/>\n";
    }
    s += "</diagram>\n";
    write_text((p.parent_path() / sub(i)).string(), s);
  }
}

void gen_long_id(long long bytes, const std::string& path) {
  const std::size_t n = static_cast<std::size_t>(std::max<long long>(bytes, 2));
  const std::string id(n, 'a');
  const std::string misspelt = std::string(n - 1, 'a') + "b";
  std::string s = "<?xml version=\"1.0\"?>\n";
  s += kRoot;
  s += "\n<block id=\"src\" type=\"Constant\" value=\"1\"/>\n";
  s += "<block id=\"" + id + "\" type=\"Gain\" k=\"2\"/>\n";
  s += "<connect from=\"src.out\" to=\"" + misspelt + ".in\"/>\n";
  s += "</diagram>\n";
  write_text(path, s);
}

void gen_long_expr(long long bytes, const std::string& path) {
  // "1+1+...+1+" : valid up to the trailing operator, which fails at the very end.
  const std::size_t n = static_cast<std::size_t>(std::max<long long>(bytes, 2));
  std::string e;
  e.reserve(n);
  while (e.size() + 2 <= n) e += "1+";
  if (e.size() < n) e += "1";
  if (e.empty() || e.back() != '+') e += "+";
  std::string s = "<?xml version=\"1.0\"?>\n";
  s += kRoot;
  s += "\n<block id=\"src\" type=\"Constant\" value=\"1\"/>\n";
  s += "<block id=\"g\" type=\"Gain\" k=\"" + e + "\"/>\n";
  s += "<connect from=\"src.out\" to=\"g.in\"/>\n<log signal=\"g.out\" name=\"y\"/>\n";
  s += "</diagram>\n";
  write_text(path, s);
}

void gen_chain_params(long long n, const std::string& path) {
  std::string s = "<?xml version=\"1.0\"?>\n";
  s += kRoot;
  s += "\n<param name=\"p0\" value=\"0\"/>\n";
  for (long long i = 1; i < n; ++i)
    s += "<param name=\"p" + std::to_string(i) + "\" value=\"p" + std::to_string(i - 1) + " + 1\"/>\n";
  const std::string last = "p" + std::to_string(std::max<long long>(n - 1, 0));
  s += "<block id=\"src\" type=\"Constant\" value=\"1\"/>\n";
  s += "<block id=\"g\" type=\"Gain\" k=\"" + last + "\"/>\n";
  s += "<connect from=\"src.out\" to=\"g.in\"/>\n<log signal=\"g.out\" name=\"y\"/>\n";
  s += "</diagram>\n";
  write_text(path, s);
}

void gen_chain_blocks(long long n, const std::string& path) {
  std::string s = "<?xml version=\"1.0\"?>\n";
  s += kRoot;
  s += "\n<block id=\"src\" type=\"Constant\" value=\"1\"/>\n";
  std::string prev = "src";
  for (long long i = 1; i <= n; ++i) {
    const std::string id = "g" + std::to_string(i);
    s += "<block id=\"" + id + "\" type=\"Gain\" k=\"1\"/><connect from=\"" + prev + ".out\" to=\"" + id + ".in\"/>\n";
    prev = id;
  }
  s += "<log signal=\"" + prev + ".out\" name=\"y\"/>\n</diagram>\n";
  write_text(path, s);
}

// Generators for the readers of JSON files and metrics (run records, facts, shard records).

void gen_json_nest(long long n, const std::string& path) {
  write_text(path, std::string(static_cast<std::size_t>(n), '['));  // never closed
}

void gen_json_wide(long long n, const std::string& path) {
  std::string s = "[";
  s.reserve(static_cast<std::size_t>(n) * 2 + 2);
  for (long long i = 0; i < n; ++i) s += i ? ",0" : "0";
  write_text(path, s + "]");
}

void make_fifo(const std::string& path) {
  std::filesystem::remove(path);
  if (::mkfifo(path.c_str(), 0644) != 0)
    throw std::runtime_error("cannot make the FIFO " + path + ": " + std::strerror(errno));
}

void gen_fifo(long long, const std::string& path) { make_fifo(path); }

void gen_sparse_mib(long long n, const std::string& path) {
  write_text(path, "");
  std::filesystem::resize_file(path, static_cast<std::uintmax_t>(n) << 20);  // a hole: no disk
}

std::string json_quote(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) o += (ch == '"' || ch == '\\') ? std::string("\\") + ch : std::string(1, ch);
  return o + "\"";
}

void gen_record_fifo(long long, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const std::string stem = p.stem().string();
  const std::string diagram = (p.parent_path() / (stem + "_diagram.xml")).string();
  write_text(diagram, std::string("<?xml version=\"1.0\"?>\n") + kRoot +
                          "\n<block id=\"src\" type=\"Constant\" value=\"1\"/>\n"
                          "<log signal=\"src.out\" name=\"y\"/>\n</diagram>\n");
  make_fifo((p.parent_path() / (stem + ".fifo")).string());
  write_text(path, "{\"argv\": [\"run\", " + json_quote(diagram) + "],\n \"diagram\": " +
                       json_quote(diagram) + ",\n \"files\": [{\"path\": " +
                       json_quote(stem + ".fifo") + ", \"sha256\": \"" + std::string(64, '0') +
                       "\"}]}\n");
}

void gen_facts_metric_neg(long long n, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const std::string exp = p.stem().string() + "_exp.xml";
  write_text((p.parent_path() / exp).string(),
             std::string("<?xml version=\"1.0\"?>\n") + kRoot +
                 "\n<block id=\"src\" type=\"Constant\" value=\"1\"/>\n"
                 "<log signal=\"src.out\" name=\"y\"/>\n</diagram>\n");
  const std::string metric = std::string(static_cast<std::size_t>(n), '-') + "final(y)";
  write_text(path, "{\"chapter\": \"1\", \"title\": \"generated\", \"figures\": [{\n"
                   " \"id\": \"fig_1\", \"number\": \"1.1\", \"title\": \"t\",\n"
                   " \"experiments\": [" + json_quote(exp) + "],\n"
                   " \"spec\": {\"section\": \"1\", \"text\": \"t\"},\n"
                   " \"facts\": [{\"statement\": \"s\", \"spec_value\": 1, \"metric\": \"" +
                   metric + "\", \"tol\": {\"abs\": 0}, \"why\": \"w\"}]}]}\n");
}

void gen_shard_json_nest(long long n, const std::string& path) {
  // {gen} itself is a note; the shard folder is {gen}.d (args: sweep-merge {gen}.d).
  write_text(path, "see the folder beside this file\n");
  const std::string dir = path + ".d";
  std::filesystem::create_directories(dir);
  write_text(dir + "/sweep.shard-1-of-1.json", std::string(static_cast<std::size_t>(n), '['));
}

void gen_shard_fifo(long long, const std::string& path) {
  // A valid shard record in {gen}.d whose manifest, sweep.shard-1-of-1.csv, is a FIFO.
  write_text(path, "see the folder beside this file\n");
  const std::string dir = path + ".d";
  std::filesystem::create_directories(dir);
  write_text(dir + "/sweep.shard-1-of-1.json",
             "{\"fingerprint\": \"" + std::string(64, '0') + "\", \"points\": 1, "
             "\"shard\": {\"k\": 1, \"n\": 1}, \"manifest\": \"sweep.shard-1-of-1.csv\"}\n");
  make_fifo(dir + "/sweep.shard-1-of-1.csv");
}

struct Generator {
  const char* name;
  void (*fn)(long long, const std::string&);
};
constexpr Generator kGenerators[] = {
    {"nest_inline", gen_nest_inline}, {"nest_files", gen_nest_files},
    {"long_id", gen_long_id},         {"long_expr", gen_long_expr},
    {"chain_params", gen_chain_params}, {"chain_blocks", gen_chain_blocks},
    {"json_nest", gen_json_nest},     {"json_wide", gen_json_wide},
    {"fifo", gen_fifo},
    {"sparse_mib", gen_sparse_mib},   {"record_fifo", gen_record_fifo},
    {"facts_metric_neg", gen_facts_metric_neg}, {"shard_json_nest", gen_shard_json_nest},
    {"shard_fifo", gen_shard_fifo},
};

// ECMAScript, with ^ and $ at line boundaries (stderr is many lines).
constexpr auto kSyntax = std::regex::ECMAScript | std::regex::multiline;

bool has_glob_chars(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

std::vector<std::string> glob_paths(const std::string& pattern) {
  std::vector<std::string> out;
  glob_t g{};
  if (glob(pattern.c_str(), 0, nullptr, &g) == 0)
    for (std::size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  return out;
}

std::string signal_name(int sig) {
  const char* d = strsignal(sig);
  return "signal " + std::to_string(sig) + (d ? std::string(" (") + d + ")" : "");
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// RFC 8259 grammar over well-formed UTF-8 (RFC 3629), recursive descent; a problem throws
/// its offset and what was expected.
class JsonCheck {
 public:
  explicit JsonCheck(const std::string& t) : t_(t) {}
  void document() {
    ws();
    value(0);
    ws();
    if (i_ != t_.size()) fail("text after the value");
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("offset " + std::to_string(i_) + ": " + what);
  }
  unsigned char at(std::size_t k) const { return k < t_.size() ? static_cast<unsigned char>(t_[k]) : 0; }
  void ws() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\t' || t_[i_] == '\n' || t_[i_] == '\r')) ++i_;
  }
  void literal(const char* w) {
    const std::string s = w;
    if (t_.compare(i_, s.size(), s) != 0) fail("expected a value");
    i_ += s.size();
  }
  void value(int depth) {
    if (depth > 512) fail("nested too deep");
    ws();
    const unsigned char c = at(i_);
    if (c == '{') {
      ++i_;
      ws();
      if (at(i_) == '}') { ++i_; return; }
      for (;;) {
        ws();
        if (at(i_) != '"') fail("expected a member name");
        string();
        ws();
        if (at(i_) != ':') fail("expected ':'");
        ++i_;
        value(depth + 1);
        ws();
        if (at(i_) == ',') { ++i_; continue; }
        if (at(i_) == '}') { ++i_; return; }
        fail("expected ',' or '}'");
      }
    } else if (c == '[') {
      ++i_;
      ws();
      if (at(i_) == ']') { ++i_; return; }
      for (;;) {
        value(depth + 1);
        ws();
        if (at(i_) == ',') { ++i_; continue; }
        if (at(i_) == ']') { ++i_; return; }
        fail("expected ',' or ']'");
      }
    } else if (c == '"') {
      string();
    } else if (c == 't') {
      literal("true");
    } else if (c == 'f') {
      literal("false");
    } else if (c == 'n') {
      literal("null");
    } else {
      number();
    }
  }
  void number() {
    const std::size_t start = i_;
    if (at(i_) == '-') ++i_;
    if (at(i_) == '0') ++i_;
    else if (at(i_) >= '1' && at(i_) <= '9') while (std::isdigit(at(i_))) ++i_;
    else { i_ = start; fail("expected a value"); }
    if (at(i_) == '.') {
      ++i_;
      if (!std::isdigit(at(i_))) fail("expected a digit after '.'");
      while (std::isdigit(at(i_))) ++i_;
    }
    if (at(i_) == 'e' || at(i_) == 'E') {
      ++i_;
      if (at(i_) == '+' || at(i_) == '-') ++i_;
      if (!std::isdigit(at(i_))) fail("expected an exponent");
      while (std::isdigit(at(i_))) ++i_;
    }
  }
  void string() {
    ++i_;  // the opening quote
    for (;;) {
      if (i_ >= t_.size()) fail("unterminated string");
      const unsigned char c = at(i_);
      if (c == '"') { ++i_; return; }
      if (c < 0x20) fail("raw control character in a string");
      if (c == '\\') {
        const unsigned char e = at(i_ + 1);
        if (e == 'u') {
          for (std::size_t k = 2; k < 6; ++k)
            if (!std::isxdigit(at(i_ + k))) fail("bad \\u escape");
          i_ += 6;
        } else if (std::strchr("\"\\/bfnrt", e) && e != 0) {
          i_ += 2;
        } else {
          fail("bad escape");
        }
        continue;
      }
      if (c < 0x80) { ++i_; continue; }
      std::size_t n = 0;
      unsigned char lo = 0x80, hi = 0xBF;
      if (c >= 0xC2 && c <= 0xDF) n = 2;
      else if (c == 0xE0) n = 3, lo = 0xA0;
      else if ((c >= 0xE1 && c <= 0xEC) || c == 0xEE || c == 0xEF) n = 3;
      else if (c == 0xED) n = 3, hi = 0x9F;
      else if (c == 0xF0) n = 4, lo = 0x90;
      else if (c >= 0xF1 && c <= 0xF3) n = 4;
      else if (c == 0xF4) n = 4, hi = 0x8F;
      else fail("byte 0x" + hex(c) + " is not UTF-8");
      if (at(i_ + 1) < lo || at(i_ + 1) > hi) fail("byte 0x" + hex(c) + " starts no UTF-8 sequence");
      for (std::size_t k = 2; k < n; ++k)
        if (at(i_ + k) < 0x80 || at(i_ + k) > 0xBF) fail("cut UTF-8 sequence");
      i_ += n;
    }
  }
  static std::string hex(unsigned char c) {
    char b[4];
    std::snprintf(b, sizeof b, "%02x", c);
    return b;
  }
  const std::string& t_;
  std::size_t i_ = 0;
};

}  // namespace

std::string json_problem(const std::string& text) {
  try {
    JsonCheck(text).document();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

Case parse_case(const std::string& text, const std::string& file) {
  Case c;
  c.file = file;
  c.dir = std::filesystem::path(file).parent_path().string();
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  bool have_exit = false, have_args = false;
  while (std::getline(in, raw)) {
    ++line;
    const std::string l = trim(raw);
    if (l.empty() || l[0] == '#') continue;
    const auto colon = l.find(':');
    if (colon == std::string::npos) fail_at(file, line, "expected 'key: value', got '" + l + "'");
    const std::string key = trim(l.substr(0, colon));
    const std::string value = trim(l.substr(colon + 1));
    if (key == "args") {
      if (have_args) fail_at(file, line, "args: given twice");
      c.args = value;
      have_args = true;
    } else if (key == "exit") {
      if (have_exit) fail_at(file, line, "exit: given twice");
      c.exit = static_cast<int>(to_int(value, file, line, "exit"));
      have_exit = true;
    } else if (key == "match" || key == "nomatch" || key == "stdout" || key == "nostdout") {
      if (value.empty()) fail_at(file, line, key + ": empty regex");
      try {
        std::regex re(value, kSyntax);
      } catch (const std::regex_error& e) {
        fail_at(file, line, key + ": invalid regex '" + value + "': " + e.what());
      }
      (key == "match"    ? c.match
       : key == "nomatch" ? c.nomatch
       : key == "stdout"  ? c.out_match
                          : c.out_nomatch)
          .push_back(value);
    } else if (key == "gen") {
      if (!c.gen_name.empty()) fail_at(file, line, "gen: given twice");
      const auto parts = split_args(value);
      if (parts.empty()) fail_at(file, line, "gen: needs a generator name");
      bool known = false;
      for (const auto& g : kGenerators) known = known || parts[0] == g.name;
      if (!known) {
        std::string names;
        for (const auto& g : kGenerators) names += (names.empty() ? "" : ", ") + std::string(g.name);
        fail_at(file, line, "gen: unknown generator '" + parts[0] + "' (known: " + names + ")");
      }
      if (parts.size() != 2) fail_at(file, line, "gen: " + parts[0] + " takes one integer argument");
      c.gen_name = parts[0];
      for (std::size_t i = 1; i < parts.size(); ++i) c.gen_args.push_back(to_int(parts[i], file, line, "gen"));
    } else if (key == "env") {
      if (value.find('=') == std::string::npos || value[0] == '=')
        fail_at(file, line, "env: expected NAME=VALUE, got '" + value + "'");
      c.env.push_back(value);
    } else if (key == "timeout") {
      c.timeout = static_cast<double>(to_int(value, file, line, "timeout"));
      if (c.timeout <= 0) fail_at(file, line, "timeout: must be > 0");
    } else if (key == "interrupt") {
      std::size_t used = 0;
      try {
        c.interrupt = std::stod(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != value.size() || !(c.interrupt > 0))
        fail_at(file, line, "interrupt: expected seconds > 0, got '" + value + "'");
    } else if (key == "signal") {
      // The signal `interrupt:` sends (e.g. TERM, as a batch scheduler or `kill` does).
      static const std::pair<const char*, int> kSignals[] = {
          {"INT", SIGINT}, {"TERM", SIGTERM}, {"HUP", SIGHUP}, {"QUIT", SIGQUIT}};
      bool known = false;
      for (const auto& [n, v] : kSignals)
        if (value == n) {
          c.signal = v;
          known = true;
        }
      if (!known) fail_at(file, line, "signal: expected INT, TERM, HUP or QUIT, got '" + value + "'");
    } else if (key == "before") {
      if (value.empty()) fail_at(file, line, "before: needs blocksim arguments");
      c.before.push_back(value);
    } else if (key == "concurrent") {
      c.concurrent = static_cast<int>(to_int(value, file, line, "concurrent"));
      if (c.concurrent < 2 || c.concurrent > 16) fail_at(file, line, "concurrent: expected 2..16 copies");
    } else if (key == "mkdir") {
      if (value.empty()) fail_at(file, line, "mkdir: needs a path");
      c.mkdirs.push_back(value);
    } else if (key == "rlimit") {
      const auto eq = value.find('=');
      const std::string name = eq == std::string::npos ? value : value.substr(0, eq);
      static const std::pair<const char*, int> kLimits[] = {
          {"STACK", RLIMIT_STACK}, {"AS", RLIMIT_AS}, {"NOFILE", RLIMIT_NOFILE},
          {"FSIZE", RLIMIT_FSIZE}, {"CPU", RLIMIT_CPU}};
      int resource = -1;
      for (const auto& [n, r] : kLimits)
        if (name == n) resource = r;
      if (eq == std::string::npos || resource < 0)
        fail_at(file, line, "rlimit: expected NAME=VALUE with NAME one of STACK, AS, NOFILE, FSIZE, CPU, got '" + value + "'");
      const long long v = to_int(value.substr(eq + 1), file, line, "rlimit");
      if (v < 0) fail_at(file, line, "rlimit: the value must be >= 0");
      c.rlimits.emplace_back(resource, static_cast<unsigned long long>(v));
    } else if (key == "mat_plugin") {
      if (!c.mat_plugin.empty()) fail_at(file, line, "mat_plugin: given twice");
      const auto parts = split_args(value);
      if (parts.size() == 1 && parts[0] == "fifo") {
        c.mat_plugin = "fifo";
      } else if (parts.size() == 2 && parts[0] == "truncate") {
        c.mat_plugin = "truncate";
        c.mat_plugin_bytes = to_int(parts[1], file, line, "mat_plugin");
        if (c.mat_plugin_bytes < 0) fail_at(file, line, "mat_plugin: truncate needs BYTES >= 0");
      } else {
        fail_at(file, line, "mat_plugin: expected 'truncate BYTES' or 'fifo', got '" + value + "'");
      }
    } else if (key == "files") {
      c.files.push_back(value);
    } else if (key == "nofiles") {
      c.nofiles.push_back(value);
    } else if (key == "before_env") {
      if (value.find('=') == std::string::npos || value[0] == '=')
        fail_at(file, line, "before_env: expected NAME=VALUE, got '" + value + "'");
      c.before_env.push_back(value);
    } else if (key == "filematch" || key == "nofilematch") {
      const auto sp = value.find_first_of(" \t");
      const std::string path = value.substr(0, sp);
      const std::string re = sp == std::string::npos ? "" : trim(value.substr(sp));
      if (path.empty() || re.empty()) fail_at(file, line, key + ": expected PATH REGEX");
      try {
        std::regex r(re, kSyntax);
      } catch (const std::regex_error& e) {
        fail_at(file, line, key + ": invalid regex '" + re + "': " + e.what());
      }
      (key == "filematch" ? c.filematch : c.nofilematch).emplace_back(path, re);
    } else if (key == "json") {
      c.json.push_back(value);
    } else if (key == "arg") {
      try {
        c.extra_args.push_back(decode_arg(value));
      } catch (const std::runtime_error& e) {
        fail_at(file, line, std::string("arg: ") + e.what());
      }
    } else {
      fail_at(file, line,
              "unknown key '" + key + "' (known: args, arg, exit, match, nomatch, stdout, nostdout, gen, env, "
              "timeout, interrupt, signal, before, before_env, mkdir, concurrent, files, nofiles, "
              "filematch, nofilematch, json, rlimit, mat_plugin)");
    }
  }
  if (c.interrupt >= c.timeout) fail_at(file, line, "interrupt: must come before the timeout");
  if (c.signal != SIGINT && c.interrupt <= 0) fail_at(file, line, "signal: needs interrupt: (when to send it)");
  if (!have_exit) fail_at(file, line, "missing required key 'exit:'");
  if (!have_args) fail_at(file, line, "missing required key 'args:'");
  if (c.args.find("{gen}") != std::string::npos && c.gen_name.empty())
    fail_at(file, line, "args use {gen} but no gen: is given");
  return c;
}

std::string substitute(const std::string& s, const std::string& out, const std::string& gen,
                       const std::string& dir) {
  std::string r;
  for (std::size_t i = 0; i < s.size();) {
    if (s.compare(i, 5, "{out}") == 0) {
      r += out;
      i += 5;
    } else if (s.compare(i, 5, "{gen}") == 0) {
      r += gen;
      i += 5;
    } else if (s.compare(i, 5, "{dir}") == 0) {
      r += dir;
      i += 5;
    } else {
      r += s[i++];
    }
  }
  return r;
}

std::vector<std::string> split_args(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  std::string w;
  while (in >> w) v.push_back(w);
  return v;
}

std::string decode_arg(const std::string& value) {
  std::string out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (value[i] != '\\') {
      out += value[i];
      continue;
    }
    const char e = i + 1 < value.size() ? value[i + 1] : '\0';
    if (e == 'n' || e == 't' || e == '\\') {
      out += e == 'n' ? '\n' : e == 't' ? '\t' : '\\';
      ++i;
    } else if (e == 'x' && i + 3 < value.size() &&
               std::isxdigit(static_cast<unsigned char>(value[i + 2])) &&
               std::isxdigit(static_cast<unsigned char>(value[i + 3]))) {
      out += static_cast<char>(std::stoi(value.substr(i + 2, 2), nullptr, 16));
      i += 3;
    } else {
      throw std::runtime_error("unknown escape at byte " + std::to_string(i + 1) +
                               " (known: \\n, \\t, \\\\, \\xHH)");
    }
  }
  return out;
}

void generate(const std::string& name, const std::vector<long long>& args, const std::string& path) {
  for (const auto& g : kGenerators) {
    if (name != g.name) continue;
    if (args.size() != 1) throw std::runtime_error("generator " + name + " takes one integer argument");
    if (args[0] < 0) throw std::runtime_error("generator " + name + ": argument must be >= 0");
    g.fn(args[0], path);
    return;
  }
  throw std::runtime_error("unknown generator '" + name + "'");
}

std::vector<std::string> generator_names() {
  std::vector<std::string> v;
  for (const auto& g : kGenerators) v.emplace_back(g.name);
  return v;
}

int count_lines(const std::string& s) {
  int n = 0;
  for (char ch : s) n += ch == '\n';
  if (!s.empty() && s.back() != '\n') ++n;
  return n;
}

std::vector<std::string> check(const Case& c, const Outcome& o, const std::string& out,
                               const std::string& gen) {
  std::vector<std::string> problems;
  const std::string& err = o.stderr_text;
  if (o.timed_out) {
    problems.push_back("timed out after " + std::to_string(static_cast<int>(c.timeout)) +
                       " s (process group killed)");
  } else if (o.signal != 0) {
    problems.push_back("killed by " + signal_name(o.signal) + " (a crash fails whatever exit: says)");
  } else if (o.exit_status != c.exit) {
    problems.push_back("exit status: expected " + std::to_string(c.exit) + ", got " +
                       std::to_string(o.exit_status));
  }
  // A sanitizer report fails the case even when the exit status happens to match.
  static const std::regex sanitizer(
      R"(ERROR: (AddressSanitizer|LeakSanitizer)|SUMMARY: (Address|Leak|UndefinedBehavior)Sanitizer|: runtime error: )");
  if (std::regex_search(err, sanitizer)) problems.push_back("stderr contains a sanitizer report");
  for (const auto& m : c.match)
    if (!std::regex_search(err, std::regex(m, kSyntax)))
      problems.push_back("match: /" + m + "/ not found in stderr");
  for (const auto& m : c.nomatch)
    if (std::regex_search(err, std::regex(m, kSyntax)))
      problems.push_back("nomatch: /" + m + "/ found in stderr");
  for (const auto& m : c.out_match)
    if (!std::regex_search(o.stdout_text, std::regex(m, kSyntax)))
      problems.push_back("stdout: /" + m + "/ not found in stdout");
  for (const auto& m : c.out_nomatch)
    if (std::regex_search(o.stdout_text, std::regex(m, kSyntax)))
      problems.push_back("nostdout: /" + m + "/ found in stdout");
  const int lines = count_lines(err);
  if (lines > kMaxStderrLines)
    problems.push_back("stderr has " + std::to_string(lines) + " lines (at most " +
                       std::to_string(kMaxStderrLines) + ")");
  if (err.size() > kMaxStderrBytes)
    problems.push_back("stderr has " + std::to_string(err.size()) + " bytes (at most " +
                       std::to_string(kMaxStderrBytes) + ")");
  for (const auto& f : c.files) {
    const std::string p = substitute(f, out, gen, c.dir);
    const bool present = has_glob_chars(p) ? !glob_paths(p).empty() : std::filesystem::exists(p);
    if (!present) problems.push_back("files: " + p + " does not exist");
  }
  for (const auto& f : c.nofiles) {
    const std::string p = substitute(f, out, gen, c.dir);
    for (const auto& hit : has_glob_chars(p) ? glob_paths(p)
                                             : (std::filesystem::exists(p) ? std::vector<std::string>{p}
                                                                           : std::vector<std::string>{}))
      problems.push_back("nofiles: " + hit + " exists");
  }
  const auto matching = [&](const std::string& raw) {
    const std::string p = substitute(raw, out, gen, c.dir);
    std::vector<std::string> hits =
        has_glob_chars(p) ? glob_paths(p)
                          : (std::filesystem::exists(p) ? std::vector<std::string>{p}
                                                        : std::vector<std::string>{});
    return std::make_pair(p, hits);
  };
  for (const auto& [raw, re] : c.filematch) {
    const auto [p, hits] = matching(raw);
    if (hits.empty()) problems.push_back("filematch: " + p + " does not exist");
    for (const auto& h : hits)
      if (!std::regex_search(read_text(h), std::regex(re, kSyntax)))
        problems.push_back("filematch: /" + re + "/ not found in " + h);
  }
  for (const auto& [raw, re] : c.nofilematch) {
    const auto [p, hits] = matching(raw);
    if (hits.empty()) problems.push_back("nofilematch: " + p + " does not exist");
    for (const auto& h : hits)
      if (std::regex_search(read_text(h), std::regex(re, kSyntax)))
        problems.push_back("nofilematch: /" + re + "/ found in " + h);
  }
  for (const auto& raw : c.json) {
    const auto [p, hits] = matching(raw);
    if (hits.empty()) problems.push_back("json: " + p + " does not exist");
    for (const auto& h : hits)
      if (const std::string why = json_problem(read_text(h)); !why.empty())
        problems.push_back("json: " + h + " is not UTF-8 JSON: " + why);
  }
  std::error_code ec;
  if (std::filesystem::is_directory(out, ec)) {
    for (auto it = std::filesystem::recursive_directory_iterator(out, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.size() >= 5 && name.compare(name.size() - 5, 5, ".part") == 0)
        problems.push_back("left a half-written file: " + it->path().string());
    }
  }
  return problems;
}

}  // namespace badcorpus
