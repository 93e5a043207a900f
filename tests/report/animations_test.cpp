// The report's animation viewers (report/animations.h): each declared <animation> of a run is
// drawn as animations/<run>/<id>.html loading the one shared three.js; one that cannot be drawn
// is a warning of its entry, never an exception, and leaves no file.

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/running/row_writer.h"
#include "report/animations.h"

namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("blocksim_animations_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// An experiment file declaring `animations` (its blocks are never run here).
std::string experiment(const fs::path& dir, const std::string& animations) {
  const fs::path p = dir / "exp.xml";
  std::ofstream(p) << "<diagram name=\"exp\" t_end=\"1\">\n"
                      "  <block id=\"c\" type=\"Constant\" value=\"1\"/>\n"
                      "  <log signal=\"c.out\" name=\"X\"/>\n"
                   << animations << "</diagram>\n";
  return p.string();
}

// A cobot at rest for t = 0, 0.5, 1 with the columns of the defaults (l for all three wheels).
engine::Log cobot_log() {
  engine::Log log;
  log.columns = {"t", "X", "Y", "theta", "l", "phi1", "phi2", "phi3"};
  for (double t : {0.0, 0.5, 1.0})
    for (double v : {t, 0.1 * t, 0.2, 0.0, 0.2, 0.3, 0.4, 0.5}) log.data.push_back(v);
  return log;
}

bool three_installed() {
  return fs::exists("/usr/share/javascript/three/three.min.js") ||
         fs::exists("/usr/share/javascript/three/build/three.min.js");
}

}  // namespace

TEST_CASE("report animations: a viewer per declared animation, loading the shared three.js") {
  if (!three_installed()) return;  // libjs-three is a build dependency (scripts/install-deps.sh)
  const fs::path out = temp_dir("ok");
  const std::string file = experiment(out, "  <animation id=\"top\" kind=\"cobot\" fps=\"10\"/>\n"
                                           "  <animation id=\"slow\" kind=\"cobot\" fps=\"4\" speed=\"0.5\"/>\n");
  REQUIRE(report::prepare_animations(out) == "");
  CHECK(fs::file_size(out / "animations" / "three.min.js") > 100000);
  const engine::Log log = cobot_log();
  const auto drawn = report::render_animations(file, "exp", &log, {}, out);
  REQUIRE(drawn.size() == 2);
  CHECK(drawn[0].id == "top");
  CHECK(drawn[0].warning == "");
  CHECK(drawn[0].rel == "animations/exp/top.html");
  // 1 s at 10 frames per simulated second: t = 0, 0.1, ..., 1; at 4 fps and half speed, 8
  // frames per simulated second: t = 0, 0.125, ..., 1.
  CHECK(drawn[0].frames == 11);
  CHECK(drawn[1].frames == 9);
  for (const char* id : {"top", "slow"}) {
    const fs::path page = out / "animations" / "exp" / (std::string(id) + ".html");
    REQUIRE(fs::exists(page));
    const std::string text = read(page);
    CHECK(text.find("<script src=\"../three.min.js\"></script>") != std::string::npos);
    CHECK(text.find("\"id\":\"" + std::string(id) + "\"") != std::string::npos);
  }
  CHECK_FALSE(fs::exists(out / "animations" / "exp" / "three.min.js"));  // shared, not copied
}

TEST_CASE("report animations: one that cannot be drawn is a warning, the others are drawn") {
  if (!three_installed()) return;
  const fs::path out = temp_dir("warn");
  const std::string file =
      experiment(out, "  <animation id=\"bad\" kind=\"cobot\" X=\"x_missing\"/>\n"
                      "  <animation id=\"good\" kind=\"cobot\"/>\n");
  REQUIRE(report::prepare_animations(out) == "");
  const engine::Log log = cobot_log();
  const auto drawn = report::render_animations(file, "exp", &log, {}, out);
  REQUIRE(drawn.size() == 2);
  CHECK(drawn[0].rel == "");
  CHECK(drawn[0].warning.find("the run logs no column 'x_missing'") != std::string::npos);
  CHECK(drawn[0].warning.find("exp.xml:4") != std::string::npos);  // located at the element
  CHECK_FALSE(fs::exists(out / "animations" / "exp" / "bad.html"));
  CHECK(drawn[1].warning == "");
  CHECK(fs::exists(out / "animations" / "exp" / "good.html"));
}

TEST_CASE("report animations: a run without rows, an unreadable diagram, no declaration") {
  const fs::path out = temp_dir("none");
  const std::string file = experiment(out, "  <animation id=\"top\" kind=\"cobot\"/>\n");
  auto drawn = report::render_animations(file, "exp", nullptr, {}, out);
  REQUIRE(drawn.size() == 1);
  CHECK(drawn[0].id == "top");
  CHECK(drawn[0].warning == "the run left no rows");
  engine::Log empty;
  empty.columns = {"t", "X"};
  drawn = report::render_animations(file, "exp", &empty, {}, out);
  REQUIRE(drawn.size() == 1);
  CHECK(drawn[0].warning == "the run left no rows");
  CHECK_FALSE(fs::exists(out / "animations" / "exp" / "top.html"));

  const engine::Log log = cobot_log();
  drawn = report::render_animations((out / "missing.xml").string(), "exp", &log, {}, out);
  REQUIRE(drawn.size() == 1);
  CHECK(drawn[0].id == "");
  CHECK(drawn[0].warning.find("animations not read: ") == 0);
  // a run that left nothing because its diagram does not load says so itself: no second warning
  CHECK(report::render_animations((out / "missing.xml").string(), "exp", nullptr, {}, out).empty());

  CHECK(report::render_animations(experiment(out, ""), "exp", &log, {}, out).empty());
  // no folder for three.js (the report folder is a file): the reason, not an exception
  CHECK(report::prepare_animations(out / "exp.xml") != "");
}
