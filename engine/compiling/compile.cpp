#include "engine/compiling/compile.h"
#include "engine/infra/suggest.h"

#include <algorithm>
#include <map>
#include <set>
#include <span>
#include <sstream>

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/strong_components.hpp>

#include "engine/infra/huge_pages.h"
#include "engine/compiling/layout.h"
#include "engine/loading/parameters.h"
#include "engine/model/registry.h"
#include "engine/infra/text.h"

namespace engine {
namespace {

using PortGraph = boost::compressed_sparse_row_graph<boost::directedS>;

/// A resolved signal source: output `output` of flat block `block`.
struct Src {
  int block = -1;
  int output = -1;
  bool ok() const { return block >= 0; }
};

/// One diagram instance in the hierarchy being flattened.
struct Scope {
  const Diagram* diagram = nullptr;
  std::string prefix;            ///< "" for the root, "a.b." below
  Scope* parent = nullptr;
  std::string id;                ///< id in the parent ("" for the root)
  SourceLoc loc;                 ///< where the parent declared it
  int first_block = 0;  ///< flat index of the diagram's first block (its blocks are consecutive)
  std::map<std::string, std::unique_ptr<Scope>> children;
  std::vector<Scope*> child_at;  ///< the same, by position in diagram->subsystems()
  /// Inport bindings, set by the parent's connections: name -> (connection in parent).
  std::map<std::string, const Connection*, std::less<>> bindings;
  std::map<std::string, Src, std::less<>> resolved;  ///< memo of resolved inports
  std::set<std::string, std::less<>> resolving;      ///< cycle guard

  std::string qualified(const std::string& local) const { return prefix + local; }
  /// The child scope of subsystem `id` (a hashed look-up), null if there is none.
  Scope* child(std::string_view id) const {
    const int i = diagram->find_subsystem_index(id);
    return i < 0 ? nullptr : child_at[i];
  }
  /// Flat index of the block with local id `local`, -1 if there is none.
  int block(std::string_view local) const {
    const int i = diagram->find_block_index(local);
    return i < 0 ? -1 : first_block + i;
  }
  /// Local ids of blocks (sorted), then of subsystems (sorted), for "did you mean".
  std::vector<std::string> local_names() const {
    std::vector<std::string> names;
    for (const auto& entry : diagram->blocks()) names.push_back(entry.block->id());
    std::sort(names.begin(), names.end());
    for (const auto& [id, _] : children) names.push_back(id);
    return names;
  }
  std::string label() const {
    return parent ? "subsystem '" + prefix.substr(0, prefix.size() - 1) + "'"
                  : "diagram '" + diagram->name() + "'";
  }
};

/// An address split at its dots, without copying: the first two parts ("" when there are
/// fewer), how many parts there are and whether any is empty ("a..b", ".a", "a.").
struct Parts {
  std::string_view first, second;
  std::size_t count = 0;
  bool any_empty = false;
};

Parts split_address(std::string_view s) {
  Parts p;
  std::size_t b = 0;
  for (;;) {
    std::size_t e = b;
    while (e < s.size() && s[e] != '.') ++e;  // ids are short: a plain scan, no call
    const std::string_view part = s.substr(b, e - b);
    if (p.count == 0)
      p.first = part;
    if (p.count == 1)
      p.second = part;
    ++p.count;
    p.any_empty = p.any_empty || part.empty();
    if (e == s.size())
      return p;
    b = e + 1;
  }
}

using text::join;

// The best "did you mean" candidate, "" when none is close: the shared closest_names (one
// implementation, bounded work), with the tolerance the compiler always used.
std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  const auto close =
      closest_names(word, candidates, std::max(2, static_cast<int>(word.size()) / 3), 1);
  return close.empty() ? "" : close.front();
}

// Steps (port to port, level to level) one address may take to reach its block output. The
// loader nests at most 256 levels, and a path goes up and down each at most once, so a real
// diagram stays far below; the limit bounds the work of one resolution (cycles are caught by
// Scope::resolving). resolve_source is a loop: its stack does not grow with the nesting.
constexpr int kMaxResolveSteps = 4096;

class Compiler {
 public:
  explicit Compiler(std::shared_ptr<const Diagram> d) : diagram_(std::move(d)) {}

  std::shared_ptr<const CompiledDiagram> run(const std::vector<LogRequest>& extra_logs);

