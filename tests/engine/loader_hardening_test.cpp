// Hostile and huge inputs to the loader: nesting limit, non-regular and oversized
// files, the include policy, bounded "did you mean" work, linear parameter chains, capped
// echoes, and messages that name every cause. Each case checks the message a user would read.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "blocks/math/gain.h"
#include "engine/infra/suggest.h"
#include "blocks/register_all.h"
#include "blocks/sources/constant.h"
#include "engine/compiling/compile.h"
#include "engine/infra/errors.h"
#include "engine/loading/expression.h"
#include "engine/model/registry.h"
#include "engine/infra/text.h"
#include "engine/loading/xml_loader.h"
#include <sys/stat.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using engine::DiagramError;

const engine::Registry& registry() {
  static const engine::Registry r = [] {
    engine::Registry reg;
    blocks::register_all(reg);
    return reg;
  }();
  return r;
}

// A fresh directory under the system temp dir, removed at scope end.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "blocksim_loader_XXXXXX").string();
    REQUIRE(mkdtemp(tmpl.data()) != nullptr);
    path = fs::canonical(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
};

// The message of the DiagramError `f` throws ("" when it throws none).
template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const DiagramError& e) {
    return e.what();
  }
  return "";
}

std::string load_message(const std::string& path, const engine::LoadOptions& o = {}) {
  return message_of([&] { engine::load_diagram(path, registry(), o); });
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// Inline subsystems nested `n` deep, a Gain at the bottom, its input passed down and its output
// passed up through every level (as tests/bad's nest_inline generator).
std::string nested_inline(int n) {
  std::string s =
      "<diagram t_end=\"1\" solver=\"rk4\" step=\"0.5\" output_step=\"0.5\">\n"
      "<block id=\"src\" type=\"Constant\" value=\"1\"/>\n";
  for (int i = 1; i <= n; ++i)
    s += "<subsystem id=\"s" + std::to_string(i) + "\"><inport name=\"u\"/>\n";
  s += "<block id=\"g\" type=\"Gain\" k=\"2\"/><connect from=\"u\" to=\"g.in\"/>"
       "<outport name=\"y\" from=\"g.out\"/>\n";
  for (int i = n; i >= 1; --i) {
    s += "</subsystem>";
    if (i > 1)
      s += "<connect from=\"u\" to=\"s" + std::to_string(i) + ".u\"/><outport name=\"y\" from=\"s" +
           std::to_string(i) + ".y\"/>";
    s += "\n";
  }
  s += "<connect from=\"src.out\" to=\"s1.u\"/>\n<log signal=\"s1.y\" name=\"y\"/>\n</diagram>\n";
  return s;
}

std::string wrap(const std::string& body) {
  return "<diagram t_end=\"1\" solver=\"rk4\" step=\"0.5\" output_step=\"0.5\">\n" + body +
         "</diagram>\n";
}

}  // namespace

TEST_CASE("loader: inline subsystems nest up to kMaxNesting and one level more is one message") {
  TempDir dir;
  // At the limit: loads and compiles (the path down and back up crosses 2 * 256 levels; the
  // compiler's resolve limit used to stop at 64 steps, i.e. ~32 levels each way).
  const std::string ok = dir.write("ok.xml", nested_inline(engine::kMaxNesting));
  std::shared_ptr<engine::Diagram> d = engine::load_diagram(ok, registry());
  CHECK_NOTHROW(engine::compile(d));

  const std::string deep = dir.write("deep.xml", nested_inline(engine::kMaxNesting + 1));
  const std::string m = load_message(deep);
  CHECK(m.find("subsystems nested deeper than 256") != std::string::npos);
  CHECK(m.find("deep.xml:259: subsystems nested deeper than 256 (at 's257')") !=
        std::string::npos);    // the line of s257
  CHECK(count(m, "\n") <= 1);  // one message (and its hint)

  // Far deeper (this crashed with SIGSEGV): the same single message.
  const std::string crash = dir.write("crash.xml", nested_inline(5000));
  CHECK(count(load_message(crash), "nested deeper than 256") == 1);
}

