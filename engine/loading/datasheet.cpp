#include "engine/loading/datasheet.h"

#include <map>
#include "engine/loading/create_block.h"

#include "engine/loading/attributes.h"
#include "engine/loading/expression.h"

namespace engine {

bool plain_size(const std::string& size) {
  if (size.empty()) return false;
  for (const char c : size)
    if (!(c == 'x' || (c >= '0' && c <= '9'))) return false;
  return size.front() != 'x' && size.back() != 'x';
}

bool in_port_family(const std::string& family, const std::string& port) {
  const auto dots = family.find("..");
  if (dots == std::string::npos) return false;
  std::string prefix = family.substr(0, dots);
  while (!prefix.empty() && prefix.back() >= '0' && prefix.back() <= '9') prefix.pop_back();
  if (port == prefix) return true;
  return port.rfind(prefix, 0) == 0 && port.size() > prefix.size() &&
         port.find_first_not_of("0123456789", prefix.size()) == std::string::npos;
}

std::string port_unit(const std::string& unit) { return unit.empty() ? "-" : unit; }

std::unique_ptr<Block> example_block(const Registry& reg, const std::string& type) {
  const Registry::Entry* e = reg.find(type);
  ENGINE_DEMAND(e != nullptr);
  Attributes::Raw raw;
  for (const ParamDoc& p : e->doc.params)
    if (p.default_value.empty()) raw.emplace_back(p.name, p.example);
  const ExpressionScope scope;
  Attributes attrs("example", type, raw, scope);
  return create_block(reg, type, "example", attrs);
}

std::vector<PortDoc> declared_port_rows(const BlockDoc& doc, const Block& block) {
  auto documented = [&](const std::string& dir, const std::string& name) -> const PortDoc* {
    for (const PortDoc& p : doc.ports)
      if (p.dir == dir && p.name == name) return &p;
    for (const PortDoc& p : doc.ports)
      if (p.dir == dir && in_port_family(p.name, name)) return &p;
    return nullptr;
  };
  std::vector<PortDoc> rows;
  auto row = [&](const std::string& dir, const std::string& name, const Shape& shape,
                 const std::string& unit, const std::string& description,
                 const std::string& size_rule) {
    const PortDoc* d = documented(dir, name);
    PortDoc r;
    r.name = name;
    r.dir = dir;
    // The declared size; where the doc states a parametric size ("n", "as in", "1 or n"),
    // which the example instance fixed to one number, the doc's wording is kept (the
    // datasheet self-test checks that a plain-number doc size equals the declared one).
    r.size = shape.known() ? shape.str() : "inherited";
    if (!size_rule.empty())
      r.size = size_rule;
    else if (d && !d->size.empty() && !plain_size(d->size))
      r.size = d->size;
    r.unit = unit.empty() && d ? port_unit(d->unit) : port_unit(unit);
    r.description = !description.empty() ? description : (d ? d->description : "");
    rows.push_back(std::move(r));
  };
  for (const auto& in : block.inputs())
    row("in", in.name, in.shape, in.unit, in.description, in.size_rule);
  for (const auto& out : block.outputs())
    row("out", out.name, out.shape, out.unit, out.description, out.size_rule);
  // Optional ports the example instance does not declare, as documented.
  for (const PortDoc& p : doc.ports) {
    bool declared = false;
    for (const PortDoc& r : rows)
      declared = declared || (r.dir == p.dir && (r.name == p.name || in_port_family(p.name, r.name)));
    if (!declared) rows.push_back(p);
  }
  return rows;
}

std::string block_table_markdown(const Registry& reg) {
  auto cell = [](const std::string& s) {
    std::string out;
    for (const char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out.empty() ? std::string("-") : out;
  };
  std::map<std::string, std::vector<std::string>> by_category;
  for (const std::string& t : reg.types()) by_category[reg.find(t)->doc.category].push_back(t);
  std::string s;
  for (const auto& [category, types] : by_category) {
    s += "\n## " + category + "\n\n| type | what it does | reference | declared in |\n|---|---|---|---|\n";
    for (const std::string& t : types) {
      const Registry::Entry* e = reg.find(t);
      s += "| `" + t + "` | " + cell(e->doc.summary) + " | " + cell(e->doc.reference) + " | " +
           (e->declared_in.empty() ? "-" : "`" + e->declared_in + "`") + " |\n";
    }
  }
  return s;
}

std::string format_datasheet(const Registry& reg, const std::string& type) {
  const Registry::Entry* e = reg.find(type);
  ENGINE_DEMAND(e != nullptr);
  BlockDoc doc = e->doc;
  try {
    const auto block = example_block(reg, type);
    doc.ports = declared_port_rows(e->doc, *block);
  } catch (const std::exception&) {
    // No example instance (a broken doc; the datasheet self-test fails on it): the rows as
    // written.
  }
  return format_doc(doc);
}

}  // namespace engine
