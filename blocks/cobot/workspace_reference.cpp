#include "blocks/cobot/workspace_reference.h"
#include "engine/infra/suggest.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <regex>
#include <sstream>

#include "blocks/cobot/references.h"
#include "blocks/cobot/user_curve.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/infra/errors.h"
#include "engine/model/eval.h"
#include "engine/loading/muparser_support.h"
#include "engine/model/registry.h"

namespace blocks {
namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

std::string fmt(const Eigen::Vector3d& v) {
  return "[" + fmt(v(0)) + ", " + fmt(v(1)) + ", " + fmt(v(2)) + "]";
}

// A hand-written T or kN: not absent, blank or "derived" (the word the Fig 5.2 subsystem and
// the closed loop's files pass when the user gives none).
bool given(const std::string& text) {
  const std::size_t b = text.find_first_not_of(" \t\r\n");
  if (b == std::string::npos)
    return false;
  const std::size_t e = text.find_last_not_of(" \t\r\n");
  return text.substr(b, e - b + 1) != "derived";
}

}  // namespace

WorkspaceReference::WorkspaceReference(std::string id, const Params& p,
                                       const engine::ExpressionScope* params)
    : Block(std::move(id), "WorkspaceReference"), p_(p) {
  checks::finite("x0", p.x0);
  checks::finite("y0", p.y0);
  checks::finite("heading", p.heading);
  checks::finite("theta0", p.theta0);
  checks::finite("a", p.a);
  checks::finite("c", p.c);
  checks::finite("check_range", p.check_from);
  checks::finite("check_range", p.check_to);
  if (!(p.l_u > 0.0) || !std::isfinite(p.l_u))
    throw engine::ParameterError(
        "l_u", "attribute 'l_u': expected a unit constant > 0 m/rad, got " + checks::num(p.l_u));
  if (!(p.check_from < p.check_to))
    throw engine::ParameterError("check_range",
                                 "attribute 'check_range': expected [from to] with "
                                 "from < to (m), got [" +
                                     checks::num(p.check_from) + " " + checks::num(p.check_to) +
                                     "]");
  switch (p.path) {
    case Path::kLine:
      cos_h_ = std::cos(p.heading);
      sin_h_ = std::sin(p.heading);
      break;
    case Path::kHelix:
      if (!(std::hypot(p.a, p.c) > 0.0))
        throw engine::ParameterError(
            "a", "attribute 'a': a helix needs a > 0 or c != 0 (k = sqrt(a^2 + c^2) = 0, S-58)");
      break;
    case Path::kUser: {
      const std::string count = "X, Y and l_u theta components";
      R_expr_ = std::make_unique<cobot::UserCurve>(
          "R", p.R, 3, "required for path=\"user\" (three comma-separated expressions in s)",
          count, params);
      // T and kN, when given, are only compared with the derived ones (check_warnings).
      if (given(p.T))
        T_expr_ = std::make_unique<cobot::UserCurve>("T", p.T, 3, "", count, params);
      if (given(p.kN))
        kN_expr_ = std::make_unique<cobot::UserCurve>("kN", p.kN, 3, "", count, params);
      break;
    }
  }
  s_ = declare_input("s", engine::Shape::scalar(), "m", "arc length");
  if (p.path == Path::kUser)  // R, T, kN from one Taylor evaluation, read by the three outputs
    point_ = declare_cache("point", &WorkspaceReference::calc_point, {s_});
  declare_output("R", engine::Shape::vector(3), &WorkspaceReference::calc_R, {s_}, "m",
                 "R = [X, Y, l_u theta]");
  declare_output("T", engine::Shape::vector(3), &WorkspaceReference::calc_T, {s_}, "-",
                 "T = dR/ds (|T| = 1)");
  declare_output("kN", engine::Shape::vector(3), &WorkspaceReference::calc_kN, {s_}, "1/m",
                 "kappaN = d2R/ds2");
}

WorkspaceReference::~WorkspaceReference() = default;

