#include "engine/reinit.h"

#include <unordered_map>

#include "engine/layout.h"
#include "engine/parameters.h"
#include "engine/plan.h"

namespace engine {

namespace {

// The flattened blocks of `d` by qualified id (the ids compile() gives them).
void collect(const Diagram& d, const std::string& prefix,
             std::unordered_map<std::string, const Block*>& out) {
  for (const auto& e : d.blocks()) out[prefix + e.block->id()] = e.block.get();
  for (const auto& s : d.subsystems()) collect(*s.diagram, prefix + s.id + ".", out);
}

bool same_feedthrough(const Feedthrough& a, const Feedthrough& b) {
  return a.is_all() == b.is_all() && a.ports() == b.ports();
}

bool same_rule(const std::optional<SizeRule>& a, const std::optional<SizeRule>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  return a->kind == b->kind && a->index == b->index && a->factor == b->factor;
}

// "" when the declared interfaces agree, else what differs.
std::string interface_difference(const Block& a, const Block& b) {
  if (a.type() != b.type()) return "type " + a.type() + " became " + b.type();
  if (a.inputs().size() != b.inputs().size()) return "number of inputs changed";
  for (std::size_t k = 0; k < a.inputs().size(); ++k)
    if (a.inputs()[k].name != b.inputs()[k].name || !(a.inputs()[k].shape == b.inputs()[k].shape))
      return "input '" + a.inputs()[k].name + "' changed";
  if (a.outputs().size() != b.outputs().size()) return "number of outputs changed";
  for (std::size_t k = 0; k < a.outputs().size(); ++k) {
    const auto &x = a.outputs()[k], &y = b.outputs()[k];
    if (x.name != y.name || !(x.shape == y.shape) || !same_feedthrough(x.feedthrough, y.feedthrough))
      return "output '" + x.name + "' changed";
  }
  auto states = [](const std::vector<Block::StateDecl>& p, const std::vector<Block::StateDecl>& q) {
    if (p.size() != q.size()) return false;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p[k].name != q[k].name || !same_rule(p[k].size, q[k].size) ||
          (!p[k].size && p[k].x0.size() != q[k].x0.size()))
        return false;
    return true;
  };
  if (!states(a.states(), b.states())) return "continuous states changed";
  if (!states(a.discrete_states(), b.discrete_states())) return "discrete states changed";
  if (a.modes().size() != b.modes().size()) return "memory changed";
  for (std::size_t k = 0; k < a.modes().size(); ++k)
    if (a.modes()[k].name != b.modes()[k].name || !same_rule(a.modes()[k].size, b.modes()[k].size))
      return "memory changed";
  if (a.zero_crossings().size() != b.zero_crossings().size()) return "zero crossings changed";
  for (std::size_t k = 0; k < a.zero_crossings().size(); ++k)
    if (!same_rule(a.zero_crossings()[k].size, b.zero_crossings()[k].size))
      return "zero crossings changed";
  const SampleTime &s = a.sample_time(), &t = b.sample_time();
  if (s.kind != t.kind || s.period != t.period || s.offset != t.offset)
    return "sample time " + s.str() + " became " + t.str();
  if (a.caches().size() != b.caches().size()) return "number of caches changed";
  return "";
}

}  // namespace

std::shared_ptr<const CompiledDiagram> reinitialize(const CompiledDiagram& compiled,
                                                    std::shared_ptr<const Diagram> fresh,
                                                    ReinitReport* report) {
  ReinitReport local;
  ReinitReport& rep = report ? *report : local;
  rep = {};
  std::unordered_map<std::string, const Block*> blocks;
  collect(*fresh, "", blocks);
  const EvalTables& old = compiled.tables;
  if (static_cast<int>(blocks.size()) != compiled.num_blocks()) {
    rep.why = "the number of blocks changed";
    return nullptr;
  }
  auto cd = std::make_shared<CompiledDiagram>(compiled);
  EvalTables scratch;  // slots placed again for the fresh blocks
  detail::InitialValues init;
  for (int b = 0; b < compiled.num_blocks(); ++b) {
    const BlockLayout& L = old.blocks[b];
    auto it = blocks.find(L.id);
    const std::string who = "block '" + L.id + "' (" + L.block->type() + ")";
    if (it == blocks.end()) {
      rep.why = who + " is gone";
      return nullptr;
    }
    const Block& nb = *it->second;
    if (std::string d = interface_difference(*L.block, nb); !d.empty()) {
      rep.why = who + ": " + d;
      return nullptr;
    }
    std::vector<Shape> in(old.input_shape.begin() + L.input_begin,
                          old.input_shape.begin() + L.input_begin + nb.inputs().size());
    std::vector<Shape> out(old.output_shape.begin() + L.output_begin,
                           old.output_shape.begin() + L.output_begin + nb.outputs().size());
    SizeContext ctx(nb, in, out, /*final_pass=*/true);
    nb.infer_sizes(ctx);
    if (!ctx.errors().empty() || ctx.changed()) {
      rep.why = who + ": " + (ctx.errors().empty() ? "port sizes changed" : ctx.errors().front());
      return nullptr;
    }
    BlockLayout M = L;
    std::vector<std::string> errors;
    detail::place_slots(scratch, M, nb, in, out, L.id, init, errors);
    if (!errors.empty() || M.x_begin != L.x_begin || M.x_size != L.x_size ||
        M.xd_begin != L.xd_begin || M.xd_size != L.xd_size || M.mem_begin != L.mem_begin ||
        M.mem_size != L.mem_size || M.g_begin != L.g_begin || M.g_size != L.g_size ||
        M.state_slot_begin != L.state_slot_begin || M.zc_slot_begin != L.zc_slot_begin) {
      rep.why = who + ": " + (errors.empty() ? "state sizes changed" : errors.front());
      return nullptr;
    }
    cd->tables.blocks[b].block = &nb;
  }
  if (scratch.slot_offset != old.slot_offset || scratch.slot_size != old.slot_size) {
    rep.why = "state slot sizes changed";
    return nullptr;
  }
  cd->x0 = Eigen::Map<Eigen::VectorXd>(init.x.data(), static_cast<Eigen::Index>(init.x.size()));
  cd->xd0 = Eigen::Map<Eigen::VectorXd>(init.xd.data(), static_cast<Eigen::Index>(init.xd.size()));
  cd->mem0 = Eigen::Map<Eigen::VectorXd>(init.mem.data(), static_cast<Eigen::Index>(init.mem.size()));
  cd->state_names = std::move(init.state_names);
  // Which blocks' resolved attributes changed (for the report): one pass over the entries.
  const Diagram& before = *compiled.source;
  if (before.parameters && fresh->parameters) {
    std::unordered_map<std::string, bool> changed;  // block qid -> some attribute changed
    for (const auto& e : fresh->parameters->entries()) {
      if (e.kind != ParameterEntry::Kind::kAttribute) continue;
      const ParameterEntry* was = before.parameters->find(e.path);
      bool& c = changed[e.path.substr(0, e.path.rfind('.'))];
      c = c || !was || was->value != e.value;
    }
    for (const auto& [qid, c] : changed) rep.changed_blocks += c;
  }
  cd->source = std::move(fresh);
  // The plan's kernel descriptors point at the blocks' own parameter arrays: rebuild it over
  // the swapped-in blocks (linear in the order; the graph compile is not re-run).
  cd->plan = build_plan(*cd);
  rep.blocks = compiled.num_blocks();
  return cd;
}

}  // namespace engine
