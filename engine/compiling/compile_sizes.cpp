// Size inference: the shape of every port, from the connections and each block's size rules.

#include "engine/compiling/compile_passes.h"

namespace engine::compile_detail {

// In: the edges and each block's size rules (Block::infer_sizes). Out: the shape of every
// port; problems: ends of a connection that disagree, shapes left unknown, the blocks' own
// size errors. Linear in ports + connections, as below.
//
// Shapes are inferred as a synchronous fixed point, in rounds: first every connection copies a
// known source shape to an unknown destination, then every block derives what it can from its
// own ports (SizeContext). A block reads and writes only its own ports, so within a round the
// blocks are independent and the result does not depend on the order they are visited in.
// Phase 1 repeats rounds until nothing changes; phase 2 does the same with final_pass() true
// (defaults allowed), so a default is applied only where phase 1 left a shape unknown, and
// applied by every such block in the same round. A last round reports the blocks' errors.
//
// Only what can change is visited: a round propagates the connections whose source became
// known in the previous round and calls the blocks whose ports changed since their last call
// (a block's result depends on its ports alone). Every port changes at most once (from unknown
// to known), so the whole inference is linear in ports + connections, whatever the depth.
void Compiler::infer_shapes() {
  const int nb = static_cast<int>(flat_.size());
  in_shape_.clear();
  out_shape_.clear();
  in_shape_.reserve(driver_.size());
  out_shape_.reserve(out_base_[nb]);
  for (int b = 0; b < nb; ++b) {
    for (const auto& i : flat_[b].block->inputs()) in_shape_.push_back(i.shape);
    for (const auto& o : flat_[b].block->outputs()) out_shape_.push_back(o.shape);
  }
  // Connections leaving each output (compressed rows, in connection order).
  std::vector<int> fanout_begin(out_base_[nb] + 1, 0), fanout(edges_.size());
  for (const FlatEdge& e : edges_) ++fanout_begin[out_base_[e.src.block] + e.src.output + 1];
  for (int k = 0; k < out_base_[nb]; ++k) fanout_begin[k + 1] += fanout_begin[k];
  {
    std::vector<int> fill(fanout_begin.begin(), fanout_begin.end() - 1);
    for (int e = 0; e < static_cast<int>(edges_.size()); ++e)
      fanout[fill[out_base_[edges_[e].src.block] + edges_[e].src.output]++] = e;
  }

  std::vector<int> pending_edges;  // connections to propagate in the next round
  std::vector<int> blocks_now, next_blocks;    // blocks to call this / next round
  std::vector<int> queued(nb, -1);             // round a block is queued for (no duplicates)
  std::vector<char> was_known;
  int round = 0;
  auto queue = [&](int b, int r, std::vector<int>& list) {
    if (queued[b] == r) return;
    queued[b] = r;
    list.push_back(b);
  };
  // One round; returns whether anything changed.
  auto run_round = [&](bool final_pass) {
    ++round;
    bool changed = false;
    blocks_now.swap(next_blocks);  // queued for this round already
    for (int e : pending_edges) {
      const FlatEdge& fe = edges_[e];
      const Shape s = out_shape(fe.src.block, fe.src.output);
      Shape& d = in_shape(fe.dst_block, fe.dst_input);
      if (s.known() && !d.known()) {
        d = s;
        changed = true;
        queue(fe.dst_block, round, blocks_now);
      }
    }
    pending_edges.clear();
    for (std::size_t i = 0; i < blocks_now.size(); ++i) {
      const int b = blocks_now[i];
      const std::span<Shape> outs = this->outs(b);
      was_known.resize(outs.size());
      for (std::size_t k = 0; k < outs.size(); ++k) was_known[k] = outs[k].known();
      SizeContext ctx(*flat_[b].block, ins(b), outs, final_pass);
      flat_[b].block->infer_sizes(ctx);
      if (!ctx.changed()) continue;
      changed = true;
      queue(b, round + 1, next_blocks);
      for (std::size_t k = 0; k < outs.size(); ++k) {
        if (was_known[k] || !outs[k].known()) continue;
        const int o = out_base_[b] + static_cast<int>(k);
        pending_edges.insert(pending_edges.end(), fanout.begin() + fanout_begin[o],
                             fanout.begin() + fanout_begin[o + 1]);
      }
    }
    blocks_now.clear();
    return changed;
  };
  auto all_blocks = [&] {
    for (int b = 0; b < nb; ++b) queue(b, round + 1, next_blocks);
  };
  // The same round limit as a plain sweep would need at most (a guard; never reached).
  const int limit = 4 * nb + 16;
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e) pending_edges.push_back(e);
  all_blocks();
  int n = 0;
  while (run_round(false) && ++n < limit) {
  }
  all_blocks();  // final_pass() differs: every block is asked again
  n = 0;
  while (run_round(true) && ++n < limit) {
  }
  for (int b = 0; b < nb; ++b) {  // one last round reports the blocks' own size errors
    SizeContext ctx(*flat_[b].block, ins(b), outs(b), true);
    flat_[b].block->infer_sizes(ctx);
    for (const auto& m : ctx.errors()) error(*flat_[b].loc, m, "", b);
  }

  for (const FlatEdge& e : edges_) {
    const Shape s = out_shape(e.src.block, e.src.output);
    const Shape d = in_shape(e.dst_block, e.dst_input);
    if (s.known() && d.known() && !(s == d)) {
      const std::string in_name = flat_[e.dst_block].block->inputs()[e.dst_input].name;
      error(e.loc(),
            e.text() + ":\n  input '" + in_name + "' of " + describe_block(e.dst_block) +
                " expects size " + d.str() + ", got " + s.str() + " from '" +
                port_name(e.src.block, e.src.output, true) + "'",
            "", -1, in_name);
    }
  }
  for (int b = 0; b < nb; ++b) {  // from the flat tables; the Block only for a message
    const Block& blk = *flat_[b].block;
    for (int k = 0; k < out_base_[b + 1] - out_base_[b]; ++k) {
      if (!out_shape(b, k).known())
        error(*flat_[b].loc, "cannot infer the size of output '" + blk.outputs()[k].name + "'",
              "connect its inputs, or give the size through the block's parameters", b);
    }
    for (int k = 0; k < in_base_[b + 1] - in_base_[b]; ++k) {
      if (!in_shape(b, k).known() && driver(b, k) >= 0)
        error(*flat_[b].loc, "cannot infer the size of input '" + blk.inputs()[k].name + "'", "",
              b);
    }
  }
}

}  // namespace engine::compile_detail
