// Connection resolution: every connection's two ends, through any number of subsystem ports,
// to an edge from a block output to a block input.

#include <algorithm>

#include "engine/compiling/compile_passes.h"
#include "engine/infra/suggest.h"

namespace engine::compile_detail {

namespace {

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

}  // namespace

// In: the flattened scopes. Out: one edge per connection (source output -> destination
// input), the driver of every input; problems: unknown, malformed, doubly driven or
// unconnected ports. Linear in connections and inputs, times the subsystem levels an address
// passes through (an inport, once resolved, is remembered).
void Compiler::connect() {
  connect_all(*root_);
  check_unconnected();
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

}  // namespace engine::compile_detail
