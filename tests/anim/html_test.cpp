// The interactive viewer page (anim/html.h): the frames' JSON (primitives matched across frames,
// coordinates), the page (self-contained: no network URL; the data element cannot be ended by a
// label's text), three.js copied beside it, and the refusals. The page in a real browser is
// tests/anim/viewer_check.sh (ctest anim.viewer_chromium).
#include <doctest/doctest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "anim/animation_spec.h"
#include "anim/html.h"
#include "anim/render.h"
#include "tests/support/run_diagram.h"
#include "report/json_read.h"

namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("blocksim_html_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// A stand-in three.js installation: the writer copies whatever the files hold.
fs::path fake_three(const std::string& name, bool orbit) {
  const fs::path d = fresh_dir(name);
  spit(d / "three.min.js", "/* three.js stand-in */ var THREE = {};\n");
  if (orbit) spit(d / "examples/js/controls/OrbitControls.js", "/* OrbitControls stand-in */\n");
  return d;
}

anim::Polyline line(const std::string& role, std::vector<Eigen::Vector3d> pts, bool closed = false) {
  anim::Polyline l;
  l.role = role;
  l.points = std::move(pts);
  l.closed = closed;
  l.color = "#112233";
  return l;
}

// Two frames of a small scene: two "wheel" lines (rank 0 and 1 of their role), a closed body,
// a growing trail, one marker; the second frame drops the second wheel.
anim::Animation small_scene() {
  anim::Animation a;
  a.id = "demo";
  a.kind = "cobot";
  a.fps = 10;
  a.speed = 2;
  a.view.lo = {0, 0, 0};
  a.view.hi = {4, 2, 0};
  anim::Frame f0;
  f0.t = 0;
  f0.lines = {line("wheel", {{0, 0, 0}, {1, 0, 0}}), line("wheel", {{0, 1, 0}, {1, 1, 0}}),
              line("body", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, true), line("trail", {{0.5, 0.5, 0}})};
  f0.markers = {{Eigen::Vector3d(0.5, 0.5, 0), "#ff0000", 4, "centre"}};
  f0.labels = {{"t = 0 s", "top-left"}};
  anim::Frame f1;
  f1.t = 0.2;
  f1.lines = {line("trail", {{0.5, 0.5, 0}, {1.25, 0.75, 0}, {2.0, 1.0, 0}}),
              line("wheel", {{1, 0, 0}, {2, 0, 0}}),
              line("body", {{1, 0, 0}, {2, 0, 0}, {1, 1, 0}}, true)};
  f1.markers = {{Eigen::Vector3d(1.0 / 3.0, 0.75, 0.125), "#00ff00", 4, "centre"}};
  f1.labels = {{"t = 0.2 s", "bottom-right"}};
  a.frames = {f0, f1};
  return a;
}

const report::Json& at(const report::Json& j, const std::string& key) {
  const report::Json* v = j.get(key);
  REQUIRE_MESSAGE(v != nullptr, "missing key " << key);
  return *v;
}

// The JSON between <script type="application/json" id="blocksim-animation"> and </script>, with
// the page's "\u003c" turned back into "<".
std::string page_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"blocksim-animation\">";
  const auto b = page.find(open);
  REQUIRE(b != std::string::npos);
  const auto e = page.find("</script>", b);
  REQUIRE(e != std::string::npos);
  std::string data = page.substr(b + open.size(), e - b - open.size());
  for (std::size_t i; (i = data.find("\\u003c")) != std::string::npos;) data.replace(i, 6, "<");
  return data;
}

}  // namespace

