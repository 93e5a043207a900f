// Tests of anim/: the <animation> format (parse_animation, resolve), the frame times, and the
// geometry of the scenes checked against real experiment runs: wheel i's contact point is the
// logged (x_i, y_i) (or r_i) at every row, the arm's TCP is FK(q) = the logged p.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>

#include "anim/animation_spec.h"
#include "anim/arm_scene.h"
#include "anim/cobot_scene.h"
#include "anim/raster.h"
#include "anim/render.h"
#include "engine/compiling/compile.h"
#include "engine/loading/xml_loader.h"
#include "engine/output/output.h"
#include "engine/running/row_writer.h"
#include "tests/support/run_diagram.h"

namespace {

using engine::DiagramError;

#define CHECK_CONTAINS(text, part)                                  \
  do {                                                              \
    const std::string text_ = (text);                               \
    CHECK_MESSAGE(text_.find(part) != std::string::npos, text_);    \
  } while (false)

engine::ExtraElement element(std::vector<std::pair<std::string, std::string>> attrs) {
  engine::ExtraElement e;
  e.tag = "animation";
  e.attributes = std::move(attrs);
  e.loc = {"exp.xml", 7, 3};
  return e;
}

// The DiagramError message of parsing and resolving `attrs` against `columns`, or "(no error)".
std::string error_of(std::vector<std::pair<std::string, std::string>> attrs,
                     const std::vector<std::string>& columns = {"t"},
                     const engine::Diagram* d = nullptr) {
  try {
    anim::resolve(anim::parse_animation(element(std::move(attrs))), columns, d);
  } catch (const DiagramError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::vector<std::string> kCobotColumns = {
    "t", "s", "X", "Y", "theta", "l1", "l2", "l3", "phi1", "phi2", "phi3"};

// The run's CSV as `blocksim run` writes it (engine::csv_text: shortest round-trip numbers),
// read back: the scenes and the checks below read what a CSV file holds.
engine::Log csv_of(const engine::Log& run) {
  const std::string text = engine::csv_text(run);
  engine::Log log;
  std::size_t pos = text.find('\n');
  REQUIRE(pos != std::string::npos);
  std::string header = text.substr(0, pos);
  for (std::size_t a = 0;;) {
    const std::size_t b = header.find(',', a);
    log.columns.push_back(header.substr(a, b == std::string::npos ? b : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  const char* p = text.c_str() + pos + 1;
  const char* end = text.c_str() + text.size();
  while (p < end) {
    char* next = nullptr;
    log.data.push_back(std::strtod(p, &next));
    REQUIRE(next != p);
    p = next + 1;  // past ',' or '\n'
  }
  REQUIRE(log.data.size() == run.data.size());
  return log;
}

const anim::Marker* marker(const anim::Frame& f, const std::string& role) {
  for (const auto& m : f.markers)
    if (m.role == role) return &m;
  return nullptr;
}

const anim::Polyline* line(const anim::Frame& f, const std::string& role) {
  for (const auto& l : f.lines)
    if (l.role == role) return &l;
  return nullptr;
}

}  // namespace

TEST_CASE("parse_animation: attributes, defaults and every malformed value located") {
  const auto s = anim::parse_animation(element({{"id", "a"}, {"kind", "cobot"}}));
  CHECK(s.fps == 30);
  CHECK(s.speed == 1);
  CHECK(!s.trail);
  CHECK(s.width == 1280);
  CHECK(s.height == 720);
  const auto t = anim::parse_animation(element(
      {{"id", "b"}, {"kind", "arm"}, {"fps", "25"}, {"speed", "0.5"}, {"trail", "2"},
       {"size", "640x360"}, {"q", "q_meas"}}));
  CHECK(t.fps == 25);
  CHECK(t.speed == 0.5);
  CHECK(t.trail == 2.0);
  CHECK(t.width == 640);
  CHECK(t.height == 360);
  CHECK(t.entry("q") == "q_meas");

  const std::vector<std::pair<std::vector<std::pair<std::string, std::string>>, std::string>>
      bad = {
          {{{"id", "a"}, {"kind", "cobot"}, {"fps", "0"}},
           "exp.xml:7:3: animation 'a' (cobot): fps must be a number > 0, found '0'"},
          {{{"id", "a"}, {"kind", "cobot"}, {"fps", "-30"}}, "fps must be a number > 0"},
          {{{"id", "a"}, {"kind", "cobot"}, {"speed", "0"}}, "speed must be a number > 0"},
          {{{"id", "a"}, {"kind", "cobot"}, {"speed", "fast"}}, "speed must be a number > 0"},
          {{{"id", "a"}, {"kind", "cobot"}, {"trail", "0"}}, "trail must be a number > 0"},
          {{{"id", "a"}, {"kind", "cobot"}, {"size", "10x10"}}, "size must be \"WxH\""},
          {{{"kind", "cobot"}}, "attribute 'id' is required"},
          {{{"id", "a b"}, {"kind", "cobot"}}, "may hold only letters"},
          {{{"id", "a"}}, "attribute 'kind' is required"},
          {{{"id", "a"}, {"kind", "robot"}}, "kind 'robot' is not one of cobot, arm"},
          {{{"id", "a"}, {"kind", "cobot"}, {"fsp", "30"}},
           "unknown attribute 'fsp'; did you mean 'fps'"},
          {{{"id", "a"}, {"kind", "cobot"}, {"chain", "fk"}}, "unknown attribute 'chain'"},
      };
  for (const auto& [attrs, want] : bad) {
    CAPTURE(want);
    CHECK_THROWS_WITH_AS(anim::parse_animation(element(attrs)), doctest::Contains(want.c_str()),
                         DiagramError);
  }
}

TEST_CASE("resolve: cobot defaults follow the logged columns, an unlogged column is named") {
  const auto r = anim::resolve(anim::parse_animation(element({{"id", "a"}, {"kind", "cobot"}})),
                               kCobotColumns, nullptr);
  REQUIRE(r.cobot);
  CHECK(r.cobot->l[1].text == "l2");
  CHECK(r.cobot->phi[2].text == "phi3");
  CHECK(r.cobot->alpha[0].column == -1);
  CHECK(r.cobot->alpha[0].constant == doctest::Approx(-std::numbers::pi / 6).epsilon(1e-15));
  CHECK(r.cobot->alpha[2].constant == doctest::Approx(7 * std::numbers::pi / 6).epsilon(1e-15));
  REQUIRE(r.cobot->s);
  CHECK(r.cobot->s->text == "s");
  CHECK(r.cobot->reference);  // no X_ref: the kinematic experiments' reference is X, Y, theta
  CHECK(r.cobot->X_ref.text == "X");

  // chapter 7 names: one size l, world steering angles, the reference pose
  const std::vector<std::string> ch7 = {"t",  "s_hat", "X", "Y", "theta", "X_ref", "Y_ref",
                                        "theta_ref", "l", "l_ref", "phi1", "phi1_world",
                                        "phi2", "phi2_world", "phi3", "phi3_world"};
  const auto r7 = anim::resolve(anim::parse_animation(element({{"id", "a"}, {"kind", "cobot"}})),
                                ch7, nullptr);
  CHECK(r7.cobot->l[0].text == "l");
  CHECK(r7.cobot->phi[0].text == "phi1_world");
  CHECK(r7.cobot->s->text == "s_hat");
  CHECK(r7.cobot->X_ref.text == "X_ref");
  CHECK(r7.cobot->l_ref[2].text == "l_ref");

  CHECK_CONTAINS(error_of({{"id", "a"}, {"kind", "cobot"}, {"phi", "phi1 phi2 phi4"}}, kCobotColumns),
               "exp.xml:7:3: animation 'a' (cobot): attribute 'phi': the run logs "
                          "no column 'phi4'; did you mean 'phi1'");
  CHECK_CONTAINS(error_of({{"id", "a"}, {"kind", "cobot"}, {"l", "l1 l2"}}, kCobotColumns),
               "attribute 'l' has 2 entries, expected 3 (or one for all)");
  CHECK_CONTAINS(error_of({{"id", "a"}, {"kind", "cobot"}}, {"t", "X", "Y", "theta"}),
               "the run logs no column 'l'");
  CHECK_CONTAINS(error_of({{"id", "a"}, {"kind", "cobot"}, {"reference", "X_ref Y_ref"}}, kCobotColumns),
               "attribute 'reference' is \"X Y theta\"");
  CHECK(error_of({{"id", "a"}, {"kind", "cobot"}, {"reference", "none"}, {"l", "0.2"},
                  {"alpha", "0 2*pi/3 4*pi/3"}},
                 kCobotColumns) == "(no error)");
}

TEST_CASE("resolve: an arm animation needs a DhChain and the joint angles") {
  const std::string xml =
      "<diagram t_end='1' output_step='0.5'>\n"
      "  <block id='q' type='Constant' value='[0.1 -0.2]'/>\n"
      "  <block id='fk' type='DhChain' dh='[0.5 0 0 0 1; 0.4 0 0 0 1]'/>\n"
      "  <connect from='q.out' to='fk.q'/>\n"
      "  <log signal='fk.p' name='p'/>\n"
      "  <animation id='arm' kind='arm'/>\n"
      "</diagram>\n";
  engine::LoadOptions lo;
  lo.extra_tags = {"animation"};
  const std::shared_ptr<const engine::Diagram> d =
      engine::load_diagram_text(xml, "arm.xml", tests::registry(), lo);
  const auto cd = engine::compile(d);
  const auto columns = engine::log_columns(*cd);
  CHECK_THROWS_WITH_AS(anim::check_animations(*d, columns),
                       doctest::Contains("arm.xml:6: animation 'arm' (arm): the run logs no "
                                         "joint angles (no column 'q[1]')"),
                       DiagramError);
  auto with_q = columns;
  with_q.insert(with_q.end(), {"q[1]", "q[2]"});
  const auto r = anim::check_animations(*d, with_q);
  REQUIRE(r.size() == 1);
  REQUIRE(r[0].arm);
  CHECK(r[0].arm->chain == "fk");
  CHECK(r[0].arm->q.size() == 2);
  CHECK(r[0].arm->tcp);
  CHECK(!r[0].arm->planned);
  CHECK_CONTAINS(error_of({{"id", "a"}, {"kind", "arm"}, {"chain", "kf"}}, with_q, d.get()),
               "attribute 'chain': no DhChain 'kf' in the diagram; did you mean 'fk'");
  CHECK_CONTAINS(error_of({{"id", "a"}, {"kind", "arm"}}, with_q, nullptr),
               "the diagram has no DhChain block");
  CHECK_CONTAINS(error_of({{"id", "a"}, {"kind", "arm"}, {"q", "qq"}}, with_q, d.get()),
               "the run logs no column 'qq[1]'");
}

TEST_CASE("frame_times: t_k = k speed / fps, k = 0 .. floor(duration fps / speed)") {
  CHECK(anim::frame_times(0, 10, 30, 1).size() == 301);  // 10 s at 30 fps: 300 intervals
  CHECK(anim::frame_times(0, 2, 30, 0.5).size() == 121);
  CHECK(anim::frame_times(0, 2, 30, 4).size() == 16);    // floor(15) + 1
  CHECK(anim::frame_times(0, 1, 7, 1).size() == 8);
  const auto t = anim::frame_times(1, 2, 4, 1);
  REQUIRE(t.size() == 5);
  CHECK(t[1] == 1.25);
  CHECK(t[4] == 2.0);
  CHECK(anim::frame_times(0, 0.99, 1, 1).size() == 1);
}

TEST_CASE("Sampler: values interpolated linearly between rows, clamped at the ends") {
  engine::Log log;
  log.columns = {"t", "x"};
  log.data = {0, 1, 1, 3, 2, 7};
  anim::Value x;
  x.column = 1;
  anim::Sampler at(log);
  at.seek(0.25);
  CHECK(at(x) == doctest::Approx(1.5));
  at.seek(1.5);
  CHECK(at(x) == doctest::Approx(5));
  at.seek(0.5);  // backwards
  CHECK(at(x) == doctest::Approx(2));
  at.seek(9);
  CHECK(at(x) == 7);
  at.seek(-1);
  CHECK(at(x) == 1);
}

// Tolerance: the CSV prints every double in its shortest round-trip form, so it adds no
// rounding; the tolerance is the kinematics' own agreement: E-5.3's integrated wheel paths match the
// reference wheel positions L_i(R, E_i) to ~1e-11 m (the experiment file's comment; RK4 at
// 1 ms), l_i is |r_i - [X, Y]| of the integrated path, and E_i[2] is the reference module angle.
// 1e-9 m is 100 times that and a thousandth of a pixel at any sensible zoom.
TEST_CASE("cobot: wheel i's contact point is the logged (x_i, y_i) at every row of E-5.3") {
  const auto run = tests::run_file("diagrams/cobot/exp_5_3_line_free_resize.xml");
  const engine::Log log = csv_of(run.result.log);
  const auto r = anim::resolve(
      anim::parse_animation(element({{"id", "a"}, {"kind", "cobot"}, {"fps", "100"}})),
      log.columns, run.diagram.get());
  REQUIRE(r.cobot);
  CHECK(r.cobot->l[0].text == "E1[1]");
  CHECK(r.cobot->alpha[0].text == "E1[2]");
  CHECK(r.cobot->phi[0].text == "phi1");
  REQUIRE(log.rows() > 100);
  double worst = 0;
  for (long long row = 0; row < log.rows(); ++row) {
    anim::Sampler at(log);
    at.seek(log.at(row, 0));
    const auto c = anim::wheel_contacts(*r.cobot, at);
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      const Eigen::Vector2d csv(log.at(row, log.find("x" + n)), log.at(row, log.find("y" + n)));
      worst = std::max(worst, (c[i] - csv).norm());
    }
  }
  CHECK(worst < 1e-9);

  // The frames draw those points: at fps 100 the frame times are the rows' (output_step 0.01).
  const anim::Animation a = anim::cobot_animation(r, log);
  CHECK(a.frames.size() == anim::frame_times(0, log.at(log.rows() - 1, 0), 100, 1).size());
  for (std::size_t k = 0; k < a.frames.size(); k += 10) {
    const anim::Frame f = anim::flattened(a, a.frames[k]);
    const long long row = static_cast<long long>(k);
    REQUIRE(std::abs(log.at(row, 0) - f.t) < 1e-9);
    const anim::Polyline* body = line(f, "body");
    REQUIRE(body);
    CHECK(body->closed);
    REQUIRE(body->points.size() == 3);
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      const Eigen::Vector3d csv(log.at(row, log.find("x" + n)), log.at(row, log.find("y" + n)), 0);
      const anim::Marker* m = marker(f, "contact_" + n);
      REQUIRE(m);
      CHECK((m->p - csv).norm() < 1e-9);
      CHECK((body->points[i] - csv).norm() < 1e-9);
      const anim::Polyline* w = line(f, "wheel_" + n);
      REQUIRE(w);
      REQUIRE(w->points.size() == 2);
      // the wheel segment lies along phi_i, centred on the contact point
      const double phi = log.at(row, log.find("phi" + n));
      const Eigen::Vector3d d = w->points[1] - w->points[0];
      CHECK(d.norm() == doctest::Approx(anim::kWheelLength));
      CHECK(std::atan2(d.y(), d.x()) == doctest::Approx(std::remainder(phi, 2 * std::numbers::pi)));
      CHECK(((w->points[0] + w->points[1]) / 2 - csv).norm() < 1e-9);
    }
    const anim::Marker* centre = marker(f, "centre");
    REQUIRE(centre);
    CHECK(centre->p.x() == doctest::Approx(log.at(row, log.find("X"))));
    REQUIRE(line(f, "path"));
    REQUIRE(line(f, "reference"));
    REQUIRE(line(f, "ghost"));
    REQUIRE(f.labels.size() == 1);
    CHECK(f.labels[0].text.rfind("t = ", 0) == 0);
  }
  CHECK(a.view.kind == anim::ViewKind::kTop);
  CHECK(a.view.lo.x() < a.view.hi.x());
}

// Chapter 7: the plant's wheel positions r_i (CobotPlant's operator at the actual pose and
// size) against the contact point from X, Y, theta, the shared size l and the module angles
// of closed_loop_7_3.xml (the prototype's -pi/6, pi/2, 7 pi/6, the defaults): the same
// formula evaluated twice, so the agreement is rounding, 1e-12 m.
TEST_CASE("cobot: wheel i's contact point is the logged r_i at every row of E-7.3L") {
  const auto run = tests::run_file("diagrams/cobot/exp_7_3_line.xml");
  const engine::Log log = csv_of(run.result.log);
  const auto r = anim::resolve(
      anim::parse_animation(element({{"id", "a"}, {"kind", "cobot"}, {"trail", "1"}})),
      log.columns, run.diagram.get());
  REQUIRE(r.cobot);
  CHECK(r.cobot->l[0].text == "l");
  CHECK(r.cobot->phi[0].text == "phi1_world");
  double worst = 0;
  for (long long row = 0; row < log.rows(); ++row) {
    anim::Sampler at(log);
    at.seek(log.at(row, 0));
    const auto c = anim::wheel_contacts(*r.cobot, at);
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      const Eigen::Vector2d csv(log.at(row, log.find("r" + n + "[1]")),
                                log.at(row, log.find("r" + n + "[2]")));
      worst = std::max(worst, (c[i] - csv).norm());
    }
  }
  CHECK(worst < 1e-12);
  const anim::Animation a = anim::cobot_animation(r, log);
  REQUIRE(!a.frames.empty());
  // the trail keeps one second of the centre's path: 100 rows at output_step 0.01, plus now
  const anim::Frame last = anim::flattened(a, a.frames.back());
  const anim::Polyline* path = line(last, "path");
  REQUIRE(path);
  CHECK(path->points.size() <= 102);
  CHECK(path->points.size() >= 100);
  const anim::Frame first = anim::flattened(a, a.frames.front());
  const anim::Polyline* ghost = line(first, "ghost");
  REQUIRE(ghost);
  // the ghost is the reference configuration: X_ref, Y_ref, theta_ref, l_ref
  const Eigen::Vector2d g = anim::wheel_contact(log.at(0, log.find("X_ref")),
                                                log.at(0, log.find("Y_ref")),
                                                log.at(0, log.find("theta_ref")),
                                                log.at(0, log.find("l_ref")), -std::numbers::pi / 6);
  CHECK((ghost->points[0].head<2>() - g).norm() < 1e-12);
}

// Tolerance: fk.p is DhChain's output, blocks::arm::forward of the same q, so FK(q) of the
// logged q is the logged p up to rounding; 1e-12 m.
TEST_CASE("arm: the TCP is FK(q) of the logged joint angles = the logged p (E-2.6)") {
  const auto run = tests::run_file("diagrams/arm/exp_2_6_joint_quintic.xml");
  const engine::Log log = csv_of(run.result.log);
  const auto r = anim::resolve(
      anim::parse_animation(element({{"id", "a"}, {"kind", "arm"}, {"fps", "100"}})),
      log.columns, run.diagram.get());
  REQUIRE(r.arm);
  CHECK(r.arm->chain == "fk");
  REQUIRE(r.arm->table.size() == 6);
  REQUIRE(r.arm->tcp);
  REQUIRE(r.arm->planned);
  double worst = 0;
  for (long long row = 0; row < log.rows(); ++row) {
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j) q[j] = log.at(row, log.find("q[" + std::to_string(j + 1) + "]"));
    const Eigen::Vector3d tcp = anim::joint_positions(r.arm->table, q).back();
    const Eigen::Vector3d p(log.at(row, log.find("p[1]")), log.at(row, log.find("p[2]")),
                            log.at(row, log.find("p[3]")));
    worst = std::max(worst, (tcp - p).norm());
  }
  CHECK(worst < 1e-12);

  const anim::Animation a = anim::arm_animation(r, log);
  CHECK(a.view.kind == anim::ViewKind::kPerspective);
  REQUIRE(a.frames.size() == anim::frame_times(0, log.at(log.rows() - 1, 0), 100, 1).size());
  for (std::size_t k = 0; k < a.frames.size(); k += 25) {
    const anim::Frame f = anim::flattened(a, a.frames[k]);
    const long long row = static_cast<long long>(k);
    REQUIRE(std::abs(log.at(row, 0) - f.t) < 1e-9);
    const anim::Marker* tcp = marker(f, "tcp");
    REQUIRE(tcp);
    const Eigen::Vector3d p(log.at(row, log.find("p[1]")), log.at(row, log.find("p[2]")),
                            log.at(row, log.find("p[3]")));
    CHECK((tcp->p - p).norm() < 1e-12);
    const anim::Polyline* last = line(f, "link_6");
    REQUIRE(last);
    CHECK((last->points[1] - p).norm() < 1e-12);
    const anim::Polyline* first = line(f, "link_1");
    REQUIRE(first);
    CHECK(first->points[0].norm() == 0);  // from the base
    CHECK(line(f, "base_x"));
    CHECK(line(f, "grid"));
    CHECK(line(f, "trail"));
    CHECK(line(f, "planned"));
  }
}

namespace {

// Two frames hold the same primitives (roles, points, colours, labels, reveals) exactly.
void check_same_frame(const anim::Frame& a, const anim::Frame& b) {
  CHECK(a.t == b.t);
  REQUIRE(a.lines.size() == b.lines.size());
  for (std::size_t i = 0; i < a.lines.size(); ++i) {
    CHECK(a.lines[i].role == b.lines[i].role);
    CHECK(a.lines[i].color == b.lines[i].color);
    CHECK(a.lines[i].closed == b.lines[i].closed);
    CHECK(a.lines[i].dashed == b.lines[i].dashed);
    REQUIRE(a.lines[i].points.size() == b.lines[i].points.size());
    for (std::size_t j = 0; j < a.lines[i].points.size(); ++j)
      CHECK(a.lines[i].points[j] == b.lines[i].points[j]);
  }
  REQUIRE(a.markers.size() == b.markers.size());
  for (std::size_t i = 0; i < a.markers.size(); ++i) {
    CHECK(a.markers[i].role == b.markers[i].role);
    CHECK(a.markers[i].p == b.markers[i].p);
  }
  REQUIRE(a.labels.size() == b.labels.size());
  for (std::size_t i = 0; i < a.labels.size(); ++i) CHECK(a.labels[i].text == b.labels[i].text);
  REQUIRE(a.reveals.size() == b.reveals.size());
  for (std::size_t i = 0; i < a.reveals.size(); ++i) {
    CHECK(a.reveals[i].first == b.reveals[i].first);
    CHECK(a.reveals[i].count == b.reveals[i].count);
    CHECK(a.reveals[i].head == b.reveals[i].head);
  }
}

// The most points of a line in any frame.
std::size_t longest_frame_line(const anim::Animation& a) {
  std::size_t most = 0;
  for (const auto& f : a.frames)
    for (const auto& l : f.lines) most = std::max(most, l.points.size());
  return most;
}

}  // namespace

// Frames on demand: what does not move and the whole paths are in the header, once; a frame
// holds only what moves (a few points a line), so the frames' memory does not grow with the
// run's length; a frame made into a Frame that held another one equals a fresh one.
TEST_CASE("cobot and arm: the reference and the trail are in the header once, a frame holds what moves") {
  {
    const auto run = tests::run_file("diagrams/cobot/exp_5_3_line_free_resize.xml");
    const engine::Log& log = run.result.log;
    const auto r = anim::resolve(
        anim::parse_animation(element({{"id", "a"}, {"kind", "cobot"}})), log.columns, run.diagram.get());
    const anim::Animation a = anim::cobot_animation(r, log);
    REQUIRE(a.static_lines.size() >= 1);
    CHECK(a.static_lines[0].role == "reference");
    CHECK(a.static_lines[0].points.size() > 100);
    REQUIRE(a.paths.size() == 1);
    CHECK(a.paths[0].role == "path");
    CHECK(a.paths[0].points.size() == static_cast<std::size_t>(log.rows()));  // < kMaxPathPoints rows
    CHECK(longest_frame_line(a) <= 3);  // the body (3), modules and wheels (2 each)
    // the last frame reveals the whole path, the first only its first point
    REQUIRE(a.frames.back().reveals.size() == 1);
    CHECK(a.frames.front().reveals[0].count == 1);
    CHECK(a.frames.back().reveals[0].count == a.paths[0].points.size());

    anim::AnimationStream s = anim::cobot_stream(r, log);
    REQUIRE(s.frames->size() == a.frames.size());
    anim::Frame f;
    s.frames->frame(a.frames.size() - 1, f);  // a full frame first, then a smaller one into it
    s.frames->frame(3, f);
    check_same_frame(f, a.frames[3]);
  }
  {
    const auto run = tests::run_file("diagrams/arm/exp_2_6_joint_quintic.xml");
    const engine::Log& log = run.result.log;
    const auto r = anim::resolve(
        anim::parse_animation(element({{"id", "a"}, {"kind", "arm"}})), log.columns, run.diagram.get());
    const anim::Animation a = anim::arm_animation(r, log);
    const auto roles = [&](const std::string& role) {
      return std::count_if(a.static_lines.begin(), a.static_lines.end(),
                           [&](const anim::Polyline& l) { return l.role == role; });
    };
    CHECK(roles("grid") > 2);
    CHECK(roles("base_z") == 1);
    CHECK(roles("planned") == 1);
    REQUIRE(a.paths.size() == 1);
    CHECK(a.paths[0].role == "trail");
    CHECK(longest_frame_line(a) == 2);  // the links
    anim::AnimationStream s = anim::arm_stream(r, log);
    anim::Frame f;
    s.frames->frame(a.frames.size() - 1, f);
    s.frames->frame(7, f);
    check_same_frame(f, a.frames[7]);
  }
}

// The frame limit: frames = floor(duration fps / speed) + 1 <= kMaxFrames (36000); more is
// refused naming the count and the speed (3 digits, rounded up) that fits, located before the
// run by check_animations when t_end is known, and by the scene builders otherwise.
TEST_CASE("frame limit: more than kMaxFrames frames is refused with the speed that fits") {
  CHECK(anim::frame_count(0, 1199.9, 30, 1) == 35998);
  CHECK(anim::frame_count(0, 1200, 30, 1) == 36001);
  CHECK(anim::frame_count(0, 10, 30, 1) == 301);
  CHECK(anim::frame_count(0, 10, 30, 2) == 151);
  CHECK(anim::frame_count(5, 1, 30, 1) == 1);
  const auto spec = anim::parse_animation(element({{"id", "long"}, {"kind", "cobot"}}));
  CHECK_FALSE(anim::frame_count_problem(spec, 0, 1199.9));
  const auto p = anim::frame_count_problem(spec, 0, 2000);
  REQUIRE(p);
  CHECK_CONTAINS(p->str(), "exp.xml:7:3: animation 'long' (cobot): 60001 frames (duration 2000 s x fps "
                           "30 / speed 1, + 1) are more than the limit of 36000");
  CHECK_CONTAINS(p->str(), "speed=\"1.67\" fits");
  CHECK(anim::frame_count(0, 2000, 30, 1.67) <= anim::kMaxFrames);  // the speed named fits
  CHECK(anim::frame_count(0, 2000, 30, 1.66) > anim::kMaxFrames);   // and one digit less does not
  // a duration no speed of 3 digits at the limit fits exactly: still one that fits
  const auto q = anim::frame_count_problem(spec, 0, 123456.789);
  REQUIRE(q);
  const auto at = q->message.find("speed=\"") + 7;
  const double speed = std::stod(q->message.substr(at));
  CHECK(anim::frame_count(0, 123456.789, 30, speed) <= anim::kMaxFrames);

  // The scene builders refuse a run that long (blocksim animate of a CSV: no t_end before).
  engine::Log log;
  log.columns = kCobotColumns;
  for (double t : {0.0, 2000.0}) {
    log.data.push_back(t);
    for (std::size_t c = 1; c < kCobotColumns.size(); ++c) log.data.push_back(c == 5 || c == 6 || c == 7 ? 0.2 : 0.0);
  }
  const auto r = anim::resolve(spec, log.columns, nullptr);
  try {
    (void)anim::cobot_stream(r, log);
    FAIL("no error");
  } catch (const std::invalid_argument& e) {
    CHECK_CONTAINS(e.what(), "60001 frames");
    CHECK_CONTAINS(e.what(), "speed=\"1.67\" fits");
  }
}

// E-2.2, the cuboid before and after T (a copy of diagrams/arm/exp_2_2_cuboid_transform.xml
// declaring <animation kind="arm" cuboid="P_s" cuboid_after="P_n"/>): no DhChain, so no arm;
// the two wireframes are static lines (the corners do not change over the run) through the
// logged corners. Tolerance 1e-12 m: the drawn corners are the CSV's numbers (read back
// exactly), and P_n = T P_s recomputed here from the logged T and P_s differs from
// ApplyTransform's product only by rounding; P_s against the closed form of K-5 exactly.
TEST_CASE("arm: the cuboid of E-2.2 before and after, through the logged corners and T P_s") {
  const auto run = tests::run_file("tests/anim/exp_2_2_cuboid_animation.xml");
  const engine::Log log = csv_of(run.result.log);
  const auto all = anim::check_animations(*run.diagram, log.columns);
  REQUIRE(all.size() == 1);
  const anim::ResolvedAnimation& r = all[0];
  REQUIRE(r.arm);
  CHECK(r.arm->table.empty());
  REQUIRE(r.arm->cuboid);
  REQUIRE(r.arm->cuboid_after);
  CHECK((*r.arm->cuboid)[3 * 7 + 2].text == "P_s[3][8]");

  const anim::Animation a = anim::arm_animation(r, log);
  REQUIRE(a.frames.size() == 1);  // 0.01 s at 30 fps
  CHECK(a.paths.empty());         // no trail without an arm
  for (const auto& l : a.frames[0].lines) CHECK(l.role.rfind("link_", 0) != 0);
  CHECK(a.frames[0].markers.empty());

  const auto csv = [&](const std::string& m, int c) {  // corner c (0..7) of matrix m, row 0
    return Eigen::Vector3d(log.at(0, log.find(m + "[1][" + std::to_string(c + 1) + "]")),
                           log.at(0, log.find(m + "[2][" + std::to_string(c + 1) + "]")),
                           log.at(0, log.find(m + "[3][" + std::to_string(c + 1) + "]")));
  };
  Eigen::Matrix4d T;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      T(i, j) = log.at(0, log.find("T[" + std::to_string(i + 1) + "][" + std::to_string(j + 1) + "]"));
  const double A = 0.3, B = 0.2, C = 0.1;  // K-5: P_0 .. P_7
  const Eigen::Vector3d closed_form[8] = {{0, 0, 0}, {0, B, 0}, {A, B, 0}, {A, 0, 0},
                                          {0, 0, C}, {0, B, C}, {A, B, C}, {A, 0, C}};
  // The six lines of a cuboid: faces P_0..P_3 and P_4..P_7 (closed), edges P_i P_i+4.
  const int expect[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 4, -1, -1}, {1, 5, -1, -1},
                            {2, 6, -1, -1}, {3, 7, -1, -1}};
  for (const char* role : {"cuboid_before", "cuboid_after"}) {
    const bool after = std::string(role) == "cuboid_after";
    std::vector<const anim::Polyline*> lines;
    for (const auto& l : a.static_lines)
      if (l.role == role) lines.push_back(&l);
    REQUIRE(lines.size() == 6);
    CHECK(lines[0]->dashed == !after);
    double worst_csv = 0, worst_formula = 0;
    for (int i = 0; i < 6; ++i) {
      CHECK(lines[i]->closed == (i < 2));
      const std::size_t n = i < 2 ? 4 : 2;
      REQUIRE(lines[i]->points.size() == n);
      for (std::size_t j = 0; j < n; ++j) {
        const int c = expect[i][j];
        const Eigen::Vector3d& p = lines[i]->points[j];
        worst_csv = std::max(worst_csv, (p - csv(after ? "P_n" : "P_s", c)).norm());
        const Eigen::Vector3d formula =
            after ? Eigen::Vector3d(T.topLeftCorner<3, 3>() * closed_form[c] + T.topRightCorner<3, 1>())
                  : closed_form[c];
        worst_formula = std::max(worst_formula, (p - formula).norm());
      }
    }
    CHECK(worst_csv < 1e-12);
    CHECK(worst_formula < 1e-12);
    if (!after) CHECK(worst_formula == 0);
  }
  // the view holds both cuboids
  for (int c = 0; c < 8; ++c)
    for (const char* m : {"P_s", "P_n"}) {
      const Eigen::Vector3d p = csv(m, c);
      CHECK((p.array() >= a.view.lo.array() - 1e-12).all());
      CHECK((p.array() <= a.view.hi.array() + 1e-12).all());
    }

