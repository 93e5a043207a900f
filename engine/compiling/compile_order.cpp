// Execution order and algebraic loops, on the port-level dependency graph.

#include <algorithm>
#include <set>
#include <sstream>
#include <utility>

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/strong_components.hpp>

#include "engine/compiling/compile_passes.h"

namespace engine::compile_detail {

namespace {

using PortGraph = boost::compressed_sparse_row_graph<boost::directedS>;

}  // namespace

// In: the edges, each output's declared feedthrough, every block's rate. Out: every output in
// execution order, dependencies first, and the outputs computed at every evaluation
// (minor_order); or, when the port graph has a cycle, every algebraic loop as a problem
// (report_loops). Linear in ports + connections + feedthrough arcs.
void Compiler::order() {
  const int nb = static_cast<int>(flat_.size());
  // Vertices: per block its inputs, then its outputs.
  auto base = [&](int b) { return in_base_[b] + out_base_[b]; };
  const int nv = base(nb);
  auto in_v = [&](int b, int k) { return base(b) + k; };
  auto out_v = [&](int b, int k) { return base(b) + (in_base_[b + 1] - in_base_[b]) + k; };
  // Arcs in the order they are declared: connections (output -> input), then per block and
  // output the feedthrough arcs (input -> output), each once. The graph keeps, per vertex, its
  // out-arcs in this order, which fixes the order the searches below visit them in.
  std::vector<std::pair<int, int>> arcs;
  arcs.reserve(edges_.size() + static_cast<std::size_t>(nv));
  std::vector<int> edge_of_input(nv, -1);  // which connection drives an input (loop reports)
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
    const FlatEdge& fe = edges_[e];
    arcs.emplace_back(out_v(fe.src.block, fe.src.output), in_v(fe.dst_block, fe.dst_input));
    edge_of_input[in_v(fe.dst_block, fe.dst_input)] = e;
  }
  std::vector<int> ports;
  for (int b = 0; b < nb; ++b) {
    const Block& blk = *flat_[b].block;
    const int nin = in_base_[b + 1] - in_base_[b];
    for (int o = 0; o < static_cast<int>(blk.outputs().size()); ++o) {
      const Feedthrough& ft = blk.outputs()[o].feedthrough;
      ports.clear();
      if (ft.is_all()) {
        for (int i = 0; i < nin; ++i) ports.push_back(i);
      } else {
        for (InputPort p : ft.ports())
          if (p.index >= 0 && p.index < nin) ports.push_back(p.index);
        std::sort(ports.begin(), ports.end());
        ports.erase(std::unique(ports.begin(), ports.end()), ports.end());
      }
      for (int i : ports) arcs.emplace_back(in_v(b, i), out_v(b, o));
    }
  }
  // Stable counting sort by source: compressed rows, out-arcs of each vertex in declared order.
  std::vector<int> start(nv + 1, 0), target(arcs.size());
  for (const auto& a : arcs) ++start[a.first + 1];
  for (int v = 0; v < nv; ++v) start[v + 1] += start[v];
  {
    std::vector<int> next(start.begin(), start.end() - 1);
    for (const auto& a : arcs) target[next[a.first]++] = a.second;
  }
  arcs.clear();
  arcs.shrink_to_fit();

  std::vector<int> vertex_block(nv);  // owner block of every vertex
  for (int b = 0; b < nb; ++b)
    std::fill(vertex_block.begin() + base(b), vertex_block.begin() + base(b + 1), b);
  auto owner = [&](int v) {
    const int b = vertex_block[v];
    return std::pair<int, int>{b, v - base(b)};
  };