TEST_CASE("loader: subsystem files nested deeper than kMaxNesting, and an include cycle") {
  TempDir dir;
  const int n = engine::kMaxNesting + 1;
  dir.write("top.xml", wrap("<subsystem id=\"s\" file=\"f1.xml\"/>\n"));
  for (int i = 1; i <= n; ++i)
    dir.write("f" + std::to_string(i) + ".xml", "<diagram>\n<subsystem id=\"s\" file=\"f" +
                                                    std::to_string(i + 1) +
                                                    ".xml\"/>\n</diagram>\n");
  const std::string m = load_message((dir.path / "top.xml").string());
  CHECK(m.find("f256.xml:2: subsystems nested deeper than 256") != std::string::npos);

  dir.write("a.xml", "<diagram>\n<subsystem id=\"b\" file=\"b.xml\"/>\n</diagram>\n");
  dir.write("b.xml", "<diagram>\n<subsystem id=\"a\" file=\"a.xml\"/>\n</diagram>\n");
  const std::string c = load_message((dir.path / "a.xml").string());
  CHECK(c.find("b.xml:2: include cycle: ") != std::string::npos);
  CHECK(c.find("a.xml -> ") != std::string::npos);
  CHECK(count(c, "include cycle") == 1);
}

TEST_CASE("compile: passthrough chains resolve, and the resolve step limit is one message") {
  // 3000 passthrough subsystems in a row (memoised inports: no deep recursion).
  std::string body = "<block id=\"src\" type=\"Constant\" value=\"1\"/>\n";
  const int n = 3000;
  for (int i = 0; i < n; ++i)
    body += "<subsystem id=\"p" + std::to_string(i) +
            "\"><inport name=\"u\"/><outport name=\"y\" from=\"u\"/></subsystem>"
            "<connect from=\"" +
            (i ? "p" + std::to_string(i - 1) + ".y" : std::string("src.out")) + "\" to=\"p" +
            std::to_string(i) + ".u\"/>\n";
  body += "<block id=\"g\" type=\"Gain\" k=\"1\"/><connect from=\"p" + std::to_string(n - 1) +
          ".y\" to=\"g.in\"/>\n";
  std::shared_ptr<engine::Diagram> chain =
      engine::load_diagram_text(wrap(body), "chain.xml", registry());
  CHECK_NOTHROW(engine::compile(chain));

  // Built in C++ (no loader limit): 5000 levels, the Gain's input passed down all of them. The
  // path exceeds the compiler's 4096-step limit: one message, not one per level, and no "not
  // connected" for the same cause.
  auto top = std::make_shared<engine::Diagram>("deep");
  auto& c = top->add(std::make_unique<blocks::Constant>("c", Eigen::MatrixXd::Ones(1, 1)));
  (void)c;
  engine::Diagram* level = top.get();
  std::string from = "c.out";
  for (int i = 0; i < 5000; ++i) {
    auto sub = std::make_unique<engine::Diagram>("s");
    sub->add_inport("u");
    engine::Diagram& ref = level->add_subsystem("s", std::move(sub));
    level->connect(from, "s.u");
    level = &ref;
    from = "u";
  }
  level->add(std::make_unique<blocks::Gain>("g", 1.0));
  level->connect("u", "g.in");
  const std::string m = message_of([&] { engine::compile(top); });
  CHECK(count(m, "does not resolve within 4096 steps") == 1);
  CHECK(m.find("not connected") == std::string::npos);
}

TEST_CASE("loader: non-regular, missing, empty-named and oversized diagram files") {
  TempDir dir;
  const std::string sub = (dir.path / "subdir").string();
  fs::create_directories(sub);
  CHECK(load_message(sub).find("'" + sub + "' is a directory, not a diagram file") !=
        std::string::npos);
  CHECK(load_message("/dev/zero").find("'/dev/zero' is not a regular file") != std::string::npos);
  const std::string fifo = (dir.path / "fifo.xml").string();
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(load_message(fifo).find("is not a regular file") != std::string::npos);  // never opened
  CHECK(load_message((dir.path / "none.xml").string()).find("no such file") != std::string::npos);

  // As a subsystem file: located at the <subsystem> line.
  const std::string top = dir.write("top.xml", wrap("<param name=\"z\" value=\"1\"/>\n"
                                                    "<subsystem id=\"d\" file=\"subdir\"/>\n"));
  CHECK(load_message(top).find("top.xml:3: '" + sub + "' is a directory") != std::string::npos);
  // /dev/zero is outside the tree; allowed by an include path it is still not a regular file.
  const std::string z = dir.write("z.xml", wrap("<subsystem id=\"z\" file=\"/dev/zero\"/>\n"));
  CHECK(load_message(z).find("is outside the directories") != std::string::npos);
  engine::LoadOptions dev;
  dev.include_paths = {"/dev"};
  CHECK(load_message(z, dev).find("z.xml:2: '/dev/zero' is not a regular file") !=
        std::string::npos);
  const std::string e = dir.write("e.xml", wrap("<subsystem id=\"k\" file=\"\"/>\n"));
  const std::string em = load_message(e);
  CHECK(em.find("e.xml:2: subsystem 'k': attribute 'file' is empty") != std::string::npos);
  CHECK(em.find("malformed XML") == std::string::npos);

  // Larger than kMaxFileBytes: refused from its size, before it is read.
  const std::string big = (dir.path / "big.xml").string();
  { std::ofstream(big) << "<diagram/>"; }
  fs::resize_file(big, static_cast<std::uintmax_t>(engine::kMaxFileBytes) + 1);
  CHECK(load_message(big).find("is larger than the 64 MiB a diagram file may have") !=
        std::string::npos);
}

