#include "engine/compiling/jacobian_pattern.h"

#include <algorithm>

namespace engine {

bool jacobian_pattern(const CompiledDiagram& cd, std::vector<int>& colptr, std::vector<int>& rows,
                      std::size_t max_entries) {
  const EvalTables& tab = cd.tables;
  const int nb = cd.num_blocks();
  colptr.clear();
  rows.clear();
  const int num_outputs = static_cast<int>(tab.output_offset.size());
  const int num_inputs = static_cast<int>(tab.input_offset.size());

  // Outputs recomputed in minor evaluations; the block of each input.
  std::vector<char> minor(static_cast<std::size_t>(num_outputs), 0);
  for (const int i : cd.minor_order) {
    const ExecEntry& e = cd.order[i];
    minor[tab.blocks[e.block].output_begin + e.output] = 1;
  }
  std::vector<int> input_block(static_cast<std::size_t>(num_inputs), 0);
  for (int b = 0; b < nb; ++b) {
    const BlockLayout& L = tab.blocks[b];
    for (std::size_t i = 0; i < L.block->inputs().size(); ++i)
      input_block[L.input_begin + static_cast<int>(i)] = b;
  }
  // Output -> inputs it drives (connections), as CSR.
  std::vector<int> cons_ptr(static_cast<std::size_t>(num_outputs) + 1, 0), cons;
  for (const auto& e : cd.edges) ++cons_ptr[tab.blocks[e.from_block].output_begin + e.from_output + 1];
  for (int k = 0; k < num_outputs; ++k) cons_ptr[k + 1] += cons_ptr[k];
  cons.resize(static_cast<std::size_t>(cons_ptr.back()));
  {
    std::vector<int> fill(cons_ptr.begin(), cons_ptr.end() - 1);
    for (const auto& e : cd.edges)
      cons[fill[tab.blocks[e.from_block].output_begin + e.from_output]++] =
          tab.blocks[e.to_block].input_begin + e.to_input;
  }
  // Input -> minor outputs of its block that feed through from it, as CSR (count, then fill).
  std::vector<int> ft_ptr(static_cast<std::size_t>(num_inputs) + 1, 0), ft;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      for (int i = 0; i < num_inputs; ++i) ft_ptr[i + 1] += ft_ptr[i];
      ft.resize(static_cast<std::size_t>(ft_ptr.back()));
      fill.assign(ft_ptr.begin(), ft_ptr.end() - 1);
    }
    for (int b = 0; b < nb; ++b) {
      const BlockLayout& L = tab.blocks[b];
      const auto& outs = L.block->outputs();
      for (std::size_t i = 0; i < L.block->inputs().size(); ++i) {
        const int gi = L.input_begin + static_cast<int>(i);
        for (std::size_t o = 0; o < outs.size(); ++o) {
          const int k = L.output_begin + static_cast<int>(o);
          if (!minor[k] || !outs[o].feedthrough.contains(InputPort{static_cast<int>(i)}))
            continue;
          if (pass == 0)
            ++ft_ptr[gi + 1];
          else
            ft[fill[gi]++] = k;
        }
      }
    }
  }

  std::vector<int> out_seen(static_cast<std::size_t>(num_outputs), -1);
  std::vector<int> dep_seen(static_cast<std::size_t>(nb), -1);
  std::vector<int> queue, deps;
  // Column lists per state block, then expanded per state.
  std::vector<std::vector<int>> block_rows(static_cast<std::size_t>(nb));
  std::size_t entries = 0;
  for (const int b : cd.state_blocks) {
    const BlockLayout& L = tab.blocks[b];
    queue.clear();
    deps.clear();
    deps.push_back(b);  // own derivatives: conservatively on all own states
    dep_seen[b] = b;
    for (std::size_t o = 0; o < L.block->outputs().size(); ++o) {
      const int k = L.output_begin + static_cast<int>(o);
      if (minor[k]) {
        out_seen[k] = b;
        queue.push_back(k);
      }
    }
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int k = queue[q];
      for (int p = cons_ptr[k]; p < cons_ptr[k + 1]; ++p) {
        const int gi = cons[p];
        const int c = input_block[gi];
        if (tab.blocks[c].x_size > 0 && dep_seen[c] != b) {
          dep_seen[c] = b;
          deps.push_back(c);
        }
        for (int r = ft_ptr[gi]; r < ft_ptr[gi + 1]; ++r) {
          if (out_seen[ft[r]] != b) {
            out_seen[ft[r]] = b;
            queue.push_back(ft[r]);
          }
        }
      }
    }
    std::size_t n_rows = 0;
    for (const int c : deps) n_rows += static_cast<std::size_t>(tab.blocks[c].x_size);
    entries += n_rows * static_cast<std::size_t>(L.x_size);
    if (entries > max_entries)
      return false;
    auto& br = block_rows[b];
    br.reserve(n_rows);
    for (const int c : deps)
      for (int i = 0; i < tab.blocks[c].x_size; ++i) br.push_back(tab.blocks[c].x_begin + i);
    std::sort(br.begin(), br.end());
  }
  // Columns in state order.
  std::vector<int> owner(static_cast<std::size_t>(tab.num_x), -1);
  for (const int b : cd.state_blocks) {
    const BlockLayout& L = tab.blocks[b];
    for (int i = 0; i < L.x_size; ++i) owner[L.x_begin + i] = b;
  }
  colptr.assign(static_cast<std::size_t>(tab.num_x) + 1, 0);
  rows.reserve(entries);
  for (int j = 0; j < tab.num_x; ++j) {
    if (owner[j] >= 0) {
      const auto& br = block_rows[owner[j]];
      rows.insert(rows.end(), br.begin(), br.end());
    }
    colptr[j + 1] = static_cast<int>(rows.size());
  }
  return true;
}

}  // namespace engine
