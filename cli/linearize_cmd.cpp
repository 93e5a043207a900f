#include "cli/linearize_cmd.h"

#include <filesystem>
#include <iostream>

#include "blocksim/blocksim.h"
#include "blocksim/sweep.h"
#include "cli/model_options.h"
#include "engine/analysis/linearize.h"
#include "engine/output/output.h"

namespace cli {

int cmd_linearize(const Options& o) {
  blocksim::Options mo = model_options(o);
  mo.free_inputs = false;  // as run: the diagram as it runs
  const blocksim::Model m = blocksim::Model::load(o.file, mo);
  const engine::LinearModel lm = m.linearize(o.lin_inputs, o.lin_outputs, o.at.value_or(0.0),
                                             o.settings, o.sample_time.value_or(0.0));
  for (const std::string& w : lm.warnings) std::cerr << "warning: " << w << "\n";

  const std::string dir = o.out.value_or("results");
  std::filesystem::create_directories(dir);
  const std::string run_name = o.run_name.value_or(blocksim::default_run_name(o.file, o.sets));
  const std::string path = (std::filesystem::path(dir) / (run_name + ".linear.json")).string();
  engine::write_file_atomic(path, engine::linear_model_json(lm));
  if (!o.quiet) std::cout << "wrote " << path << "\n";
  return 0;
}

}  // namespace cli