TEST_CASE("loader: include policy: the top file's tree, include_paths, BLOCKSIM_PATH") {
  TempDir dir;
  const std::string lib_file =
      "<diagram><inport name=\"u\"/><block id=\"g\" type=\"Gain\" k=\"3\"/>"
      "<connect from=\"u\" to=\"g.in\"/><outport name=\"y\" from=\"g.out\"/>"
      "</diagram>\n";
  dir.write("lib/gain3.xml", lib_file);
  dir.write("proj/sub/inner.xml", lib_file);
  dir.write("proj/sibling.xml", lib_file);
  const std::string body =
      "<block id=\"src\" type=\"Constant\" value=\"1\"/>\n"
      "<subsystem id=\"s\" file=\"FILE\"/>\n"
      "<connect from=\"src.out\" to=\"s.u\"/>\n";
  auto top_with = [&](const std::string& file) {
    std::string b = body;
    b.replace(b.find("FILE"), 4, file);
    return dir.write("proj/top.xml", wrap(b));
  };
  engine::LoadOptions no_env;
  no_env.use_blocksim_path = false;

  // Inside the tree: siblings and subdirectories, `..` that stays inside.
  CHECK_NOTHROW(engine::load_diagram(top_with("sibling.xml"), registry(), no_env));
  CHECK_NOTHROW(engine::load_diagram(top_with("sub/../sub/inner.xml"), registry(), no_env));

  // Outside: ../lib, an absolute path, a symlink pointing out.
  const std::string m = load_message(top_with("../lib/gain3.xml"), no_env);
  CHECK(m.find("top.xml:3: subsystem file '../lib/gain3.xml' ('" +
               (dir.path / "lib/gain3.xml").string() + "') is outside the directories") !=
        std::string::npos);
  CHECK(m.find("--include-path DIR") != std::string::npos);
  CHECK(m.find("BLOCKSIM_PATH") != std::string::npos);
  CHECK(load_message(top_with("/etc/hostname"), no_env).find("is outside") != std::string::npos);
  fs::create_symlink(dir.path / "lib/gain3.xml", dir.path / "proj/link.xml");
  CHECK(load_message(top_with("link.xml"), no_env).find("is outside") != std::string::npos);

  // Allowed through include_paths: by its relative path, and found by name in the directory.
  engine::LoadOptions with_lib = no_env;
  with_lib.include_paths = {(dir.path / "lib").string()};
  CHECK_NOTHROW(engine::load_diagram(top_with("../lib/gain3.xml"), registry(), with_lib));
  CHECK_NOTHROW(engine::load_diagram(top_with("gain3.xml"), registry(), with_lib));
  with_lib.include_paths = {(dir.path / "nope").string()};
  CHECK(load_message(top_with("sibling.xml"), with_lib).find("is not a directory") !=
        std::string::npos);

  // Allowed through BLOCKSIM_PATH (colon-separated, empty entries skipped).
  const std::string env = "::" + (dir.path / "lib").string() + ":";
  REQUIRE(setenv("BLOCKSIM_PATH", env.c_str(), 1) == 0);
  CHECK_NOTHROW(engine::load_diagram(top_with("gain3.xml"), registry()));
  CHECK(load_message(top_with("gain3.xml"), no_env)
            .find("cannot open '" + (dir.path / "proj/gain3.xml").string() + "' (included from ") !=
        std::string::npos);
  unsetenv("BLOCKSIM_PATH");

  // load_diagram_text: the root is the directory of `path`.
  const std::string text = wrap("<subsystem id=\"s\" file=\"sibling.xml\"/>\n");
  CHECK_NOTHROW(
      engine::load_diagram_text(text, (dir.path / "proj/x.xml").string(), registry(), no_env));
  CHECK(message_of([&] {
          engine::load_diagram_text(text, (dir.path / "lib/x.xml").string(), registry(), no_env);
        }).find("lib/sibling.xml' (included from ") != std::string::npos);
}