TEST_CASE("viewer JSON: each primitive is matched by role and rank across frames") {
  const report::Json j = report::parse_json(anim::viewer_json(small_scene()));
  CHECK(at(j, "id").string == "demo");
  CHECK(at(j, "fps").number == 10);
  CHECK(at(j, "speed").number == 2);
  CHECK(at(at(j, "view"), "kind").string == "top");
  const auto& lines = at(j, "lines").array;
  REQUIRE(lines.size() == 4);  // wheel#0, wheel#1, body, trail
  CHECK(at(lines[0], "role").string == "wheel");
  CHECK(at(lines[1], "role").string == "wheel");
  CHECK(at(lines[2], "role").string == "body");
  CHECK(at(lines[3], "role").string == "trail");
  // max = the most points of that track in one frame; a closed line repeats its first point.
  CHECK(at(lines[0], "max").number == 2);
  CHECK(at(lines[2], "max").number == 4);
  CHECK(at(lines[3], "max").number == 3);
  REQUIRE(at(j, "markers").array.size() == 1);

  const auto& frames = at(j, "frames").array;
  REQUIRE(frames.size() == 2);
  CHECK(at(frames[1], "t").number == doctest::Approx(0.2).epsilon(1e-7));
  // Frame 1 lists the trail first: its entry names track 3; its one wheel is wheel#0 (track 0).
  const auto& f1 = at(frames[1], "lines").array;
  REQUIRE(f1.size() == 3);
  CHECK(f1[0].array[0].number == 3);
  CHECK(f1[1].array[0].number == 0);
  CHECK(f1[2].array[0].number == 2);
  const auto& body = f1[2].array[1].array;  // 3 points + the first again, flat x,y,z
  REQUIRE(body.size() == 12);
  CHECK(body[9].number == 1);
  CHECK(body[10].number == 0);
  CHECK(body[0].number == 1);
  CHECK(f1[2].array[2].string == "#112233");
  // Marker: [track, x, y, z, colour]; 7 significant digits (relative error 5e-7 at most).
  const auto& m = at(frames[1], "markers").array[0].array;
  REQUIRE(m.size() == 5);
  CHECK(m[1].number == doctest::Approx(1.0 / 3.0).epsilon(5e-7));
  CHECK(m[1].number != 1.0 / 3.0);  // written with 7 digits, not 17
  CHECK(m[2].number == 0.75);
  CHECK(m[3].number == 0.125);
  CHECK(m[4].string == "#00ff00");
  const auto& labels = at(frames[1], "labels").array;
  REQUIRE(labels.size() == 1);
  CHECK(labels[0].array[0].string == "bottom-right");
  CHECK(labels[0].array[1].string == "t = 0.2 s");
}

TEST_CASE("viewer page: self-contained, the frames inline, three.js copied beside it") {
  const fs::path three = fake_three("three_full", true);
  const fs::path out = fresh_dir("page") / "demo.html";
  const anim::Animation a = small_scene();
  anim::write_viewer(a, out, {three});
  REQUIRE(fs::is_regular_file(out));
  CHECK(slurp(out.parent_path() / "three.min.js") == slurp(three / "three.min.js"));
  CHECK(slurp(out.parent_path() / "OrbitControls.js") ==
        slurp(three / "examples/js/controls/OrbitControls.js"));
  const std::string page = slurp(out);
  CHECK(page.find("<script src=\"three.min.js\"></script>") != std::string::npos);
  CHECK(page.find("<script src=\"OrbitControls.js\"></script>") != std::string::npos);
  // Nothing is fetched from the network at view time.
  for (const char* url : {"http:", "https:", "src=\"//", "href=\"//", "cdn"})
    CHECK_MESSAGE(page.find(url) == std::string::npos, "the page names " << url);
  CHECK(page_data(page) == anim::viewer_json(a));
  // No temporary file is left beside the page.
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    CHECK_MESSAGE(e.path().extension() != ".part", e.path());
}

TEST_CASE("viewer page: without OrbitControls.js the page does not load it") {
  const fs::path three = fake_three("three_bare", false);
  const fs::path out = fresh_dir("bare") / "demo.html";
  anim::write_viewer(small_scene(), out, {three});
  CHECK(!fs::exists(out.parent_path() / "OrbitControls.js"));
  CHECK(slurp(out).find("OrbitControls.js") == std::string::npos);
  CHECK(slurp(out).find("<script src=\"three.min.js\"></script>") != std::string::npos);
}