  // Drawn: the one frame as a picture, the after-cuboid's edge red where the projection puts it.
  {
    const anim::Projection pr = anim::make_projection(a.view, a.width, a.height);
    anim::Raster raster(a.width, a.height);
    raster.draw(a, a.frames[0], pr);
    const Eigen::Vector2d q = anim::world_to_pixel(pr, 0.5 * (csv("P_n", 2) + csv("P_n", 6)));
    const std::uint32_t px = raster.pixel(static_cast<int>(q.x()), static_cast<int>(q.y()));
    const int red = (px >> 16) & 0xff, green = (px >> 8) & 0xff;
    CHECK_MESSAGE(red > 150, std::hex << px);
    CHECK_MESSAGE(green < 120, std::hex << px);
    if (const char* keep = std::getenv("BLOCKSIM_ANIM_TEST_KEEP"))  // for a look at it
      anim::render(r, log, std::string(keep) + "/cuboid.mp4");
  }

  // Named wrongly: located, with the logged matrices suggested.
  const std::string msg = error_of({{"id", "c"}, {"kind", "arm"}, {"cuboid", "P_x"}}, log.columns,
                                   run.diagram.get());
  CHECK_CONTAINS(msg, "exp.xml:7:3: animation 'c' (arm): attribute 'cuboid': the run logs no column 'P_x[1][1]'");
  // Without a cuboid, an arm animation on this diagram is refused as before.
  CHECK_CONTAINS(error_of({{"id", "c"}, {"kind", "arm"}, {"cuboid", "none"}, {"cuboid_after", "none"}},
                          log.columns, run.diagram.get()),
                 "the diagram has no DhChain block to draw the arm with");
}

