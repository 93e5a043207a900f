#include "engine/compiling/layout.h"

#include <algorithm>

namespace engine::detail {

void place_slots(EvalTables& t, BlockLayout& L, const Block& blk, std::span<const Shape> in,
                 std::span<const Shape> out, const std::string& qid, InitialValues& init,
                 std::vector<std::string>& errors) {
  auto rule_size = [&](const SizeRule& r) {
    switch (r.kind) {
      case SizeRule::Kind::kFixed: return r.index;
      case SizeRule::Kind::kInput: return std::max(0, in[r.index].size()) * r.factor;
      case SizeRule::Kind::kOutput: return std::max(0, out[r.index].size()) * r.factor;
    }
    return 0;
  };
  auto place_states = [&](const std::vector<Block::StateDecl>& decls, std::vector<double>& values,
                          int& begin, int& size, int& slot_begin, const char* what, bool named) {
    slot_begin = static_cast<int>(t.slot_offset.size());
    begin = static_cast<int>(values.size());
    for (const auto& s : decls) {
      const int n = s.size ? rule_size(*s.size) : static_cast<int>(s.x0.size());
      if (s.x0.size() != n && s.x0.size() != 1) {
        errors.push_back(std::string(what) + " '" + s.name + "' has " + std::to_string(n) +
                         " elements but its initial value has " + std::to_string(s.x0.size()) +
                         "; give one initial value per element, or a single value to broadcast");
      }
      t.slot_offset.push_back(static_cast<int>(values.size()));
      t.slot_size.push_back(n);
      for (int j = 0; j < n; ++j) {
        values.push_back(s.x0.size() == n ? s.x0[j] : (s.x0.size() == 1 ? s.x0[0] : 0.0));
        if (named)
          init.state_names.push_back(qid + "." + s.name +
                                     (n > 1 ? "[" + std::to_string(j + 1) + "]" : ""));
      }
    }
    size = static_cast<int>(values.size()) - begin;
  };
  place_states(blk.states(), init.x, L.x_begin, L.x_size, L.state_slot_begin, "state", true);
  place_states(blk.discrete_states(), init.xd, L.xd_begin, L.xd_size, L.discrete_slot_begin,
               "discrete state", false);
  L.mode_slot_begin = static_cast<int>(t.slot_offset.size());
  L.mem_begin = static_cast<int>(init.mem.size());
  for (const auto& m : blk.modes()) {
    const int n = rule_size(m.size);
    t.slot_offset.push_back(static_cast<int>(init.mem.size()));
    t.slot_size.push_back(n);
    init.mem.insert(init.mem.end(), n, m.initial);
  }
  L.mem_size = static_cast<int>(init.mem.size()) - L.mem_begin;
  L.zc_slot_begin = static_cast<int>(t.slot_offset.size());
  L.g_begin = t.num_g;
  for (const auto& z : blk.zero_crossings()) {
    const int n = rule_size(z.size);
    t.slot_offset.push_back(t.num_g);
    t.slot_size.push_back(n);
    t.num_g += n;
  }
  L.g_size = t.num_g - L.g_begin;
  L.cache_begin = t.num_caches;
  t.num_caches += static_cast<int>(blk.caches().size());
}

}  // namespace engine::detail