  // The depth-first search of boost::topological_sort (roots and out-arcs in index order,
  // vertices in the order they finish), on the compressed rows with an 8-byte frame per level:
  // a 100k-block chain is one path 200k ports deep, and boost's frames grew to 25 MB.
  std::vector<int> rev;
  rev.reserve(static_cast<std::size_t>(nv));
  bool cycle = false;
  {
    std::vector<char> color(nv, 0);         // white, gray (on the path), black (finished)
    std::vector<std::pair<int, int>> path;  // vertex, its next out-arc
    for (int root = 0; root < nv && !cycle; ++root) {
      if (color[root] != 0)
        continue;
      color[root] = 1;
      path.emplace_back(root, start[root]);
      while (!path.empty()) {
        auto& [u, arc] = path.back();
        if (arc == start[u + 1]) {
          color[u] = 2;
          rev.push_back(u);
          path.pop_back();
          continue;
        }
        const int v = target[arc++];
        if (color[v] == 0) {
          color[v] = 1;
          path.emplace_back(v, start[v]);  // `u` and `arc` are not used after this
        } else if (color[v] == 1) {
          cycle = true;  // a back arc
          break;
        }
      }
    }
  }
  if (cycle) {  // report every algebraic loop, on the boost graph of the same arcs
    std::vector<std::pair<int, int>> sorted;
    sorted.reserve(target.size());
    for (int v = 0; v < nv; ++v)
      for (int a = start[v]; a < start[v + 1]; ++a) sorted.emplace_back(v, target[a]);
    const PortGraph g(boost::edges_are_sorted, sorted.begin(), sorted.end(),
                      static_cast<std::size_t>(nv));
    report_loops(g, nv, edge_of_input, out_v, owner);
    return;
  }
  for (auto it = rev.rbegin(); it != rev.rend(); ++it) {
    auto [b, k] = owner(*it);
    const int nin = in_base_[b + 1] - in_base_[b];
    if (k < nin) continue;
    const int rate = out_->tables.blocks[b].rate;
    if (rate == -1) out_->minor_order.push_back(static_cast<int>(out_->order.size()));
    out_->order.push_back({b, k - nin, rate});
  }
}

// Every strongly connected component of more than one port vertex is an algebraic loop (the
// graph has no self-arcs); reported in the order of the components.
template <class Graph, class OutV, class Owner>
void Compiler::report_loops(const Graph& g, int nv, const std::vector<int>& edge_of_input,
                            OutV out_v, Owner owner) {
  std::vector<int> component(nv);
  const int ncomp = boost::strong_components(
      g, boost::make_iterator_property_map(component.begin(),
                                           boost::get(boost::vertex_index, g)));
  std::vector<int> comp_size(ncomp, 0);
  for (int c : component) ++comp_size[c];
  // The vertices of each loop, in vertex order.
  std::vector<int> loop_of(ncomp, -1);
  std::vector<std::vector<int>> loop_vertices;
  for (int c = 0; c < ncomp; ++c) {
    if (comp_size[c] < 2) continue;
    loop_of[c] = static_cast<int>(loop_vertices.size());
    loop_vertices.emplace_back();
  }
  for (int v = 0; v < nv; ++v)
    if (loop_of[component[v]] >= 0) loop_vertices[loop_of[component[v]]].push_back(v);
  for (int c = 0; c < ncomp; ++c) {
    if (comp_size[c] < 2) continue;
    std::set<int> blocks_in;
    std::ostringstream lines;
    for (int v : loop_vertices[loop_of[c]]) {
      auto [b, k] = owner(v);
      blocks_in.insert(b);
      const int nin = static_cast<int>(flat_[b].block->inputs().size());
      if (k >= nin || edge_of_input[v] < 0) continue;  // report per driven input
      const FlatEdge& fe = edges_[edge_of_input[v]];
      const Block& blk = *flat_[b].block;
      std::string through;
      for (int o = 0; o < static_cast<int>(blk.outputs().size()); ++o)
        if (component[out_v(b, o)] == c && blk.outputs()[o].feedthrough.contains(InputPort{k}))
          through = port_name(b, o, true);
      lines << "\n  " << (fe.loc().line > 0 ? "line " + std::to_string(fe.loc().line) : "?")
            << "  '" << port_name(fe.src.block, fe.src.output, true) << "' -> '"
            << port_name(b, k, false) << "'   ('" << port_name(b, k, false)
            << "' feeds through to '" << through << "')";
    }
    std::vector<std::string> names;
    for (int b : blocks_in) names.push_back("'" + flat_[b].qid + "' (" + flat_[b].block->type() + ")");
    Diagnostic d;
    d.loc.file = diagram_->file().empty() ? diagram_->name() : diagram_->file();
    d.message = "algebraic loop through " + std::to_string(blocks_in.size()) + " block" +
                (blocks_in.size() == 1 ? "" : "s") + ": " + join(names) + lines.str();
    d.hint = "put a block with state in the loop (Integrator, UnitDelay, ...), or narrow a "
             "block's declared feedthrough";
    problems_.push_back(std::move(d));
  }
}

}  // namespace engine::compile_detail