cobot::PathPoint WorkspaceReference::at(double s) const {
  switch (p_.path) {
    case Path::kLine: {
      cobot::PathPoint q;
      q.R << p_.x0 + s * cos_h_, p_.y0 + s * sin_h_, p_.l_u * p_.theta0;  // R, (5.64) / S-57
      q.T << cos_h_, sin_h_, 0.0;                                         // T, (5.65) / S-57
      q.kN.setZero();                                                     // kN, (5.66) / S-57
      return q;
    }
    case Path::kHelix:
      return cobot::helix_path(s, p_.a, p_.c);  // (5.67)-(5.69) / S-58
    case Path::kUser:
      break;
  }
  cobot::PathPoint q;  // R(s) and its derivatives T = dR/ds, kN = d2R/ds2 by the AD
  R_expr_->eval2(s, q.R.data(), q.T.data(), q.kN.data());
  return q;
}

cobot::PathPoint WorkspaceReference::at(double s, engine::BlockScratch*) const {
  return at(s);
}

void WorkspaceReference::calc_point(const engine::Eval& ev, cobot::PathPoint& q) const {
  q = at(ev.input(s_)[0]);
}

void WorkspaceReference::calc_R(const engine::Eval& ev, engine::VectorRef y) const {
  y = p_.path == Path::kUser ? ev.cache(point_).R : at(ev.input(s_)[0]).R;
}

void WorkspaceReference::calc_T(const engine::Eval& ev, engine::VectorRef y) const {
  y = p_.path == Path::kUser ? ev.cache(point_).T : at(ev.input(s_)[0]).T;
}

void WorkspaceReference::calc_kN(const engine::Eval& ev, engine::VectorRef y) const {
  y = p_.path == Path::kUser ? ev.cache(point_).kN : at(ev.input(s_)[0]).kN;
}

WorkspaceReference::Params read_path_params(engine::Attributes& p) {
  WorkspaceReference::Params q;
  const std::string path = p.require<std::string>("path");
  if (path == "line") {
    q.path = WorkspaceReference::Path::kLine;
  } else if (path == "helix") {
    q.path = WorkspaceReference::Path::kHelix;
  } else if (path == "user") {
    q.path = WorkspaceReference::Path::kUser;
  } else {
    const auto close = engine::closest_names(path, {"line", "helix", "user"}, 2, 1);
    throw engine::ParameterError(
        "path", "attribute 'path': expected 'line', 'helix' or 'user', got '" + path + "'" +
                    (close.empty() ? "" : "; " + engine::did_you_mean(close)));
  }
  q.x0 = p.get<double>("x0");
  q.y0 = p.get<double>("y0");
  q.heading = p.get<double>("heading");
  q.theta0 = p.get<double>("theta0");
  q.a = p.get<double>("a");
  q.c = p.get<double>("c");
  // Absent expressions are empty: the block refuses that for a user path. Read with a fallback
  // (their default "(user: required)" is no value) so that, absent, they are still among the
  // known attributes that an unknown attribute's message lists.
  q.R = p.get<std::string>("R", "");
  q.T = p.get<std::string>("T", "");
  q.kN = p.get<std::string>("kN", "");
  q.l_u = p.get<double>("l_u");
  const Eigen::VectorXd range = p.get<Eigen::VectorXd>("check_range");
  if (range.size() != 2)
    throw engine::ParameterError("check_range",
                                 "attribute 'check_range': expected [from to] (2 values, m), got " +
                                     std::to_string(range.size()) + " values");
  q.check_from = range(0);
  q.check_to = range(1);
  return q;
}