TEST_CASE("viewer page: a label's text cannot end the data element") {
  anim::Animation a = small_scene();
  a.frames[0].labels[0].text = "</script><script>alert(1)</script> & <b>";
  a.id = "a<b>&\"c";
  const std::string page = anim::viewer_html(a, false);
  CHECK(page.find("alert(1)</script>") == std::string::npos);
  CHECK(page.find("<b>") == std::string::npos);
  CHECK(page.find("<title>a&lt;b&gt;&amp;&quot;c</title>") != std::string::npos);
  const report::Json j = report::parse_json(page_data(page));
  CHECK(at(at(j, "frames").array[0], "labels").array[0].array[1].string ==
        "</script><script>alert(1)</script> & <b>");
}

TEST_CASE("viewer page: three.js not installed is a clear error, and nothing is written") {
  const fs::path empty = fresh_dir("no_three");
  const fs::path out = fresh_dir("no_three_out") / "demo.html";
  try {
    anim::write_viewer(small_scene(), out, {empty});
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    CHECK(msg.find("libjs-three") != std::string::npos);
    CHECK(msg.find(empty.string()) != std::string::npos);
  }
  CHECK(fs::is_empty(out.parent_path()));
}

TEST_CASE("viewer page: an animation it cannot show is refused before anything is written") {
  const fs::path three = fake_three("three_refuse", true);
  const fs::path dir = fresh_dir("refused");
  auto refused = [&](const anim::Animation& a, const std::string& expected) {
    try {
      anim::write_viewer(a, dir / "x.html", {three});
      FAIL("no error for: " << expected);
    } catch (const std::invalid_argument& e) {
      CHECK_MESSAGE(std::string(e.what()).find(expected) != std::string::npos, e.what());
    }
    CHECK(fs::is_empty(dir));
  };
  anim::Animation a = small_scene();
  a.fps = 0;
  refused(a, "animation 'demo': fps must be positive, got 0");
  a = small_scene();
  a.speed = -1;
  refused(a, "animation 'demo': speed must be positive, got -1");
  a = small_scene();
  a.frames.clear();
  refused(a, "animation 'demo' has no frames");
  a = small_scene();
  a.frames[1].lines[2].points[1].y() = std::nan("");
  refused(a, "animation 'demo': frame 1 (t = 0.2 s): line 'body' has a point that is not finite");
  a = small_scene();
  a.frames[1].markers[0].p.z() = INFINITY;
  refused(a, "frame 1 (t = 0.2 s): marker 'centre' has a point that is not finite");
}

TEST_CASE("viewer page: with Debian's libjs-three, its files are copied as they are") {
  const fs::path debian = "/usr/share/javascript/three";
  if (!fs::is_regular_file(debian / "three.min.js")) {
    MESSAGE("libjs-three not installed (scripts/install-deps.sh): skipped");
    return;
  }
  const fs::path out = fresh_dir("debian") / "demo.html";
  anim::write_viewer(small_scene(), out);
  CHECK(slurp(out.parent_path() / "three.min.js") == slurp(debian / "three.min.js"));
  const fs::path orbit = debian / "examples/js/controls/OrbitControls.js";
  CHECK(fs::exists(out.parent_path() / "OrbitControls.js") == fs::is_regular_file(orbit));
}

TEST_CASE("standalone viewer page: three.js inside the page, a '</' in a script cannot end it") {
  const fs::path three = fresh_dir("standalone_three");
  spit(three / "three.min.js", "var THREE = {s: \"</script><b>\"};\n");
  spit(three / "examples/js/controls/OrbitControls.js", "/* orbit */ THREE.OrbitControls = 1;\n");
  const std::string page = anim::standalone_viewer_html(small_scene(), {.three_dir = three});
  CHECK(page.find("src=\"three.min.js\"") == std::string::npos);
  CHECK(page.find("src=\"OrbitControls.js\"") == std::string::npos);
  CHECK(page.find("var THREE = {s: \"<\\/script><b>\"};") != std::string::npos);
  CHECK(page.find("/* orbit */ THREE.OrbitControls = 1;") != std::string::npos);
  // Only the page's own elements close a script: the stand-in's "</script>" was escaped.
  std::size_t closers = 0;
  for (std::size_t p = page.find("</script>"); p != std::string::npos; p = page.find("</script>", p + 1))
    ++closers;
  std::size_t openers = 0;
  for (std::size_t p = page.find("<script"); p != std::string::npos; p = page.find("<script", p + 1))
    ++openers;
  CHECK(closers == openers);
  CHECK_THROWS_WITH_AS(anim::standalone_viewer_html(small_scene(), {.three_dir = fresh_dir("none")}),
                       doctest::Contains("libjs-three"), std::runtime_error);
}