TEST_CASE("closest_names: bounded work on a 1 MB name, and compile's suggestions use it") {
  const std::string huge(1 << 20, 'a');
  std::vector<std::string> candidates(200, std::string((1 << 20) - 1, 'a'));
  candidates.push_back("b");
  // No suggestion for a name longer than kSuggestMaxLength (and no quadratic table).
  CHECK(engine::closest_names(huge, candidates, 1 << 20, 3).empty());
  // Length filter: a candidate more than max_distance longer is skipped; within it, found.
  CHECK(engine::closest_names("gain", {"gian", "gainxxxxxxxxxx"}, 2) ==
        std::vector<std::string>{"gian"});
  CHECK(engine::closest_names("Gain", {"gain"}, 0) == std::vector<std::string>{"gain"});
  CHECK(engine::closest_names("abcdef", {"abcxyz"}, 2).empty());  // distance 3 > 2
  CHECK(engine::closest_names("abcdef", {"abcxyz"}, 3) == std::vector<std::string>{"abcxyz"});

  // A connect that misspells a 1 MB id: compile's "did you mean" no longer takes a minute and
  // the message does not echo the id whole.
  const std::string id(1 << 20, 'a');
  const std::string text = wrap("<block id=\"src\" type=\"Constant\" value=\"1\"/>\n<block id=\"" +
                                id + "\" type=\"Gain\" k=\"2\"/>\n<connect from=\"src.out\" to=\"" +
                                id.substr(1) + "b.in\"/>\n");
  std::shared_ptr<engine::Diagram> d = engine::load_diagram_text(text, "long.xml", registry());
  const std::string m = message_of([&] { engine::compile(d); });
  CHECK(m.find("unknown block") != std::string::npos);
  CHECK(m.size() < 16384);

  // compile's suggestions are case-insensitive now (the shared implementation).
  const std::string t2 = wrap(
      "<block id=\"src\" type=\"Constant\" value=\"1\"/>\n"
      "<block id=\"Gain1\" type=\"Gain\" k=\"2\"/>\n"
      "<connect from=\"src.out\" to=\"gain1.in\"/>\n");
  std::shared_ptr<engine::Diagram> d2 = engine::load_diagram_text(t2, "case.xml", registry());
  CHECK(message_of([&] { engine::compile(d2); }).find("did you mean 'Gain1'?") !=
        std::string::npos);
}

TEST_CASE("parameters: a chain of 20,000 evaluates (each expression defines only its names)") {
  std::string body = "<param name=\"p0\" value=\"0\"/>\n";
  const int n = 20000;
  for (int i = 1; i < n; ++i)
    body += "<param name=\"p" + std::to_string(i) + "\" value=\"p" + std::to_string(i - 1) +
            " + 1\"/>\n";
  auto d = engine::load_diagram_text(wrap(body), "chain.xml", registry());
  REQUIRE(d->params.size() == static_cast<std::size_t>(n));
  CHECK(d->params.back().value == std::to_string(n - 1));
  // Names inside numbers and function names are not taken for parameters.
  engine::ExpressionScope s;
  s.set("e5", 7.0);
  s.set("x", 2.0);
  CHECK(s.evaluate_scalar("1e5 + e5 + sin(0) + x") == doctest::Approx(100009.0));
  CHECK(s.evaluate_scalar("2.5E-1*x") == doctest::Approx(0.5));
}

TEST_CASE("messages: a string parameter used as a number names its type") {
  const std::string text = wrap(
      "<param name=\"k\" value=\"abc\" type=\"string\"/>\n"
      "<block id=\"g\" type=\"Gain\" k=\"2*k\"/>\n");
  const std::string m = message_of([&] { engine::load_diagram_text(text, "s.xml", registry()); });
  CHECK(m.find("s.xml:3: block 'g' (Gain): attribute 'k': in '2*k': parameter 'k' is a string "
               "(type=\"string\"), not a number; use it as ${k} in a text attribute") == 0);
  CHECK(m.find("unknown name") == std::string::npos);
}

