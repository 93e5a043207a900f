#include "cli/linearize_cmd.h"

#include <filesystem>
#include <iostream>

#include "blocksim/blocksim.h"
#include "blocksim/sweep.h"
#include "cli/model_options.h"
#include "cli/trim_cmd.h"
#include "engine/analysis/linearize.h"
#include "engine/output/mat_output.h"
#include "engine/output/output.h"

namespace cli {

namespace {

engine::MatVariable mat_matrix(const std::string& name, const Eigen::MatrixXd& M) {
  engine::MatVariable v;
  v.name = name;
  v.rows = static_cast<std::size_t>(M.rows());
  v.cols = static_cast<std::size_t>(M.cols());
  v.data.assign(M.data(), M.data() + M.size());  // Eigen's default storage is column-major
  return v;
}

engine::MatVariable mat_scalar(const std::string& name, double x) {
  return mat_matrix(name, Eigen::MatrixXd::Constant(1, 1, x));
}

engine::MatVariable mat_names(const std::string& name, const std::vector<std::string>& texts) {
  engine::MatVariable v;
  v.name = name;
  v.is_cell = true;
  v.texts = texts;
  return v;
}

// The .linear.mat: the JSON record's fields as MATLAB variables.
std::vector<engine::MatVariable> linear_model_mat(const engine::LinearModel& lm) {
  // Dense copies whatever the model's storage.
  const Eigen::MatrixXd A(lm.A), B(lm.B), C(lm.C), D(lm.D);
  return {mat_matrix("A", A),
          mat_matrix("B", B),
          mat_matrix("C", C),
          mat_matrix("D", D),
          mat_names("states", lm.state_names),
          mat_names("inputs", lm.input_names),
          mat_names("outputs", lm.output_names),
          mat_scalar("t", lm.t),
          mat_scalar("sample_time", lm.sample_time),
          mat_scalar("error_estimate", lm.error_estimate)};
}

}  // namespace

engine::LinearModel linearize_point(const blocksim::Model& m, const Options& o,
                                    const std::vector<std::string>& inputs,
                                    const std::vector<std::string>& outputs) {
  if (!o.at_op)
    return m.linearize(inputs, outputs, o.at.value_or(0.0), o.settings, o.sample_time.value_or(0.0));
  // --at OP.json: an operating point written by blocksim trim
  engine::LinearizeRequest q;
  q.inputs = inputs;
  q.outputs = outputs;
  q.op = read_operating_point(*o.at_op);
  q.sample_time = o.sample_time.value_or(0.0);
  return engine::linearize(m.compiled(),
                           engine::resolve_settings(m.diagram().settings, o.settings, o.file), q);
}

int cmd_linearize(const Options& o) {
  blocksim::Options mo = model_options(o);
  mo.free_inputs = false;  // as run: the diagram as it runs
  if (o.lin_format != "json")  // refused before the work: the plugin is loaded here
    if (const std::string why = engine::mat_unavailable(); !why.empty())
      throw std::runtime_error("--format " + o.lin_format + ": " + why);
  const blocksim::Model m = blocksim::Model::load(o.file, mo);
  const engine::LinearModel lm = linearize_point(m, o, o.lin_inputs, o.lin_outputs);
  for (const std::string& w : lm.warnings) std::cerr << "warning: " << w << "\n";

  const std::string dir = o.out.value_or("results");
  std::filesystem::create_directories(dir);
  const std::string run_name = o.run_name.value_or(blocksim::default_run_name(o.file, o.sets));
  const std::string base = (std::filesystem::path(dir) / run_name).string();
  std::string wrote;
  if (o.lin_format != "json") {  // the .mat first: when it fails, no JSON claims a model
    engine::write_mat_variables(base + ".linear.mat", linear_model_mat(lm));
    wrote = base + ".linear.mat";
  }
  if (o.lin_format != "mat") {
    engine::write_file_atomic(base + ".linear.json", engine::linear_model_json(lm));
    wrote = base + ".linear.json" + (wrote.empty() ? "" : " and " + wrote);
  }
  if (!o.quiet) std::cout << "wrote " << wrote << "\n";
  return 0;
}

}  // namespace cli