namespace {

// The frames of an animation, one at a time; sets `stop` once frame `stop_after` is made.
class StoppingFrames final : public anim::FrameSource {
 public:
  StoppingFrames(const anim::Animation& a, std::atomic<bool>& stop, std::size_t stop_after)
      : a_(a), stop_(stop), stop_after_(stop_after) {}
  std::size_t size() const override { return a_.frames.size(); }
  void frame(std::size_t k, anim::Frame& out) override {
    out = a_.frames.at(k);
    if (made++ == stop_after_) stop_.store(true);
  }
  std::size_t made = 0;

 private:
  const anim::Animation& a_;
  std::atomic<bool>& stop_;
  std::size_t stop_after_;
};

// A scene of `n` frames with a static grid line and a trail written once, revealed a point more
// every frame.
anim::Animation trail_scene(int n) {
  anim::Animation a;
  a.id = "trail";
  a.kind = "arm";
  a.fps = 10;
  a.view.kind = anim::ViewKind::kPerspective;
  a.view.hi = {4, 4, 1};
  a.static_lines = {line("grid", {{0, 0, 0}, {4, 0, 0}})};
  a.static_lines[0].color = "#d0d0d0";
  anim::Polyline trail = line("trail", {});
  for (int k = 0; k < n; ++k) trail.points.emplace_back(0.1 * k, 1, 0.5);
  a.paths = {trail};
  for (int k = 0; k < n; ++k) {
    anim::Frame f;
    f.t = 0.1 * k;
    f.reveals = {{0, 0, static_cast<std::size_t>(k), Eigen::Vector3d(0.1 * k, 1, 0.5)}};
    f.markers = {{Eigen::Vector3d(0.1 * k, 1, 0.5), "#ff7f0e", 5, "tcp"}};
    a.frames.push_back(std::move(f));
  }
  return a;
}

}  // namespace

TEST_CASE("viewer JSON: static lines and paths written once, a frame gives the reveal count") {
  const report::Json j = report::parse_json(anim::viewer_json(trail_scene(4)));
  const auto& st = at(j, "static").array;
  REQUIRE(st.size() == 1);
  CHECK(at(st[0], "role").string == "grid");
  CHECK(at(st[0], "color").string == "#d0d0d0");
  CHECK(at(st[0], "points").array.size() == 6);
  const auto& paths = at(j, "paths").array;
  REQUIRE(paths.size() == 1);
  CHECK(at(paths[0], "role").string == "trail");
  CHECK(at(paths[0], "points").array.size() == 12);  // 4 points, x y z
  CHECK(at(j, "lines").array.empty());  // no line of its own in any frame
  const auto& frames = at(j, "frames").array;
  REQUIRE(frames.size() == 4);
  const auto& r = at(frames[3], "paths").array;
  REQUIRE(r.size() == 1);
  REQUIRE(r[0].array.size() == 6);  // [path, first, count, head x, y, z]
  CHECK(r[0].array[0].number == 0);
  CHECK(r[0].array[1].number == 0);
  CHECK(r[0].array[2].number == 3);
  CHECK(r[0].array[3].number == doctest::Approx(0.3).epsilon(5e-7));
  CHECK(r[0].array[5].number == 0.5);
  // a reveal past the path's end is refused
  anim::Animation bad = trail_scene(4);
  bad.frames[2].reveals[0].count = 5;
  CHECK_THROWS_AS(anim::viewer_json(bad), std::invalid_argument);
}