TEST_CASE("messages: echoed user text is capped at 200 characters") {
  CHECK(engine::text::clip(std::string(250, 'x')) ==
        std::string(200, 'x') + "\xE2\x80\xA6 (50 more characters)");
  CHECK(engine::text::clip("short") == "short");
  // A cut never splits a UTF-8 character (ä is 2 bytes; the cut backs up before it).
  CHECK(engine::text::clip(std::string(199, 'x') + "\xC3\xA4" + "yy").substr(0, 199) ==
        std::string(199, 'x'));
  CHECK(engine::text::clip(std::string(199, 'x') + "\xC3\xA4" + "yy").find("(3 more characters)") !=
        std::string::npos);

  std::string expr;
  while (expr.size() < (1 << 20)) expr += "1+";
  const std::string text = wrap("<block id=\"g\" type=\"Gain\" k=\"" + expr + "\"/>\n");
  const std::string m = message_of([&] { engine::load_diagram_text(text, "e.xml", registry()); });
  CHECK(m.find("e.xml:2: block 'g' (Gain): attribute 'k': in '1+1+") == 0);
  CHECK(m.find("more characters)") != std::string::npos);
  CHECK(m.size() < 1000);
}

TEST_CASE("messages: a missing required attribute and a misspelt one are both reported") {
  const std::string text = wrap("<block id=\"g\" type=\"Gain\" gian=\"2\"/>\n");
  const std::string m = message_of([&] { engine::load_diagram_text(text, "g.xml", registry()); });
  CHECK(m.find("g.xml:2: block 'g' (Gain): missing required attribute 'k'") != std::string::npos);
  CHECK(m.find("g.xml:2: block 'g' (Gain): unknown attribute 'gian'") != std::string::npos);
  CHECK(m.find("did you mean 'k'?") != std::string::npos);
  CHECK(m.find("2 problems") != std::string::npos);
  // Alone, the missing attribute is still one message.
  const std::string one = message_of([&] {
    engine::load_diagram_text(wrap("<block id=\"g\" type=\"Gain\"/>\n"), "g.xml", registry());
  });
  CHECK(one.find("missing required attribute 'k'") != std::string::npos);
  CHECK(one.find("problems") == std::string::npos);
}

TEST_CASE("<log>: ${name} is substituted and a name unsafe for a CSV header is refused") {
  const std::string ok = wrap(
      "<param name=\"col\" value=\"force\" type=\"string\"/>\n"
      "<param name=\"src\" value=\"c\" type=\"string\"/>\n"
      "<block id=\"c\" type=\"Constant\" value=\"1\"/>\n"
      "<log signal=\"${src}.out\" name=\"${col}_x\"/>\n");
  auto d = engine::load_diagram_text(ok, "l.xml", registry());
  REQUIRE(d->logs().size() == 1);
  CHECK(d->logs()[0].signal == "c.out");
  CHECK(d->logs()[0].name == "force_x");

  for (const std::string& bad : {std::string("a,b"), std::string("a&quot;b"),
                                 std::string("a&#10;b"), std::string("a&#13;b")}) {
    const std::string t = wrap(
        "<block id=\"c\" type=\"Constant\" value=\"1\"/>\n"
        "<log signal=\"c.out\" name=\"" +
        bad + "\"/>\n");
    const std::string m = message_of([&] { engine::load_diagram_text(t, "l.xml", registry()); });
    CHECK_MESSAGE(m.find("l.xml:3: log name '") == 0, m);
    CHECK(m.find("CSV column name") != std::string::npos);
    CHECK(count(m, "\n") == 1);  // CR/LF shown as \r, \n: the message keeps its lines
  }
  const std::string unknown = wrap("<log signal=\"${nope}.out\"/>\n");
  CHECK(
      message_of([&] {
        engine::load_diagram_text(unknown, "l.xml", registry());
      }).find("l.xml:2: attribute 'signal' of <log>: in '${nope}.out': unknown parameter 'nope'") ==
      0);
}

TEST_CASE("text: quote, join, list, trim, is_blank, lower, format_number") {
  using namespace engine::text;
  CHECK(quote("a") == "'a'");
  CHECK(join({"a", "b"}) == "a, b");
  CHECK(join({"a", "b"}, " -> ") == "a -> b");
  std::vector<std::string> many;
  for (int i = 0; i < 25; ++i) many.push_back("n" + std::to_string(i));
  CHECK(list(many).find("n19, \xE2\x80\xA6 (5 more)") != std::string::npos);
  CHECK(list(many).find("n20") == std::string::npos);
  CHECK(trim(" \t x y \r\n") == "x y");
  CHECK(is_blank(" \n\t"));
  CHECK_FALSE(is_blank(" x"));
  CHECK(lower("GaIn") == "gain");
  CHECK(format_number(-0.0) == "0");
  CHECK(format_number(0.1) == "0.1");
  CHECK(format_number(1e-8) == "1e-8");
  CHECK(format_number(2e20) == "2e20");
  CHECK(format_number(-1.5) == "-1.5");
}
