#include "blocks/cobot/workspace_reference.h"
#include "engine/infra/suggest.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <regex>
#include <sstream>

#include "blocks/cobot/references.h"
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

}  // namespace

// Three comma-separated muparser expressions in s, checked once at construction (the
// prototype); each workspace evaluates its own copy, bound to its own s (see Evaluator).
class WorkspaceReference::UserExpr {
 public:
  UserExpr(const std::string& attr, const std::string& text, const engine::ExpressionScope* params,
           double s_probe)
      : probe_(s_probe) {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos)
      throw engine::ParameterError(attr, "attribute '" + attr +
                                             "': required for path=\"user\" (three "
                                             "comma-separated expressions in s)");
    try {
      engine::mup::define_functions(prototype_);
      prototype_.DefineVar("s", &probe_);
      prototype_.DefineConst("pi", std::numbers::pi);
      prototype_.DefineConst("e", std::numbers::e);
      if (params)  // the block's own s shadows a parameter of that name
        engine::mup::define_parameters(prototype_, *params,
                                       [](const std::string& name) { return name == "s"; });
      prototype_.SetExpr(engine::mup::rewrite_indexing(text));
      int n = 0;
      prototype_.Eval(n);  // checks the expression and counts its results
      if (n != 3)
        throw engine::ParameterError(attr, "attribute '" + attr +
                                               "': expected 3 comma-separated expressions in s " +
                                               "(X, Y and l_u theta components), got " +
                                               std::to_string(n) + " in '" + text + "'");
    } catch (const mu::Parser::exception_type& e) {
      const std::string msg = engine::mup::restore_indexing(e.GetMsg());
      throw engine::ParameterError(attr, "attribute '" + attr + "': in '" + text + "': " + msg +
                                             " (names: s, pi, e, diagram parameters)");
    }
  }

  /// A copy of the prototype evaluating at *s, compiled to bytecode now.
  void instantiate(mu::Parser& p, double* s) const {
    p = prototype_;
    p.DefineVar("s", s);
    int n = 0;
    p.Eval(n);
  }

 private:
  double probe_;  // the prototype's s while checking; the prototype is never evaluated again
  mu::Parser prototype_;
};

// One workspace's parsers of a user path: R, T, kN, each bound to `s` (the block's scratch).
struct WorkspaceReference::Evaluator final : engine::BlockScratch {
  double s = 0.0;
  mu::Parser R, T, kN;
  static Eigen::Vector3d eval(mu::Parser& p) {
    int n = 0;
    const double* r = p.Eval(n);
    return {r[0], r[1], r[2]};
  }
};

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
    case Path::kUser:
      R_expr_ = std::make_unique<UserExpr>("R", p.R, params, p.check_from);
      T_expr_ = std::make_unique<UserExpr>("T", p.T, params, p.check_from);
      kN_expr_ = std::make_unique<UserExpr>("kN", p.kN, params, p.check_from);
      break;
  }
  s_ = declare_input("s", engine::Shape::scalar(), "m", "arc length");
  declare_output("R", engine::Shape::vector(3), &WorkspaceReference::calc_R, {s_}, "m",
                 "R = [X, Y, l_u theta]");
  declare_output("T", engine::Shape::vector(3), &WorkspaceReference::calc_T, {s_}, "-",
                 "T = dR/ds (|T| = 1)");
  declare_output("kN", engine::Shape::vector(3), &WorkspaceReference::calc_kN, {s_}, "1/m",
                 "kappaN = d2R/ds2");
}

WorkspaceReference::~WorkspaceReference() = default;

std::unique_ptr<engine::BlockScratch> WorkspaceReference::make_scratch() const {
  if (p_.path != Path::kUser)
    return nullptr;  // line and helix are closed forms of the parameters
  auto ev = std::make_unique<Evaluator>();
  R_expr_->instantiate(ev->R, &ev->s);
  T_expr_->instantiate(ev->T, &ev->s);
  kN_expr_->instantiate(ev->kN, &ev->s);
  return ev;
}

cobot::PathPoint WorkspaceReference::at(double s, engine::BlockScratch* scratch) const {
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
  ENGINE_DEMAND(scratch != nullptr);
  Evaluator& ev = static_cast<Evaluator&>(*scratch);
  ev.s = s;
  return {Evaluator::eval(ev.R), Evaluator::eval(ev.T), Evaluator::eval(ev.kN)};
}

cobot::PathPoint WorkspaceReference::at(double s) const {
  const auto scratch = make_scratch();
  return at(s, scratch.get());
}

void WorkspaceReference::calc_R(const engine::Eval& ev, engine::VectorRef y) const {
  const double s = ev.input(s_)[0];
  if (p_.path != Path::kUser) {
    y = at(s, nullptr).R;
    return;
  }
  Evaluator& e = ev.scratch<Evaluator>();
  e.s = s;
  y = Evaluator::eval(e.R);
}

