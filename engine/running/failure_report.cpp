#include "engine/running/failure_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace engine {

int block_of_state(const CompiledDiagram& cd, int i) {
  const EvalTables& tab = cd.tables;
  for (int b : cd.state_blocks) {
    const BlockLayout& L = tab.blocks[b];
    if (i >= L.x_begin && i < L.x_begin + L.x_size) return b;
  }
  return -1;
}

void note_nonfinite(const CompiledDiagram& cd, RunBuffers& run, double t, const double* xdot) {
  const EvalTables& tab = cd.tables;
  for (int i = 0; i < tab.num_x; ++i) {
    if (!std::isfinite(xdot[i])) {
      run.nonfinite_t = t;
      run.nonfinite_what = "derivative of state '" + cd.state_names[i] + "' is " +
                           (std::isnan(xdot[i]) ? "NaN" : "infinite");
      run.nonfinite_block = block_of_state(cd, i);
      break;
    }
  }
}

SimulationError failure_report(const CompiledDiagram& cd, const RunState& rs,
                               const RunBuffers& run, const solvers::Solver* solver,
                               const std::string& flag, int flag_value, double t,
                               const std::string& detail) {
  const EvalTables& tab = cd.tables;
  SimulationError::Info info;
  info.diagram = cd.file.empty() ? cd.name : cd.file;
  info.t = t;
  info.flag_name = flag;
  info.flag = flag_value;
  info.detail = detail;
  int blame = -1;
  if (run.nonfinite_block >= 0) {
    blame = run.nonfinite_block;
    info.detail = run.nonfinite_what + (detail.empty() ? "" : "; " + detail);
  } else if (run.current_block >= 0) {
    blame = run.current_block;
  } else {
    // Look for a non-finite signal, then for the state with the largest weighted error.
    for (int b = 0; b < cd.num_blocks() && blame < 0; ++b) {
      const BlockLayout& L = tab.blocks[b];
      for (std::size_t o = 0; o < L.block->outputs().size() && blame < 0; ++o) {
        const int k = L.output_begin + static_cast<int>(o);
        for (int j = 0; j < tab.output_shape[k].size(); ++j) {
          const double v = rs.signals[tab.output_offset[k] + j];
          if (!std::isfinite(v)) {
            blame = b;
            info.signal = "output '" + L.block->outputs()[o].name + "'";
            info.detail = std::string("is ") + (std::isnan(v) ? "NaN" : "infinite") +
                          (detail.empty() ? "" : "; " + detail);
            break;
          }
        }
      }
    }
    if (blame < 0 && solver && tab.num_x > 0) {
      std::vector<double> err(tab.num_x);
      solver->local_error_weights(err);
      const auto it = std::max_element(err.begin(), err.end());
      if (*it > 0.0) {
        const int i = static_cast<int>(it - err.begin());
        blame = block_of_state(cd, i);
        info.signal = "state '" + cd.state_names[i] + "'";
        std::ostringstream os;
        os << "has the largest weighted local error (" << *it << ")";
        info.detail = os.str() + (detail.empty() ? "" : "; " + detail);
      }
    }
  }
  if (blame >= 0) {
    info.block = tab.blocks[blame].id;
    info.block_type = tab.blocks[blame].block->type();
  }
  return SimulationError(info);
}

}  // namespace engine
