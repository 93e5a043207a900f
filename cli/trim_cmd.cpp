#include "cli/trim_cmd.h"

#include <filesystem>
#include <iostream>

#include "blocksim/blocksim.h"
#include "blocksim/sweep.h"
#include "cli/json_read.h"
#include "cli/model_options.h"
#include "engine/output/output.h"

namespace cli {

namespace {

// A value for a message: a number, or a list (its first 8 elements when longer).
std::string values_text(const std::vector<double>& v) {
  if (v.size() == 1) return engine::format_double(v[0]);
  std::string s = "[";
  for (std::size_t i = 0; i < v.size() && i < 8; ++i) s += (i ? ", " : "") + engine::format_double(v[i]);
  if (v.size() > 8) s += ", ... (" + std::to_string(v.size()) + " values)";
  return s + "]";
}

}  // namespace

int cmd_trim(const Options& o) {
  blocksim::Options mo = model_options(o);
  mo.free_inputs = false;  // as run: the diagram as it runs
  const blocksim::Model m = blocksim::Model::load(o.file, mo);
  const engine::RunSettings settings =
      engine::resolve_settings(m.diagram().settings, o.settings, o.file);
  engine::TrimRequest q;
  q.inputs = o.lin_inputs;
  q.outputs = o.lin_outputs;
  q.fix_states = o.fix_states;
  q.fix_inputs = o.fix_inputs;
  q.fix_outputs = o.fix_outputs;
  if (o.trim_tolerance) q.tolerance = *o.trim_tolerance;
  const engine::TrimResult r = engine::trim(m.compiled(), settings, q);
  for (const std::string& w : r.warnings) std::cerr << "warning: " << w << "\n";
  const engine::OperatingPoint& op = r.op;

  if (!op.converged) {
    std::cerr << o.file << ": no operating point found: residual "
              << engine::format_double(op.residual) << " (tolerance "
              << engine::format_double(q.tolerance) << ") after " << op.iterations
              << " iterations (" << op.method << ")\n";
    std::cerr << "  largest residuals:\n";
    for (const std::string& w : r.worst) std::cerr << "    " << w << "\n";
    std::cerr << "  closest point:\n";
    std::size_t shown = 0, hidden = 0;  // at most 12 lines of it
    const auto list = [&](const char* what, const engine::NamedValues& nv) {
      for (const auto& [name, v] : nv) {
        if (shown++ < 12)
          std::cerr << "    " << what << " " << name << " = " << values_text(v) << "\n";
        else
          ++hidden;
      }
    };
    list("input", op.inputs);
    list("state", op.states);
    list("output", op.outputs);
    if (hidden) std::cerr << "    ... and " << hidden << " more\n";
    std::cerr << "  nothing written; free more states or inputs (--input), or fix fewer\n";
    return 1;
  }

  const std::string dir = o.out.value_or("results");
  std::filesystem::create_directories(dir);
  const std::string run_name = o.run_name.value_or(blocksim::default_run_name(o.file, o.sets));
  const std::string path = (std::filesystem::path(dir) / (run_name + ".op.json")).string();
  engine::write_file_atomic(path, engine::operating_point_json(op));
  if (!o.quiet)
    std::cout << "wrote " << path << " (residual " << engine::format_double(op.residual) << ", "
              << op.iterations << " iterations, " << op.method << ")\n";
  return 0;
}

engine::OperatingPoint read_operating_point(const std::string& path) {
  const Json j = parse_json_file(path, "operating point");
  const auto fail = [&](const std::string& message) {
    engine::Diagnostic d;
    d.loc.file = path;
    d.message = message;
    d.hint = "an operating point is the DIR/<name>.op.json that blocksim trim writes";
    throw engine::DiagramError(d);
  };
  if (j.kind != Json::Kind::kObject) fail("expected a JSON object");
  engine::OperatingPoint op;
  op.source = path;
  const auto numbers = [&](const Json& v, const std::string& key, bool scalar_ok) {
    std::vector<double> out;
    if (scalar_ok && v.kind == Json::Kind::kNumber) return std::vector<double>{v.number};
    if (v.kind != Json::Kind::kArray || v.array.empty())
      fail(key + ": expected " + (scalar_ok ? "a number or " : "") + "a list of numbers");
    for (const Json& e : v.array) {
      if (e.kind != Json::Kind::kNumber) fail(key + ": expected a list of numbers");
      out.push_back(e.number);
    }
    return out;
  };
  const Json* states = j.get("states");
  if (!states || states->kind != Json::Kind::kObject) fail("no \"states\" object");
  for (const auto& [id, v] : states->object)
    op.states.emplace_back(id, numbers(v, "\"states\" \"" + id + "\"", false));
  if (const Json* inputs = j.get("inputs")) {
    if (inputs->kind != Json::Kind::kObject) fail("\"inputs\": expected an object");
    for (const auto& [a, v] : inputs->object)
      op.inputs.emplace_back(a, numbers(v, "\"inputs\" \"" + a + "\"", true));
  }
  if (const Json* t = j.get("t")) {
    if (t->kind != Json::Kind::kNumber) fail("\"t\": expected a number");
    op.t = t->number;
  }
  if (const Json* c = j.get("converged"); c && c->kind == Json::Kind::kBool && !c->boolean)
    fail("\"converged\" is false: not an operating point");
  op.converged = true;
  return op;
}

}  // namespace cli