std::vector<engine::ParamDoc> path_param_docs() {
  return {{"path", "string", "", "-", "line | helix | user", "helix"},
          {"x0", "double", "0.464", "m", "line: X of the start point", "", "finite"},
          {"y0", "double", "0", "m", "line: Y of the start point", "", "finite"},
          {"heading", "double", "pi/2", "rad", "line: direction of travel in the plane", "",
           "finite"},
          {"theta0", "double", "0", "rad", "line: constant orientation", "", "finite"},
          {"a", "double", "0.464", "m", "helix: radius", "", "finite"},
          {"c", "double", "1", "m", "helix: orientation pitch (theta = c s / k)", "", "finite"},
          {"R", "expr", "(user: required)", "m",
           "user: 3 comma-separated expressions in s and the diagram parameters, e.g. "
           "\"a*cos(s/k), a*sin(s/k), c*s/k\"",
           ""},
          {"T", "expr", "derived", "-",
           "user, optional: dR/ds as 3 expressions in s, compared with the derived dR/ds by "
           "`blocksim check` (the run uses the derived one); derived or absent: not given",
           ""},
          {"kN", "expr", "derived", "1/m",
           "user, optional: d2R/ds2 as 3 expressions in s, compared like T", ""},
          {"l_u", "double", "1", "m/rad", "unit constant (line: R_3 = l_u theta0)", "", "> 0"},
          {"check_range", "vector", "[0 1]", "m",
           "user: s interval of the consistency check of `blocksim check`", "",
           "[from to], from < to"}};
}

const engine::BlockRegistration kWorkspaceReferenceRegistration{
    {.type = "WorkspaceReference",
     .category = "cobot",
     .summary = "Workspace reference R(s), T = dR/ds, kappaN = d2R/ds2: line, helix or user",
     .params = path_param_docs(),
     .equation = "line: R = [x0 + s cos h, y0 + s sin h, l_u theta0], T = [cos h, sin h, 0], "
                 "kN = 0; helix (k = sqrt(a^2+c^2), p = s/k): R = [a cos p, a sin p, c p], "
                 "T = dR/ds, kN = [-(a/k^2) cos p, -(a/k^2) sin p, 0]; user: R the "
                 "expressions, T = dR/ds and kN = d2R/ds2 by automatic differentiation of R "
                 "(exact to rounding)",
     .reference = "Fig 5.2; (5.64)-(5.66) / S-57; (5.67)-(5.69) / S-58",
     .notes = "Every parameter is accepted whatever the path (the Fig 5.2 subsystem forwards "
              "all); those of other kinds are ignored. Stateless; feeds through from s. "
              "User path: `blocksim check` warns where a piecewise R has a gap (R jumps, "
              "relative 1e-9) or a kink (T jumps, 1e-8) in check_range (a jump of kN alone, "
              "arcs meeting with a common tangent, is accepted), where a given T or kN differs "
              "from the derived one (relative 1e-9) and where |T| differs from 1 (1e-6)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<WorkspaceReference>(id, read_path_params(p), &p.scope());
    }};

