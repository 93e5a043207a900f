#include "blocks/arm/trajectory.h"

#include <cmath>
#include <iterator>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "blocks/arm/polynomial.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks::arm {

using engine::Shape;

const std::array<const char*, PolyTrajectory::kNumValues> PolyTrajectory::kNames = {
    "q0", "qf", "v0", "vf", "a0", "af", "tf"};

namespace {

// The parameters of CubicTrajectory (quintic = false) and QuinticTrajectory.
std::vector<engine::ParamDoc> poly_trajectory_params(bool quintic) {
  std::vector<engine::ParamDoc> d = {
      {"q0", "vector", "", "rad or m", "start value per coordinate (unless in ports)", "[0 1]",
       "finite"},
      {"qf", "vector", "", "rad or m", "end value per coordinate (unless in ports)", "[1 3]",
       "finite"},
      {"tf", "double", "", "s", "move time tf > 0 (unless in ports)", "2", "> 0"},
      {"v0", "vector", "0", "/s", "start velocity", "", "finite"},
      {"vf", "vector", "0", "/s", "end velocity", "", "finite"}};
  if (quintic) {
    d.push_back({"a0", "vector", "0", "/s^2", "start acceleration", "", "finite"});
    d.push_back({"af", "vector", "0", "/s^2", "end acceleration", "", "finite"});
  }
  d.push_back({"t0", "double", "0", "s", "start time of the move", "", "finite"});
  d.push_back({"ports", "string", "none", "-",
               std::string("boundary values read from inputs of the same name instead of "
                           "parameters, e.g. \"q0 qf\" (any of q0 qf v0 vf ") +
                   (quintic ? "a0 af " : "") + "tf)",
               ""});
  return d;
}

// The boundary inputs listed in `ports` (documented as a family: which exist depends on it).
const std::vector<engine::PortDoc> kPolyTrajectoryPortDocs = {
    {"q0..tf", "in", "n / 1", "as params", "boundary values listed in `ports`"}};

std::unique_ptr<engine::Block> make_poly_trajectory(const std::string& id, engine::Attributes& p,
                                                    PolyTrajectory::Kind kind) {
  using T = PolyTrajectory;
  T::Params q;
  q.kind = kind;
  std::istringstream listed(p.get<std::string>("ports"));
  using Words = std::istream_iterator<std::string>;
  std::vector<std::string> names(Words{listed}, Words{});
  if (names.size() == 1 && names[0] == "none") names.clear();  // the documented default
  for (const std::string& w : names) {
    int k = 0;
    while (k < T::kNumValues && w != T::kNames[k]) ++k;
    if (k == T::kNumValues || (kind == T::Kind::kCubic && (k == T::kA0 || k == T::kAf)))
      throw engine::ParameterError(
          "ports", "unknown boundary value '" + w + "' (known: q0 qf v0 vf " +
                       (kind == T::Kind::kQuintic ? "a0 af " : "") + "tf)");
    q.port[k] = true;
  }
  for (int k = 0; k < T::kNumValues; ++k) {
    if (kind == T::Kind::kCubic && (k == T::kA0 || k == T::kAf)) {
      q.value[k] = Eigen::VectorXd::Zero(1);  // a cubic has no acceleration boundary values
      continue;
    }
    const std::string name = T::kNames[k];
    if (q.port[k]) {
      if (p.has(name))
        throw engine::ParameterError(name, "'" + name + "' is listed in ports and given as a "
                                                        "parameter: give it one way");
      continue;
    }
    const bool required = k == T::kQ0 || k == T::kQf || k == T::kTf;
    q.value[k] = required ? p.require<Eigen::VectorXd>(name) : p.get<Eigen::VectorXd>(name);
  }
  q.t0 = p.get<double>("t0");
  return std::make_unique<T>(id, std::move(q));
}

}  // namespace

const engine::BlockRegistration kCubicTrajectoryRegistration{
    {.type = "CubicTrajectory",
     .category = "arm",
     .summary = "Cubic point-to-point trajectory per coordinate (vector), holds the end value",
     .ports = kPolyTrajectoryPortDocs,
     .params = poly_trajectory_params(false),
     .equation = "q = a0 + a1 tau + a2 tau^2 + a3 tau^3, tau = t - t0 in [0, tf]; a0 = q0, "
                 "a1 = v0, a2 = 3(qf-q0)/tf^2 - (2v0+vf)/tf, a3 = -2(qf-q0)/tf^3 + "
                 "(v0+vf)/tf^2 (v0 = vf = 0: K-13)",
     .reference = "SPEC 8.4 K-13 (EK-16); Fig 2.14 planner (SPEC 4.14, EK-18)",
     .notes = "Stateless; feeds through from the boundary inputs. Before t0: q0; after t0 + "
              "tf: q(tf) = qf; qd = qdd = 0 outside the move."},
    [](const std::string& id, engine::Attributes& p) {
      return make_poly_trajectory(id, p, PolyTrajectory::Kind::kCubic);
    }};

const engine::BlockRegistration kQuinticTrajectoryRegistration{
    {.type = "QuinticTrajectory",
     .category = "arm",
     .summary = "Quintic point-to-point trajectory per coordinate (vector), holds the end "
                "value",
     .ports = kPolyTrajectoryPortDocs,
     .params = poly_trajectory_params(true),
     .equation = "q = sum_{k=0}^{5} a_k tau^k, tau = t - t0 in [0, tf]; a0 = q0, a1 = v0, a2 = "
                 "a0/2, a3..a5 of K-14 (= the K-15 linear solve)",
     .reference = "SPEC 8.4 K-14, K-15 (EK-15)",
     .notes = "Stateless; feeds through from the boundary inputs. Before t0: q0; after t0 + "
              "tf: q(tf) = qf; qd = qdd = 0 outside the move."},
    [](const std::string& id, engine::Attributes& p) {
      return make_poly_trajectory(id, p, PolyTrajectory::Kind::kQuintic);
    }};