// The arm page of E-2.6 repeated the whole trail so far in every frame (3.4 MB); written once
// with reveal counts it is a fraction. The limit: under 1 MB (the page without the trail
// repeated is about 0.4 MB).
TEST_CASE("viewer page: the arm page of E-2.6 is under 1 MB") {
  const auto run = tests::run_file("diagrams/arm/exp_2_6_joint_quintic.xml");
  engine::ExtraElement e;
  e.tag = "animation";
  e.attributes = {{"id", "anim_2_6"}, {"kind", "arm"}};
  const auto r = anim::resolve(anim::parse_animation(e), run.result.log.columns, run.diagram.get());
  const anim::Animation a = anim::build_animation(r, run.result.log);
  const std::string json = anim::viewer_json(a);
  // The same frames with every line in every frame (static lines and trails so far repeated),
  // as the page was written before.
  anim::Animation flat = a;
  flat.static_lines.clear();
  flat.paths.clear();
  for (auto& f : flat.frames) f = anim::flattened(a, f);
  const std::size_t repeated = anim::viewer_json(flat).size();
  MESSAGE("E-2.6 viewer JSON: " << json.size() << " bytes; every line in every frame: " << repeated);
  CHECK(json.size() < 1000000);
  CHECK(repeated > 3000000);
  if (const char* keep = std::getenv("BLOCKSIM_ANIM_TEST_KEEP"))  // for a look at it
    anim::render(r, run.result.log, fs::path(keep) / "anim_2_6.html");
}

TEST_CASE("viewer page: a stop flag set after 3 frames: Interrupted, nothing written") {
  const fs::path three = fake_three("three_stop", true);
  const fs::path out = fresh_dir("stop") / "page.html";
  spit(out, "older");
  const anim::Animation a = trail_scene(20);
  std::atomic<bool> stop{false};
  StoppingFrames frames(a, stop, 2);
  CHECK_THROWS_AS(anim::write_viewer(a, frames, out, {three}, &stop), anim::Interrupted);
  CHECK(frames.made == 3);
  CHECK(slurp(out) == "older");
  CHECK_FALSE(fs::exists(out.parent_path() / "three.min.js"));
  std::atomic<bool> stop2{false};
  StoppingFrames frames2(a, stop2, 2);
  CHECK_THROWS_AS(anim::standalone_viewer_html(a, frames2, {three}, &stop2), anim::Interrupted);
}

TEST_CASE("viewer page: larger than ViewerOptions::max_bytes is refused with the speed that fits") {
  const fs::path three = fake_three("three_limit", true);
  const fs::path out = fresh_dir("limit") / "page.html";
  const anim::Animation a = trail_scene(200);
  anim::ViewerOptions small{three};
  small.max_bytes = 8000;
  try {
    anim::StoredFrames frames(a.frames);
    anim::write_viewer(a, frames, out, small);
    FAIL("no error");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    CHECK_MESSAGE(msg.find("animation 'trail': the viewer page of its 200 frames would be larger than") !=
                      std::string::npos, msg);
    CHECK_MESSAGE(msg.find("speed=\"") != std::string::npos, msg);
    // the speed named fits: the same scene with every k-th frame (k = that speed) is small enough
    const auto q = msg.find("speed=\"") + 7;
    const double speed = std::stod(msg.substr(q));
    CHECK(speed > 1);
    anim::Animation fewer = a;
    fewer.frames.clear();
    for (double k = 0; k < a.frames.size(); k += speed) fewer.frames.push_back(a.frames[static_cast<std::size_t>(k)]);
    CHECK(anim::viewer_json(fewer).size() <= small.max_bytes);
  }
  CHECK_FALSE(fs::exists(out));
  anim::StoredFrames frames(a.frames);
  anim::write_viewer(a, frames, out, {three});  // the default limit: fine
  CHECK(fs::exists(out));
}