 private:
  // ---- flattening and resolution -------------------------------------------------------
  void flatten(Scope& scope);
  Src resolve_source(Scope& scope, std::string_view address, const SourceLoc& loc, int depth = 0);
  void connect_all(Scope& scope);
  void error(const SourceLoc& loc, std::string message, std::string hint = "",
             int block = -1, std::string port = "");

  // ---- later phases --------------------------------------------------------------------
  void check_unconnected();
  void infer_shapes();
  void layout();
  void order();
  template <class OutV, class Owner>
  void report_loops(const PortGraph& g, int nv, const std::vector<int>& edge_of_input, OutV out_v,
                    Owner owner);
  void collect_rates();
  void resolve_logs(const std::vector<LogRequest>& extra_logs);
  void resolve_state_log(const LogRequest& lr, const std::map<std::string, int>& by_id,
                         std::set<std::string>& seen);

  std::string port_name(int b, int k, bool output) const {
    const Block& blk = *flat_[b].block;
    return flat_[b].qid + "." + (output ? blk.outputs()[k].name : blk.inputs()[k].name);
  }
  std::string describe_block(int b) const {
    return "block '" + flat_[b].qid + "' (" + flat_[b].block->type() + ")";
  }

  // Blocks and connections point at their declarations (the diagram outlives the compiler).
  struct Flat {
    const Block* block;
    std::string qid;
    const SourceLoc* loc;
  };
  struct FlatEdge {
    Src src;
    int dst_block, dst_input;
    const Connection* conn;
    const SourceLoc& loc() const { return conn->loc; }
    /// "connect 'a.out' -> 'b.in'"
    std::string text() const { return "connect '" + conn->from + "' -> '" + conn->to + "'"; }
  };

