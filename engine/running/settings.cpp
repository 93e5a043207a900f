#include "engine/running/settings.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "engine/infra/text.h"

namespace engine {

RunSettings resolve_settings(const SimSettings& d, const SimSettings& o, const std::string& where) {
  std::vector<Diagnostic> problems;
  // Diagram values are located at the <diagram> element; command-line values at the file with
  // the flag named in the message.
  SourceLoc diagram_loc = d.loc.known() ? d.loc : SourceLoc{where, 0, 0};
  if (diagram_loc.file.empty()) diagram_loc.file = where;
  auto missing = [&](const std::string& attr, const std::string& flag, const std::string& why) {
    Diagnostic dg;
    dg.loc = diagram_loc;
    dg.message = "no " + attr + " given" + why;
    dg.hint = "set " + attr + "=\"...\" on <diagram>, or pass " + flag;
    problems.push_back(dg);
  };
  struct Value {
    std::optional<double> v;
    bool from_cli = false;
  };
  auto pick = [](const std::optional<double>& over, const std::optional<double>& base) {
    return over ? Value{over, true} : Value{base, false};
  };
  // "<what> must be <rule>, got <value> (from <origin>)", located at the diagram or the flag.
  auto bad = [&](const std::string& attr, const std::string& flag, const Value& val,
                 const std::string& rule, const std::string& hint) {
    Diagnostic dg;
    dg.loc = val.from_cli ? SourceLoc{where, 0, 0} : diagram_loc;
    dg.message = attr + " must be " + rule + ", got " + format_double(*val.v) +
                 (val.from_cli ? " (from " + flag + ")" : " (attribute of <diagram>)");
    dg.hint = hint;
    problems.push_back(dg);
  };
  // A positive finite duration or tolerance.
  auto positive = [&](const std::string& attr, const std::string& flag, const Value& val,
                      const std::string& hint = "") {
    if (!(*val.v > 0.0) || !std::isfinite(*val.v))
      bad(attr, flag, val, "finite and > 0", hint);
  };
  RunSettings r;
  r.loc = diagram_loc;
  const Value t_end = pick(o.t_end, d.t_end);
  const Value out = pick(o.output_step, d.output_step);
  const auto solver = o.solver ? o.solver : d.solver;
  const Value rtol = pick(o.rtol, d.rtol);
  const Value atol = pick(o.atol, d.atol);
  const Value max_step = pick(o.max_step, d.max_step);
  const Value step = pick(o.step, d.step);
  if (!t_end.v) missing("t_end", "--t-end", "");
  else positive("t_end", "--t-end", t_end);
  if (!out.v) missing("output_step", "--output-step", "");
  else positive("output_step", "--output-step", out);
  const auto restart = o.restart ? o.restart : d.restart;
  const auto linear_solver = o.linear_solver ? o.linear_solver : d.linear_solver;
  auto one_of = [&](const std::optional<std::string>& v, const std::string& attr,
                    const std::vector<std::string>& names) {
    if (v && std::find(names.begin(), names.end(), *v) == names.end()) {
      Diagnostic dg;
      dg.loc = diagram_loc;
      dg.message = "unknown " + attr + " '" + *v + "' (known: " + text::join(names) + ")";
      problems.push_back(dg);
    }
  };
  one_of(restart, "restart", solvers::restart_policy_names());
  one_of(linear_solver, "linear_solver", solvers::linear_solver_names());
  std::string known;
  for (const auto& n : solvers::solver_names()) known += (known.empty() ? "" : ", ") + n;
  if (!solver) missing("solver", "--solver", " (" + known + ")");
  if (solver) {
    const solvers::SolverInfo* info = solvers::find_solver(*solver);
    if (!info) {
      Diagnostic dg;
      dg.loc = o.solver ? SourceLoc{where, 0, 0} : diagram_loc;
      dg.message = "unknown solver '" + *solver + "'" + (o.solver ? " (from --solver)" : "") +
                   " (known: " + known + ")";
      problems.push_back(dg);
    } else if (info->adaptive()) {
      if (!rtol.v) missing("rtol", "--rtol", " for solver " + *solver);
      else positive("rtol", "--rtol", rtol, "a relative tolerance such as 1e-6");
      if (!atol.v) missing("atol", "--atol", " for solver " + *solver);
      else positive("atol", "--atol", atol, "an absolute tolerance such as 1e-8");
      if (max_step.v && !(*max_step.v >= 0.0 && std::isfinite(*max_step.v)))
        bad("max_step", "--max-step", max_step, "finite and >= 0", "0 means unlimited");
    } else {
      if (!step.v) missing("step", "--step", " for fixed-step solver " + *solver);
      else positive("step", "--step", step);
    }
  }
  if (!problems.empty()) throw DiagramError(problems);
  r.t_end = *t_end.v;
  r.output_step = *out.v;
  r.solver.method = *solver;
  r.solver.rtol = rtol.v.value_or(0.0);
  r.solver.atol = atol.v.value_or(0.0);
  r.solver.max_step = max_step.v.value_or(0.0);
  r.solver.fixed_step = step.v.value_or(0.0);
  // Documented defaults (docs/xml-format.md, <diagram>; measurements in bench/README.md).
  r.solver.restart = restart.value_or("auto");
  r.solver.linear_solver = linear_solver.value_or("auto");
  return r;
}

}  // namespace engine
