#include "blocksim/free_inputs.h"

#include <optional>

#include "engine/model/block.h"

namespace blocksim {
namespace {

// Placeholder for a free input: a zero signal of a given shape; stateless, no inputs.
class FreeInput final : public engine::Block {
 public:
  FreeInput(std::string id, engine::Shape shape) : Block(std::move(id), kFreeInputType) {
    declare_output("out", shape, &FreeInput::calc, engine::Feedthrough::all());
  }

 private:
  void calc(const engine::Eval&, engine::VectorRef y) const { y.setZero(); }
};

// Declared shape of the first consumer of address `name` (an inport of `d`) whose input size is
// declared, looking into nested subsystems. Each diagram is visited once per inport (linear).
std::optional<engine::Shape> consumer_shape(const engine::Diagram& d, const std::string& name,
                                            int depth = 0) {
  if (depth > 64) return std::nullopt;
  for (const auto& c : d.connections()) {
    if (c.from != name) continue;
    const auto dot = c.to.find('.');
    if (dot == std::string::npos) continue;
    const std::string id = c.to.substr(0, dot), port = c.to.substr(dot + 1);
    if (const engine::Block* b = d.find_block(id)) {
      for (const auto& in : b->inputs())
        if (in.name == port && in.shape.known()) return in.shape;
    } else if (const engine::Diagram* sub = d.find_subsystem(id)) {
      if (auto s = consumer_shape(*sub, port, depth + 1)) return s;
    }
  }
  return std::nullopt;
}

}  // namespace

FreeInputs with_free_inputs(std::shared_ptr<engine::Diagram> d) {
  FreeInputs out;
  if (d->inports().empty()) {
    out.diagram = std::move(d);
    return out;
  }
  auto w = std::make_shared<engine::Diagram>(d->name() + "_free_inputs");
  w->set_file(d->file());
  w->set_loc(d->loc());
  w->settings = d->settings;
  w->params = d->params;
  w->extras = d->extras;
  w->attributes = d->attributes;
  out.sub_id = d->name();
  std::vector<std::pair<std::string, engine::Shape>> ports;
  for (const auto& in : d->inports()) {
    out.names.push_back(in.name);
    ports.emplace_back(in.name, consumer_shape(*d, in.name).value_or(engine::Shape::scalar()));
  }
  const engine::SourceLoc loc = d->loc();
  std::vector<engine::SourceLoc> locs;
  for (const auto& in : d->inports()) locs.push_back(in.loc);
  auto sub = std::make_unique<engine::Diagram>(std::move(*d));
  w->add_subsystem(out.sub_id, std::move(sub), loc);
  for (std::size_t k = 0; k < ports.size(); ++k) {
    const std::string id = "free_" + ports[k].first;
    w->add_block(std::make_unique<FreeInput>(id, ports[k].second), locs[k]);
    w->connect(id + ".out", out.sub_id + "." + ports[k].first, locs[k]);
  }
  out.diagram = std::move(w);
  return out;
}

}  // namespace blocksim