std::vector<std::string> WorkspaceReference::check_warnings() const {
  if (p_.path != Path::kUser)
    return {};  // line and helix are exact (SPEC 2.11)
  constexpr int kPoints = 1001;        // grid of check_range for the joints
  constexpr int kComparePoints = 201;  // points of the T and kN comparison
  constexpr double kTolDeriv = 1e-9;   // given T, kN vs derived, relative to max(1, |value|_inf)
  constexpr double kTolGap = 1e-9;     // R across a joint, relative to max(1, |R|_inf)
  constexpr double kTolKink = 1e-8;    // T across a joint, relative to max(1, |T|_inf)
  constexpr double kTolUnit = 1e-6;    // ||T| - 1|
  constexpr double kInf = std::numeric_limits<double>::infinity();
  static const char* const kComponent[] = {"1 (X)", "2 (Y)", "3 (l_u theta)"};
  const std::string range = "check_range [" + fmt(p_.check_from) + ", " + fmt(p_.check_to) + "] m";
  const auto rel = [](const Eigen::Vector3d& v, const Eigen::Vector3d& w, int& component) {
    const double scale = std::max(1.0, v.cwiseAbs().maxCoeff());
    double worst = -1.0;
    for (int j = 0; j < 3; ++j) {
      double e = std::abs(v(j) - w(j)) / scale;
      if (!std::isfinite(e))
        e = kInf;  // NaN or inf: the worst disagreement
      if (e > worst)
        worst = e, component = j;
    }
    return worst;
  };
  std::vector<std::string> out;

  // Joints of a piecewise R: a gap (R jumps) or a kink (T jumps) is reported; a jump of kN
  // only (two arcs meeting with a common tangent) is a legitimate joint.
  const auto joints = R_expr_->joints(p_.check_from, p_.check_to, kPoints);
  std::vector<double> joint_s;
  for (const auto& j : joints) {
    joint_s.push_back(j.s_right);
    int c = 0;
    const Eigen::Vector3d fl = j.f_left, fr = j.f_right, dl = j.d_left, dr = j.d_right;
    if (rel(fl, fr, c) > kTolGap)
      out.push_back("user path: R has a gap at s = " + fmt(j.s_right) + " m: R jumps from " +
                    fmt(fl) + " to " + fmt(fr) + " (component " + kComponent[c] + ")");
    else if (rel(dl, dr, c) > kTolKink)
      out.push_back("user path: R has a kink at s = " + fmt(j.s_right) +
                    " m: T = dR/ds jumps from " + fmt(dl) + " to " + fmt(dr) + " (component " +
                    kComponent[c] + ")");
  }
  // Points of the comparison: a grid, less those at a joint (where the user's T or kN may
  // take the other side's branch: both are right there).
  std::vector<double> points;
  for (int j = 0; j < kComparePoints; ++j) {
    const double s = p_.check_from + (p_.check_to - p_.check_from) * j / (kComparePoints - 1);
    bool near_joint = false;
    for (const double js : joint_s)
      near_joint = near_joint || std::abs(s - js) <= 1e-9 * std::max(1.0, std::abs(js));
    if (!near_joint)
      points.push_back(s);
  }
  struct Worst {
    double err = -1.0, s = 0.0;
    int component = 0;
    Eigen::Vector3d given = Eigen::Vector3d::Zero(), derived = Eigen::Vector3d::Zero();
  };
  const auto compare = [&](const cobot::UserCurve* given, bool second, const char* name,
                           const char* derived) {
    if (!given)
      return;
    Worst w;
    for (const double s : points) {
      const cobot::PathPoint q = at(s);
      Eigen::Vector3d g, g1, g2;
      given->eval2(s, g.data(), g1.data(), g2.data());
      const Eigen::Vector3d& d = second ? q.kN : q.T;
      int c = 0;
      const double e = rel(g, d, c);
      if (e > w.err)
        w.err = e, w.s = s, w.component = c, w.given = g, w.derived = d;
    }
    if (w.err > kTolDeriv)
      out.push_back(std::string("user path: ") + name + " does not match " + derived +
                    " (derived exactly from R) in " + range + ": worst at s = " + fmt(w.s) +
                    " m, component " + kComponent[w.component] + ": " + name + " = " +
                    fmt(w.given) + ", " + derived + " = " + fmt(w.derived) +
                    ", relative difference " + fmt(w.err) + " > 1e-09; the run uses " + derived);
  };
  compare(T_expr_.get(), false, "T", "dR/ds");
  compare(kN_expr_.get(), true, "kN", "d2R/ds2");

  // |T| = 1 (s is the arc length), on the grid and on both sides of every joint.
  double unit_err = -1.0, unit_s = 0.0, unit_norm = 1.0;
  const auto unit = [&](double s) {
    const double n = at(s).T.norm();
    double e = std::abs(n - 1.0);
    if (!std::isfinite(e))
      e = kInf;
    if (e > unit_err)
      unit_err = e, unit_s = s, unit_norm = n;
  };
  for (int j = 0; j < 21; ++j) {
    const double s = p_.check_from + (p_.check_to - p_.check_from) * j / 20;
    bool at_joint = false;  // a joint is checked on its two sides (below)
    for (const auto& jt : joints) at_joint = at_joint || (s >= jt.s_left && s <= jt.s_right);
    if (!at_joint)
      unit(s);
  }
  for (const auto& j : joints) {
    unit(j.s_left);
    unit(j.s_right);
  }
  if (unit_err > kTolUnit)
    out.push_back("user path: |T| = " + fmt(unit_norm) + " at s = " + fmt(unit_s) +
                  " m differs from 1 by " + fmt(unit_err) +
                  " > 1e-06: s is not the arc length of R (SPEC 1.1; the kinematics assume "
                  "|T| = 1)");
  return out;
}

}  // namespace blocks
