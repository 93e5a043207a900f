#include "engine/diagram.h"

namespace engine {

std::string ExtraElement::get(const std::string& key, const std::string& fallback) const {
  for (const auto& [k, v] : attributes)
    if (k == key) return v;
  return fallback;
}

bool ExtraElement::has(const std::string& key) const {
  for (const auto& kv : attributes)
    if (kv.first == key) return true;
  return false;
}

void Diagram::check_new_id(const std::string& id, const SourceLoc& loc) const {
  Diagnostic d;
  d.loc = loc;
  if (id.empty()) {
    d.message = "empty id";
    throw DiagramError(d);
  }
  if (id.find('.') != std::string::npos) {
    d.message = "id '" + id + "' contains '.', which separates levels of an address";
    d.hint = "use letters, digits and '_' in ids";
    throw DiagramError(d);
  }
  if (find_block(id) || find_subsystem(id)) {
    d.message = "duplicate id '" + id + "' in diagram '" + name_ + "'";
    throw DiagramError(d);
  }
}

void Diagram::add_block(std::unique_ptr<Block> block, SourceLoc loc) {
  ENGINE_DEMAND(block != nullptr);
  check_new_id(block->id(), loc);
  blocks_.push_back({std::move(block), std::move(loc)});
}

Diagram& Diagram::add_subsystem(std::string id, std::unique_ptr<Diagram> sub, SourceLoc loc) {
  ENGINE_DEMAND(sub != nullptr);
  check_new_id(id, loc);
  subsystems_.push_back({std::move(id), std::move(sub), std::move(loc)});
  return *subsystems_.back().diagram;
}

void Diagram::add_inport(std::string name, SourceLoc loc) {
  if (find_inport(name)) {
    Diagnostic d;
    d.loc = loc;
    d.message = "duplicate inport '" + name + "'";
    throw DiagramError(d);
  }
  inports_.push_back({std::move(name), std::move(loc)});
}

void Diagram::add_outport(std::string name, std::string from, SourceLoc loc) {
  if (find_outport(name)) {
    Diagnostic d;
    d.loc = loc;
    d.message = "duplicate outport '" + name + "'";
    throw DiagramError(d);
  }
  outports_.push_back({std::move(name), std::move(from), std::move(loc)});
}

void Diagram::connect(std::string from, std::string to, SourceLoc loc) {
  connections_.push_back({std::move(from), std::move(to), std::move(loc)});
}

void Diagram::log(std::string signal, std::string name, SourceLoc loc) {
  if (name.empty()) name = signal;
  logs_.push_back({std::move(signal), std::move(name), std::move(loc)});
}

void Diagram::log_state(std::string block, std::string name, SourceLoc loc) {
  if (name.empty()) name = block;
  logs_.push_back({"", std::move(name), std::move(loc), std::move(block)});
}

const Block* Diagram::find_block(const std::string& id) const {
  for (const auto& b : blocks_)
    if (b.block->id() == id) return b.block.get();
  return nullptr;
}

const Diagram* Diagram::find_subsystem(const std::string& id) const {
  for (const auto& s : subsystems_)
    if (s.id == id) return s.diagram.get();
  return nullptr;
}

const Inport* Diagram::find_inport(const std::string& name) const {
  for (const auto& p : inports_)
    if (p.name == name) return &p;
  return nullptr;
}

const Outport* Diagram::find_outport(const std::string& name) const {
  for (const auto& p : outports_)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace engine