void WorkspaceReference::calc_T(const engine::Eval& ev, engine::VectorRef y) const {
  const double s = ev.input(s_)[0];
  if (p_.path != Path::kUser) {
    y = at(s, nullptr).T;
    return;
  }
  Evaluator& e = ev.scratch<Evaluator>();
  e.s = s;
  y = Evaluator::eval(e.T);
}

void WorkspaceReference::calc_kN(const engine::Eval& ev, engine::VectorRef y) const {
  const double s = ev.input(s_)[0];
  if (p_.path != Path::kUser) {
    y = at(s, nullptr).kN;
    return;
  }
  Evaluator& e = ev.scratch<Evaluator>();
  e.s = s;
  y = Evaluator::eval(e.kN);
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
          {"T", "expr", "(user: required)", "-", "user: dR/ds, 3 expressions in s", ""},
          {"kN", "expr", "(user: required)", "1/m", "user: d2R/ds2, 3 expressions in s", ""},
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
                 "T = dR/ds, kN = [-(a/k^2) cos p, -(a/k^2) sin p, 0]; user: the expressions",
     .reference = "Fig 5.2; (5.64)-(5.66) / S-57; (5.67)-(5.69) / S-58",
     .notes = "Every parameter is accepted whatever the path (the Fig 5.2 subsystem forwards "
              "all); those of other kinds are ignored. Stateless; feeds through from s. "
              "User path: check warnings when T differs from the central difference of R, "
              "kN from that of T (h = 1e-4 m, relative 1e-5) or |T| from 1 (1e-6) at 21 "
              "points of check_range."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<WorkspaceReference>(id, read_path_params(p), &p.scope());
    }};

std::vector<std::string> WorkspaceReference::check_warnings() const {
  if (p_.path != Path::kUser)
    return {};  // line and helix are exact (SPEC 2.11)
  constexpr int kPoints = 21;
  constexpr double h = 1e-4;          // difference step [m]
  constexpr double kTolDeriv = 1e-5;  // relative to max(1, |value|_inf), see the header
  constexpr double kTolUnit = 1e-6;   // ||T| - 1|
  constexpr double kInf = std::numeric_limits<double>::infinity();

  struct Worst {
    double err = -1.0, s = 0.0;
    int component = 0;
    Eigen::Vector3d value = Eigen::Vector3d::Zero(), fd = Eigen::Vector3d::Zero();
    void add(double s_at, const Eigen::Vector3d& v, const Eigen::Vector3d& d) {
      const double scale = std::max(1.0, v.cwiseAbs().maxCoeff());
      for (int j = 0; j < 3; ++j) {
        double e = std::abs(v(j) - d(j)) / scale;
        if (!std::isfinite(e))
          e = std::numeric_limits<double>::infinity();  // NaN or inf: the worst disagreement
        if (e > err) {
          err = e, s = s_at, component = j, value = v, fd = d;
        }
      }
    }
  };
  const auto scratch = make_scratch();
  Evaluator& ev = static_cast<Evaluator&>(*scratch);
  const auto eval = [&ev](mu::Parser& p, double s) {
    ev.s = s;
    return Evaluator::eval(p);
  };
  Worst wT, wK;
  double unit_err = -1.0, unit_s = 0.0, unit_norm = 1.0;
  for (int j = 0; j < kPoints; ++j) {
    const double s = p_.check_from + (p_.check_to - p_.check_from) * j / (kPoints - 1);
    const Eigen::Vector3d T = eval(ev.T, s);
    wT.add(s, T, (eval(ev.R, s + h) - eval(ev.R, s - h)) / (2.0 * h));
    wK.add(s, eval(ev.kN, s), (eval(ev.T, s + h) - eval(ev.T, s - h)) / (2.0 * h));
    double e = std::abs(T.norm() - 1.0);
    if (!std::isfinite(e))
      e = kInf;
    if (e > unit_err) {
      unit_err = e, unit_s = s, unit_norm = T.norm();
    }
  }

  static const char* const kComponent[] = {"1 (X)", "2 (Y)", "3 (l_u theta)"};
  std::vector<std::string> out;
  const auto report = [&](const Worst& w, const char* name, const char* of) {
    if (w.err <= kTolDeriv)
      return;
    out.push_back(std::string("user path: ") + name + " does not match the central difference of " +
                  of + " (h = 1e-4 m) in check_range [" + fmt(p_.check_from) + ", " +
                  fmt(p_.check_to) + "] m: worst at s = " + fmt(w.s) + " m, component " +
                  kComponent[w.component] + ": " + name + " = " + fmt(w.value) + ", d" + of +
                  "/ds = " + fmt(w.fd) + ", relative difference " + fmt(w.err) + " > 1e-05");
  };
  report(wT, "T", "R");
  report(wK, "kN", "T");
  if (unit_err > kTolUnit)
    out.push_back("user path: |T| = " + fmt(unit_norm) + " at s = " + fmt(unit_s) +
                  " m differs from 1 by " + fmt(unit_err) +
                  " > 1e-06: s is not the arc length of R (SPEC 1.1; the kinematics assume "
                  "|T| = 1)");
  return out;
}

}  // namespace blocks