  std::shared_ptr<const Diagram> diagram_;
  std::unique_ptr<Scope> root_;
  std::vector<Flat> flat_;
  std::vector<FlatEdge> edges_;
  // Per-port tables, flat (one array each, no allocation per block): the ports of block b are
  // [in_base_[b], in_base_[b + 1]) and [out_base_[b], out_base_[b + 1]).
  std::vector<int> in_base_, out_base_;
  /// Per input: index into edges_, -1 (not connected) or kUnresolved (connected, but its source
  /// did not resolve and was reported).
  std::vector<int> driver_;
  static constexpr int kUnresolved = -2;
  std::vector<Shape> in_shape_, out_shape_;
  int& driver(int b, int k) { return driver_[in_base_[b] + k]; }
  Shape& in_shape(int b, int k) { return in_shape_[in_base_[b] + k]; }
  Shape& out_shape(int b, int k) { return out_shape_[out_base_[b] + k]; }
  std::span<Shape> ins(int b) {
    return {in_shape_.data() + in_base_[b], in_shape_.data() + in_base_[b + 1]};
  }
  std::span<Shape> outs(int b) {
    return {out_shape_.data() + out_base_[b], out_shape_.data() + out_base_[b + 1]};
  }
  std::vector<Diagnostic> problems_;
  bool resolve_limit_reported_ = false;
  std::shared_ptr<CompiledDiagram> out_ = std::make_shared<CompiledDiagram>();
};

void Compiler::error(const SourceLoc& loc, std::string message, std::string hint, int block,
                     std::string port) {
  Diagnostic d;
  d.loc = loc;
  if (block >= 0) {
    d.block = flat_[block].qid;
    d.block_type = flat_[block].block->type();
  }
  d.port = std::move(port);
  d.message = std::move(message);
  d.hint = std::move(hint);
  problems_.push_back(std::move(d));
}

void Compiler::flatten(Scope& scope) {
  scope.first_block = static_cast<int>(flat_.size());
  for (const auto& entry : scope.diagram->blocks()) {
    flat_.push_back({entry.block.get(), scope.qualified(entry.block->id()), &entry.loc});
  }
  for (const auto& sub : scope.diagram->subsystems()) {
    auto child = std::make_unique<Scope>();
    child->diagram = sub.diagram.get();
    child->prefix = scope.qualified(sub.id) + ".";
    child->parent = &scope;
    child->id = sub.id;
    child->loc = sub.loc;
    Scope& ref = *child;
    scope.child_at.push_back(&ref);
    scope.children[sub.id] = std::move(child);
    flatten(ref);
  }
}

// One loop instead of recursion (a signal may pass through hundreds of nested subsystem
// ports): each turn resolves `address` in `scope` or, when it names an inport, the inport
// `name`; following an outport or a child's address is a tail step, and an inport being
// resolved waits in `pending` for the source its binding resolves to.
Src Compiler::resolve_source(Scope& scope_in, std::string_view address_in, const SourceLoc& loc_in,
                             int depth) {
  struct Pending {
    Scope* scope;
    std::string name;
  };
  std::vector<Pending> pending;  // inports in resolution, outermost first
  Scope* scope = &scope_in;
  // A view into text the diagrams own (a connection's or outport's `from`), never a copy.
  std::string_view address = address_in;
  const SourceLoc* loc = &loc_in;
  bool inport = false;  // this turn resolves the inport `address` of `scope`
  Src result;
  for (;;) {
    if (inport) {
      const std::string_view name = address;
      if (auto it = scope->resolved.find(name); it != scope->resolved.end()) {
        result = it->second;
        break;
      }
      if (!scope->diagram->find_inport(name)) break;
      auto b = scope->bindings.find(name);
      if (b == scope->bindings.end()) {
        const std::string n(name);
        error(scope->parent ? scope->loc : *loc,
              "inport '" + n + "' of " + scope->label() + " is not connected",
              "connect a signal to '" + scope->prefix + n + "' in the enclosing diagram");
        scope->resolved[n] = {};
        break;
      }
      if (scope->resolving.count(name)) {
        error(b->second->loc,
              "inport '" + scope->prefix + std::string(name) +
                  "' is driven, through its subsystem, by itself",
              "a subsystem output that passes an input straight through cannot drive that input");
        break;
      }
      scope->resolving.emplace(name);
      pending.push_back({scope, std::string(name)});
      loc = &b->second->loc;
      address = b->second->from;
      scope = scope->parent;
      ++depth;
      inport = false;
      continue;
    }
    if (depth > kMaxResolveSteps) {
      if (!resolve_limit_reported_)  // one cause, one message
        error(*loc, "address " + text::quote(address) + " does not resolve within " +
                        std::to_string(kMaxResolveSteps) + " steps through subsystem ports",
              "shorten the chain of subsystems the signal passes through");
      resolve_limit_reported_ = true;
      break;
    }
    const Parts parts = split_address(address);
    if (parts.any_empty) {
      error(*loc, "malformed address '" + std::string(address) + "'", "write 'block.port'");
      break;
    }
    if (parts.count == 1) {
      if (scope->diagram->find_inport(address)) {
        inport = true;
        continue;
      }
      std::vector<std::string> names;
      for (const auto& in : scope->diagram->inports()) names.push_back(in.name);
      std::string hint = "a source is 'block.port'";
      if (!names.empty()) hint += ", or one of the inports: " + join(names);
      error(*loc,
            "'" + std::string(address) + "' is neither 'block.port' nor an inport of " +
                scope->label(),
            hint);
      break;
    }
    const std::string_view head = parts.first;
    if (const int b = scope->block(head); b >= 0) {
      const Block& blk = *flat_[b].block;
      if (parts.count > 2) {
        error(*loc, "'" + std::string(address) + "': '" + std::string(head) +
                        "' is a block, not a subsystem");
        break;
      }
      const int k = blk.output_index(parts.second);
      if (k < 0) {
        const std::string port(parts.second);
        std::vector<std::string> outs;
        for (const auto& o : blk.outputs()) outs.push_back(o.name);
        std::string hint;
        if (std::string c = closest(port, outs); !c.empty())
          hint = "did you mean '" + c + "'?";
        std::string msg = "unknown output port '" + port + "' of " + describe_block(b);
        msg += outs.empty() ? " (it has no outputs)" : " (outputs: " + join(outs) + ")";
        if (blk.input_index(port) >= 0)
          msg += "; '" + port + "' is an input";
        error(*loc, msg, hint);
        break;
      }
      result = {b, k};
      break;
    }
    if (Scope* found = scope->child(head)) {
      Scope& child = *found;
      if (parts.count == 2) {
        if (const Outport* op = child.diagram->find_outport(parts.second)) {
          scope = &child;
          address = op->from;
          loc = &op->loc;
          ++depth;
          continue;
        }
        if (child.diagram->find_inport(parts.second)) {
          scope = &child;
          address = parts.second;
          ++depth;
          inport = true;
          continue;
        }
        std::vector<std::string> outs;
        for (const auto& o : child.diagram->outports()) outs.push_back(o.name);
        error(*loc, "subsystem '" + child.prefix.substr(0, child.prefix.size() - 1) +
                        "' has no outport '" + std::string(parts.second) + "'" +
                        (outs.empty() ? "" : " (outports: " + join(outs) + ")"));
        break;
      }
      address = address.substr(head.size() + 1);
      scope = &child;
      ++depth;
      continue;
    }
    const std::vector<std::string> names = scope->local_names();
    std::string hint;
    if (std::string c = closest(std::string(head), names); !c.empty())
      hint = "did you mean '" + c + "'?";
    error(*loc,
          "unknown block or subsystem '" + std::string(head) + "' in " + scope->label() +
              " (address '" + std::string(address) + "')",
          hint);
    break;
  }
  // Every inport on the way resolves to the same source (or to none, after an error).
  for (auto p = pending.rbegin(); p != pending.rend(); ++p) {
    p->scope->resolving.erase(p->name);
    p->scope->resolved[p->name] = result;
  }
  return result;
}

void Compiler::connect_all(Scope& scope) {
  // Subsystem inport bindings first (destinations "sub.in").
  for (const Connection& c : scope.diagram->connections()) {
    const Parts to = split_address(c.to);
    if (to.count != 2)
      continue;
    if (Scope* found = scope.child(to.first)) {
      Scope& child = *found;
      if (!child.diagram->find_inport(to.second)) {
        std::vector<std::string> ins;
        for (const auto& i : child.diagram->inports()) ins.push_back(i.name);
        error(c.loc, "subsystem '" + std::string(to.first) + "' has no inport '" +
                         std::string(to.second) + "'" +
                         (ins.empty() ? "" : " (inports: " + join(ins) + ")"));
        continue;
      }
      if (auto prev = child.bindings.find(to.second); prev != child.bindings.end()) {
        error(c.loc, "inport '" + c.to + "' is driven twice: by '" + prev->second->from +
                         "' (" + prev->second->loc.str() + ") and by '" + c.from + "'",
              "an input has exactly one source; remove one of the connections");
        continue;
      }
      child.bindings.emplace(to.second, &c);
    }
  }
  for (auto& [_, child] : scope.children) connect_all(*child);
  // Block inputs of this scope.
  for (const Connection& c : scope.diagram->connections()) {
    const Parts to = split_address(c.to);
    if (to.count == 2 && scope.child(to.first))
      continue;                                                                 // handled above
    auto text = [&c] { return "connect '" + c.from + "' -> '" + c.to + "'"; };  // for messages
    if (to.count != 2 || to.first.empty() || to.second.empty()) {
      std::string hint = "a destination is 'block.port' or 'subsystem.inport'";
      if (to.count > 2 && scope.child(to.first))
        hint = "connections drive ports of their own level; declare an <inport> in subsystem '" +
               std::string(to.first) + "' and connect to '" + std::string(to.first) + ".<inport>'";
      error(c.loc, text() + ": malformed destination '" + c.to + "'", hint);
      continue;
    }
    const int b = scope.block(to.first);
    if (b < 0) {
      const std::string name(to.first);
      const std::vector<std::string> names = scope.local_names();
      std::string hint;
      if (std::string cl = closest(name, names); !cl.empty())
        hint = "did you mean '" + cl + "'?";
      error(c.loc, text() + ": unknown block '" + name + "' in " + scope.label(), hint);
      continue;
    }
    const Block& blk = *flat_[b].block;
    const int k = blk.input_index(to.second);
    if (k < 0) {
      const std::string port(to.second);
      std::vector<std::string> ins;
      for (const auto& i : blk.inputs()) ins.push_back(i.name);
      std::string msg = text() + ": unknown input port '" + port + "' of " + describe_block(b);
      msg += ins.empty() ? " (it has no inputs)" : " (inputs: " + join(ins) + ")";
      if (blk.output_index(port) >= 0)
        msg += "; '" + port + "' is an output";
      std::string hint;
      if (std::string cl = closest(port, ins); !cl.empty())
        hint = "did you mean '" + cl + "'?";
      error(c.loc, msg, hint, -1, port);
      continue;
    }
    const Src src = resolve_source(scope, c.from, c.loc);
    if (!src.ok()) {
      driver(b, k) = kUnresolved;  // reported already: not "not connected" as well
      continue;
    }
    if (driver(b, k) >= 0) {
      const FlatEdge& prev = edges_[driver(b, k)];
      error(c.loc,
            "input '" + std::string(to.second) + "' of " + describe_block(b) +
                " is driven twice: by '" + port_name(prev.src.block, prev.src.output, true) +
                "' (" + prev.loc().str() + ") and by '" + port_name(src.block, src.output, true) +
                "'",
            "an input has exactly one source; remove one of the connections", -1,
            std::string(to.second));
      continue;
    }
    driver(b, k) = static_cast<int>(edges_.size());
    edges_.push_back({src, b, k, &c});
  }
  // Outports must resolve even when nobody uses them (a typo there is still a typo).
  for (const Outport& op : scope.diagram->outports()) {
    if (scope.parent) resolve_source(scope, op.from, op.loc);
  }
}

void Compiler::check_unconnected() {
  for (int b = 0; b < static_cast<int>(flat_.size()); ++b) {
    for (int k = 0; k < in_base_[b + 1] - in_base_[b]; ++k) {
      if (driver(b, k) == -1) {
        const Block& blk = *flat_[b].block;
        error(*flat_[b].loc, "input '" + blk.inputs()[k].name + "' is not connected",
              "every input needs a source; connect '" + port_name(b, k, false) + "'", b,
              blk.inputs()[k].name);
      }
    }
  }
}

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

void Compiler::layout() {
  EvalTables& t = out_->tables;
  const int nb = static_cast<int>(flat_.size());
  t.blocks.resize(nb);
  const std::size_t num_in = in_shape_.size(), num_out = out_shape_.size();
  t.input_offset.reserve(num_in);
  t.input_shape.reserve(num_in);
  t.output_offset.reserve(num_out);
  t.output_shape.reserve(num_out);
  out_->edges.reserve(edges_.size());
  // Outputs first: their offsets are needed for the inputs.
  for (int b = 0; b < nb; ++b) {
    BlockLayout& L = t.blocks[b];
    L.block = flat_[b].block;
    L.id = flat_[b].qid;
    L.loc = *flat_[b].loc;
    L.output_begin = static_cast<int>(t.output_offset.size());
    for (const Shape& s : outs(b)) {
      t.output_offset.push_back(t.num_signals);
      t.output_shape.push_back(s);
      t.num_signals += std::max(0, s.size());
    }
  }
  for (int b = 0; b < nb; ++b) {
    BlockLayout& L = t.blocks[b];
    L.input_begin = static_cast<int>(t.input_offset.size());
    for (int k = 0; k < in_base_[b + 1] - in_base_[b]; ++k) {
      const int e = driver(b, k);
      int offset = 0;
      if (e >= 0) {
        const BlockLayout& S = t.blocks[edges_[e].src.block];
        offset = t.output_offset[S.output_begin + edges_[e].src.output];
      }
      t.input_offset.push_back(offset);
      t.input_shape.push_back(in_shape(b, k));
    }
  }
  // States, memory and zero crossings.
  detail::InitialValues init;
  for (int b = 0; b < nb; ++b) {
    BlockLayout& L = t.blocks[b];
    std::vector<std::string> errors;
    detail::place_slots(t, L, *flat_[b].block, ins(b), outs(b), flat_[b].qid, init, errors);
    for (const auto& m : errors) error(*flat_[b].loc, m, "", b);
    if (L.x_size > 0) out_->state_blocks.push_back(b);
    if (L.g_size > 0) out_->zc_blocks.push_back(b);
    // update_major can write only memory, continuous and discrete states (MajorStep), so
    // every block that has one of them is called; see Block::update_major.
    if ((L.mem_size > 0 || L.x_size > 0 || L.xd_size > 0) &&
        flat_[b].block->updates_at_major_steps())
      out_->major_blocks.push_back(b);
  }
  std::vector<double>& x0 = init.x;
  std::vector<double>& xd0 = init.xd;
  std::vector<double>& mem0 = init.mem;
  out_->state_names = std::move(init.state_names);
  t.num_x = static_cast<int>(x0.size());
  t.num_xd = static_cast<int>(xd0.size());
  t.num_mem = static_cast<int>(mem0.size());
  out_->x0 = Eigen::Map<Eigen::VectorXd>(x0.data(), static_cast<Eigen::Index>(x0.size()));
  out_->xd0 = Eigen::Map<Eigen::VectorXd>(xd0.data(), static_cast<Eigen::Index>(xd0.size()));
  out_->mem0 = Eigen::Map<Eigen::VectorXd>(mem0.data(), static_cast<Eigen::Index>(mem0.size()));
  for (const FlatEdge& e : edges_)
    out_->edges.push_back({e.src.block, e.src.output, e.dst_block, e.dst_input, e.loc()});
}

void Compiler::collect_rates() {
  std::map<std::pair<double, double>, int> rate_index;
  for (int b = 0; b < static_cast<int>(flat_.size()); ++b) {
    const SampleTime& st = flat_[b].block->sample_time();
    BlockLayout& L = out_->tables.blocks[b];
    if (st.kind == SampleTime::Kind::kConstant) {
      L.rate = -2;
      if (!flat_[b].block->inputs().empty())
        error(*flat_[b].loc, "a block with constant sample time cannot have inputs", "", b);
      continue;
    }
    if (!st.is_discrete()) continue;
    if (!(st.period > 0.0) || !(st.offset >= 0.0) || !(st.offset < st.period)) {
      error(*flat_[b].loc,
            "sample time needs period > 0 and 0 <= offset < period, got period " +
                format_double(st.period) + " s, offset " + format_double(st.offset) + " s",
            "", b);
      continue;
    }
    // Rates in order of first use; period and offset are finite here, so `<` is a strict order.
    const auto [it, is_new] = rate_index.try_emplace({st.period, st.offset},
                                                      static_cast<int>(out_->rates.size()));
    const int r = it->second;
    if (is_new) {
      out_->rates.push_back({st.period, st.offset});
      out_->discrete_blocks.emplace_back();
    }
    L.rate = r;
    out_->discrete_blocks[r].push_back(b);
  }
}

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
template <class OutV, class Owner>
void Compiler::report_loops(const PortGraph& g, int nv, const std::vector<int>& edge_of_input,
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

std::shared_ptr<const CompiledDiagram> Compiler::run(const std::vector<LogRequest>& extra_logs) {
  root_ = std::make_unique<Scope>();
  root_->diagram = diagram_.get();
  flatten(*root_);
  const std::size_t nb = flat_.size();
  in_base_.assign(nb + 1, 0);
  out_base_.assign(nb + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    in_base_[b + 1] = in_base_[b] + static_cast<int>(flat_[b].block->inputs().size());
    out_base_[b + 1] = out_base_[b] + static_cast<int>(flat_[b].block->outputs().size());
  }
  driver_.assign(static_cast<std::size_t>(in_base_[nb]), -1);
  connect_all(*root_);
  check_unconnected();
  // Shapes need every connection; go on only if resolution succeeded.
  if (problems_.empty()) infer_shapes();
  if (problems_.empty()) {
    layout();
    collect_rates();
    order();
    resolve_logs(extra_logs);
  }
  if (!problems_.empty()) throw DiagramError(std::move(problems_));
  out_->source = diagram_;
  out_->name = diagram_->name();
  out_->file = diagram_->file();
  out_->plan = build_plan(*out_);
  return out_;
}

}  // namespace

int CompiledDiagram::find_block(const std::string& qualified_id) const {
  for (int b = 0; b < num_blocks(); ++b)
    if (tables.blocks[b].id == qualified_id) return b;
  return -1;
}

std::pair<int, int> CompiledDiagram::find_output(const std::string& address) const {
  const auto dot = address.rfind('.');
  if (dot != std::string::npos) {
    const int b = find_block(address.substr(0, dot));
    if (b >= 0) {
      const int k = tables.blocks[b].block->output_index(address.substr(dot + 1));
      if (k >= 0) return {b, k};
    }
  }
  Diagnostic d;
  d.loc.file = file;
  d.message = "no output '" + address + "' in the flattened diagram";
  throw DiagramError(d);
}

std::shared_ptr<const CompiledDiagram> compile(std::shared_ptr<const Diagram> diagram) {
  return compile(std::move(diagram), {});
}

std::shared_ptr<const CompiledDiagram> compile(std::shared_ptr<const Diagram> diagram,
                                               const std::vector<LogRequest>& extra_logs) {
  ENGINE_DEMAND(diagram != nullptr);
  // About 150-350 heap bytes per block (bench/bench_scaling): a large compile fills THP-advised
  // memory (engine/infra/huge_pages.h).
  const std::size_t blocks = diagram->parameters != nullptr ? diagram->parameters->blocks().size()
                                                            : diagram->blocks().size();
  const HugeHeap heap(400 * blocks);
  Compiler c(std::move(diagram));
  return c.run(extra_logs);
}

}  // namespace engine