// A cuboid that moves (its corners change between rows) is drawn in each frame, from the
// corners at that frame's time.
TEST_CASE("arm: a moving cuboid is drawn in each frame at its corners then") {
  engine::Log log;
  log.columns = {"t"};
  for (int c = 1; c <= 8; ++c)
    for (int rr = 1; rr <= 3; ++rr) log.columns.push_back("B[" + std::to_string(rr) + "][" + std::to_string(c) + "]");
  for (int row = 0; row <= 10; ++row) {
    const double t = 0.1 * row;
    log.data.push_back(t);
    for (int c = 0; c < 8; ++c)
      for (int rr = 0; rr < 3; ++rr) log.data.push_back(c + 10 * rr + (rr == 0 ? t : 0.0));  // moves along x
  }
  const auto r = anim::resolve(
      anim::parse_animation(element({{"id", "m"}, {"kind", "arm"}, {"cuboid", "B"}, {"fps", "10"}})),
      log.columns, nullptr);
  const anim::Animation a = anim::arm_animation(r, log);
  REQUIRE(a.frames.size() == 11);
  for (const auto& l : a.static_lines) CHECK(l.role.rfind("cuboid", 0) != 0);
  for (std::size_t k = 0; k < a.frames.size(); k += 5) {
    const anim::Polyline* face = line(a.frames[k], "cuboid_before");
    REQUIRE(face);
    REQUIRE(face->points.size() == 4);
    CHECK(face->points[2].x() == doctest::Approx(2 + a.frames[k].t).epsilon(1e-12));
    CHECK(face->points[2].z() == 22);  // corner 2, row z: 2 + 10 * 2
  }
}