namespace {
// The unit of each boundary value, in PolyTrajectory::Value order.
const std::array<const char*, PolyTrajectory::kNumValues> kPolyTrajectoryUnits = {
    "rad or m", "rad or m", "/s", "/s", "/s^2", "/s^2", "s"};
}  // namespace

PolyTrajectory::PolyTrajectory(std::string id, Params p)
    : Block(std::move(id), p.kind == Kind::kCubic ? "CubicTrajectory" : "QuinticTrajectory"),
      p_(std::move(p)) {
  checks::finite("t0", p_.t0);
  Eigen::Index n = 1;
  for (int k = 0; k < kNumValues; ++k) {
    if (p_.port[k]) continue;
    const Eigen::VectorXd& v = p_.value[k];
    if (v.size() == 0) throw engine::ParameterError(kNames[k], "expected a scalar or a vector");
    checks::finite(kNames[k], Eigen::MatrixXd(v));
    if (k == kTf) {
      if (v.size() != 1 || !(v[0] > 0.0))
        throw engine::ParameterError("tf", "expected one move time tf > 0 s, got " +
                                               (v.size() == 1 ? checks::num(v[0])
                                                              : std::to_string(v.size()) +
                                                                    " values"));
      continue;
    }
    if (v.size() > 1) {
      if (n > 1 && v.size() != n)
        throw engine::ParameterError(kNames[k], std::string("expected ") + std::to_string(n) +
                                                    " values (like the other boundary vectors) "
                                                    "or a scalar, got " +
                                                    std::to_string(v.size()));
      n = v.size();
    }
  }
  const Shape shape = n > 1 ? Shape::vector(static_cast<int>(n)) : Shape::inherited();
  for (int k = 0; k < kNumValues; ++k)
    if (p_.port[k])
      in_[k] = declare_input(kNames[k], k == kTf ? Shape::scalar() : shape,
                             kPolyTrajectoryUnits[k], "boundary value listed in `ports`",
                             k == kTf ? "" : "n");
  const auto all = engine::Feedthrough::all();
  q_ = declare_output("q", shape, &PolyTrajectory::calc_q, all, "rad or m", "q(t)", "n");
  qd_ = declare_output("qd", shape, &PolyTrajectory::calc_qd, all, "/s", "dq/dt", "n");
  qdd_ = declare_output("qdd", shape, &PolyTrajectory::calc_qdd, all, "/s^2", "d2q/dt2", "n");
}

void PolyTrajectory::infer_sizes(engine::SizeContext& ctx) const {
  Shape n = ctx.output(q_);
  for (int k = 0; k < kNumValues && !n.known(); ++k)
    if (p_.port[k] && k != kTf) n = ctx.input(in_[k]);
  if (!n.known() && ctx.final_pass()) n = Shape::scalar();
  if (!n.known()) return;
  if (!n.is_vector()) {
    ctx.fail("boundary inputs must be vectors, got " + n.str());
    return;
  }
  for (auto o : {q_, qd_, qdd_}) ctx.set_output(o, n);
  for (int k = 0; k < kNumValues; ++k)
    if (p_.port[k] && k != kTf) ctx.set_input(in_[k], n);
}

template <class F>
void PolyTrajectory::each(const engine::Eval& ev, engine::VectorRef y, F pick) const {
  auto value = [&](int k, Eigen::Index j) {
    if (p_.port[k]) {
      const auto u = ev.input(in_[k]);
      return u.size() == 1 ? u[0] : u[j];
    }
    const Eigen::VectorXd& v = p_.value[k];
    return v.size() == 1 ? v[0] : v[j];
  };
  const double tf = value(kTf, 0);
  if (!(tf > 0.0))
    throw std::domain_error("move time tf must be > 0 s, got " + checks::num(tf));
  const double tau = ev.t() - p_.t0;
  for (Eigen::Index j = 0; j < y.size(); ++j) {
    Boundary b;
    b.q0 = value(kQ0, j);
    b.qf = value(kQf, j);
    b.v0 = value(kV0, j);
    b.vf = value(kVf, j);
    const bool quintic = p_.kind == Kind::kQuintic;
    if (quintic) {
      b.acc0 = value(kA0, j);
      b.accf = value(kAf, j);
    }
    const Coefficients a = quintic ? quintic_coefficients(b, tf)   // K-14
                                   : cubic_coefficients(b, tf);    // K-13
    y[j] = pick(evaluate(a, tf, tau));
  }
}

void PolyTrajectory::calc_q(const engine::Eval& ev, engine::VectorRef y) const {
  each(ev, y, [](const PolySample& s) { return s.q; });
}
void PolyTrajectory::calc_qd(const engine::Eval& ev, engine::VectorRef y) const {
  each(ev, y, [](const PolySample& s) { return s.qd; });
}
void PolyTrajectory::calc_qdd(const engine::Eval& ev, engine::VectorRef y) const {
  each(ev, y, [](const PolySample& s) { return s.qdd; });
}

}  // namespace blocks::arm
