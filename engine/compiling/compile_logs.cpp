// Logs: the logged signals and states, and their CSV columns.

#include <map>
#include <set>

#include "engine/compiling/compile_passes.h"
#include "engine/infra/suggest.h"

namespace engine::compile_detail {

// In: the diagram's log requests and `extra_logs` (the CLI's), the layout. Out: one
// LoggedSignal per logged signal or state slot, with its columns; problems: addresses that do
// not resolve, columns already used. Linear in the logs and their columns (a logarithm of the
// columns each, against clashes; a state log adds a map of the blocks' ids).
void Compiler::resolve_logs(const std::vector<LogRequest>& extra_logs) {
  std::vector<LogRequest> all = diagram_->logs();
  all.insert(all.end(), extra_logs.begin(), extra_logs.end());
  std::set<std::string> seen{"t"};
  std::map<std::string, int> by_id;  // qualified id -> block, for state logs
  for (const LogRequest& lr : all)
    if (!lr.state.empty() && by_id.empty())
      for (int b = 0; b < static_cast<int>(flat_.size()); ++b) by_id[flat_[b].qid] = b;
  for (const LogRequest& lr : all) {
    if (!lr.state.empty()) {
      resolve_state_log(lr, by_id, seen);
      continue;
    }
    const Src s = resolve_source(*root_, lr.signal, lr.loc);
    if (!s.ok()) continue;
    LoggedSignal ls;
    ls.name = lr.name.empty() ? lr.signal : lr.name;
    ls.address = port_name(s.block, s.output, true);
    const BlockLayout& L = out_->tables.blocks[s.block];
    ls.offset = out_->tables.output_offset[L.output_begin + s.output];
    ls.shape = out_->tables.output_shape[L.output_begin + s.output];
    if (!ls.shape.known()) continue;  // already reported
    // An output that is a copy of its block's continuous state (KernelOp::kState: an
    // Integrator) is logged from the state: the same bits at every row, and an output row
    // between major steps then evaluates nothing for it (ExecPlan::rows).
    if (L.block->kernel(OutputPort{s.output}).op == KernelOp::kState) {
      ls.buffer = LoggedSignal::Buffer::kStates;
      ls.offset = L.x_begin;
    }
    if (ls.shape.size() == 1) {
      ls.columns.push_back(ls.name);
    } else if (ls.shape.cols == 1) {
      for (int j = 0; j < ls.shape.rows; ++j)
        ls.columns.push_back(ls.name + "[" + std::to_string(j + 1) + "]");
    } else {
      for (int c = 0; c < ls.shape.cols; ++c)
        for (int r = 0; r < ls.shape.rows; ++r)
          ls.columns.push_back(ls.name + "[" + std::to_string(r + 1) + "][" +
                               std::to_string(c + 1) + "]");
    }
    bool clash = false;
    for (const auto& col : ls.columns) {
      if (!seen.insert(col).second) {
        error(lr.loc, "log column '" + col + "' is already used", "give the log a unique name");
        clash = true;
      }
    }
    if (!clash) out_->logs.push_back(std::move(ls));
  }
}

// `<log state="blk"/>`: one LoggedSignal per state slot of the block, continuous then discrete.
void Compiler::resolve_state_log(const LogRequest& lr, const std::map<std::string, int>& by_id,
                                 std::set<std::string>& seen) {
  auto it = by_id.find(lr.state);
  if (it == by_id.end()) {
    std::vector<std::string> ids;
    for (const auto& [id, _] : by_id) ids.push_back(id);
    const auto close = closest_names(lr.state, ids, 2, 3);
    error(lr.loc, "log state: no block '" + lr.state + "' in the flattened diagram",
          close.empty() ? "give the block's qualified id, e.g. 'loop.ctrl.pid'" : did_you_mean(close));
    return;
  }
  const int b = it->second;
  const Block& blk = *flat_[b].block;
  const BlockLayout& L = out_->tables.blocks[b];
  if (blk.states().empty() && blk.discrete_states().empty()) {
    error(lr.loc, "log state: " + describe_block(b) + " has no states", "", b);
    return;
  }
  auto add = [&](const std::vector<Block::StateDecl>& decls, int slot_begin,
                 LoggedSignal::Buffer buffer) {
    for (std::size_t k = 0; k < decls.size(); ++k) {
      LoggedSignal ls;
      ls.name = lr.name + "." + decls[k].name;
      ls.address = flat_[b].qid + "." + decls[k].name;
      ls.offset = out_->tables.slot_offset[slot_begin + static_cast<int>(k)];
      const int n = out_->tables.slot_size[slot_begin + static_cast<int>(k)];
      ls.shape = Shape{n, 1};
      ls.buffer = buffer;
      if (n == 1) {
        ls.columns.push_back(ls.name);
      } else {
        for (int j = 0; j < n; ++j) ls.columns.push_back(ls.name + "[" + std::to_string(j + 1) + "]");
      }
      bool clash = false;
      for (const auto& col : ls.columns)
        if (!seen.insert(col).second) {
          error(lr.loc, "log column '" + col + "' is already used", "give the log a unique name");
          clash = true;
        }
      if (!clash && n > 0) out_->logs.push_back(std::move(ls));
    }
  };
  add(blk.states(), L.state_slot_begin, LoggedSignal::Buffer::kStates);
  add(blk.discrete_states(), L.discrete_slot_begin, LoggedSignal::Buffer::kDiscreteStates);
}

}  // namespace engine::compile_detail