// E-7.3L logs both the body-frame angles phi{i} (what the encoders measure) and the world angles
// phi{i}_world of the same plant, phi_i = theta + phi_i^C (SPEC 1): drawn at theta + phi{i}, the
// wheels are the world-angle wheels up to rounding in the sum (1e-9 m on a 4 cm segment).
TEST_CASE("cobot: phi_frame=\"body\" draws the body-frame angles at theta + phi, phi=\"none\" no wheels") {
  const auto run = tests::run_file("diagrams/cobot/exp_7_3_line.xml");
  const engine::Log log = csv_of(run.result.log);
  const auto scene = [&](std::vector<std::pair<std::string, std::string>> extra) {
    std::vector<std::pair<std::string, std::string>> attrs = {{"id", "a"}, {"kind", "cobot"}, {"fps", "10"}};
    attrs.insert(attrs.end(), extra.begin(), extra.end());
    return anim::cobot_animation(anim::resolve(anim::parse_animation(element(attrs)), log.columns,
                                               run.diagram.get()),
                                 log);
  };
  const anim::Animation world = scene({});
  const anim::Animation body = scene({{"phi", "phi1 phi2 phi3"}, {"phi_frame", "body"}});
  const anim::Animation raw = scene({{"phi", "phi1 phi2 phi3"}});  // body angles taken as world
  REQUIRE(world.frames.size() == body.frames.size());
  double worst = 0, raw_worst = 0;
  for (std::size_t k = 0; k < world.frames.size(); ++k)
    for (const char* role : {"wheel_1", "wheel_2", "wheel_3"}) {
      const anim::Polyline* w = line(world.frames[k], role);
      const anim::Polyline* b = line(body.frames[k], role);
      const anim::Polyline* r = line(raw.frames[k], role);
      REQUIRE(w);
      REQUIRE(b);
      REQUIRE(r);
      for (std::size_t p = 0; p < 2; ++p) {
        worst = std::max(worst, (w->points[p] - b->points[p]).norm());
        raw_worst = std::max(raw_worst, (w->points[p] - r->points[p]).norm());
      }
    }
  CHECK(worst < 1e-9);
  CHECK(raw_worst > 1e-3);  // theta is not 0 on this run: the frame matters

  const anim::Animation none = scene({{"phi", "none"}});
  const anim::Frame f = anim::flattened(none, none.frames.back());
  CHECK(line(f, "wheel_1") == nullptr);
  CHECK(line(f, "body") != nullptr);
  CHECK(marker(f, "contact_1") != nullptr);
  CHECK_CONTAINS(error_of({{"id", "a"}, {"kind", "cobot"}, {"phi_frame", "robot"}}, kCobotColumns),
                 "exp.xml:7:3: animation 'a' (cobot): attribute 'phi_frame' is world or body, found 'robot'");
}
