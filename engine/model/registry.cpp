#include "engine/model/registry.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <stdexcept>

#include "engine/infra/errors.h"
#include "engine/infra/suggest.h"
#include "engine/infra/text.h"

namespace engine {

namespace {

using text::lower;

// Rows of cells printed as aligned columns, each line indented by `indent`; the last column is
// not padded.
std::string table(const std::vector<std::vector<std::string>>& rows, const std::string& indent) {
  std::vector<std::size_t> width;
  for (const auto& row : rows) {
    if (width.size() < row.size())
      width.resize(row.size(), 0);
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line = indent;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size())
        line += std::string(width[c] - row[c].size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

// Text with every line indented (for multi-line notes and equations).
std::string indented(const std::string& text, const std::string& indent) {
  std::string out = indent;
  for (char c : text) {
    out += c;
    if (c == '\n')
      out += indent;
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == '\n')) out.pop_back();
  return out + "\n";
}

std::string or_dash(const std::string& s) {
  return s.empty() ? "-" : s;
}

}  // namespace

void Registry::add(BlockDoc doc, BlockFactory factory) {
  insert(Entry{std::move(doc), std::move(factory), "", ""});
}

void Registry::add(const BlockType& type) {
  insert(Entry{type.doc, type.factory, type.declared_in, ""});
}

const Registry::Entry* Registry::add_from_plugin(const BlockType& type,
                                                 const std::string& plugin) {
  ENGINE_DEMAND(!type.doc.type.empty());
  ENGINE_DEMAND(type.factory != nullptr);
  if (const Entry* there = find(type.doc.type))
    return there->plugin == plugin ? nullptr : there;
  entries_.emplace(type.doc.type, Entry{type.doc, type.factory, type.declared_in, plugin});
  return nullptr;
}

void Registry::insert(Entry entry) {
  ENGINE_DEMAND(!entry.doc.type.empty());
  ENGINE_DEMAND(entry.factory != nullptr);
  std::string type = entry.doc.type;
  const bool added = entries_.emplace(std::move(type), std::move(entry)).second;
  ENGINE_DEMAND(added);  // a duplicate type name
}

namespace {

std::vector<BlockType>& builtin_list() {
  static std::vector<BlockType> list;  // filled during static initialisation only
  return list;
}

}  // namespace

namespace {

// `file` from the source tree's root: from the last "/blocks/" or "/examples/" on.
std::string declaration_file(std::string file) {
  for (const char* top : {"/blocks/", "/examples/"})
    if (const auto at = file.rfind(top); at != std::string::npos) return file.substr(at + 1);
  return file;
}

}  // namespace

BlockRegistration::BlockRegistration(BlockDoc doc, BlockFactory factory,
                                     std::source_location where) {
  ENGINE_DEMAND(!doc.type.empty());
  ENGINE_DEMAND(factory != nullptr);
  builtin_list().push_back({std::move(doc), std::move(factory), declaration_file(where.file_name())});
}

const std::vector<BlockType>& builtin_block_types() { return builtin_list(); }

const Registry::Entry* Registry::find(const std::string& type) const {
  auto it = entries_.find(type);
  return it == entries_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::types() const {
  std::vector<std::string> out;
  out.reserve(entries_.size());
  for (const auto& kv : entries_) out.push_back(kv.first);
  return out;
}

std::vector<std::string> Registry::suggestions(const std::string& type, int max) const {
  const int max_distance = std::max(2, static_cast<int>(type.size()) / 3);
  return closest_names(type, types(), max_distance, max);
}

std::string format_doc(const BlockDoc& doc) {
  std::string s = doc.type;
  if (!doc.category.empty())
    s += " (" + doc.category + ")";
  s += "\n";
  if (!doc.summary.empty())
    s += indented(doc.summary, "  ");
  if (!doc.equation.empty()) {
    s += "\n  equation:\n" + indented(doc.equation, "    ");
    if (!doc.reference.empty())
      s += "  reference: " + doc.reference + "\n";
  } else if (!doc.reference.empty()) {
    s += "\n  reference: " + doc.reference + "\n";
  }
  if (!doc.ports.empty()) {
    std::vector<std::vector<std::string>> rows{{"name", "dir", "size", "unit", "description"}};
    for (const auto& p : doc.ports)
      rows.push_back({p.name, p.dir, or_dash(p.size), or_dash(p.unit), p.description});
    s += "\n  ports:\n" + table(rows, "    ");
  }
  if (!doc.params.empty()) {
    std::vector<std::vector<std::string>> rows{{"name", "type", "default", "unit", "description"}};
    for (const auto& p : doc.params)
      rows.push_back(
          {p.name, or_dash(p.type),
           p.default_value.empty()
               ? (p.example.empty() ? "(required)" : "(required, e.g. " + p.example + ")")
               : p.default_value,
           or_dash(p.unit), p.description});
    s += "\n  parameters:\n" + table(rows, "    ");
  }
  if (!doc.notes.empty())
    s += "\n  notes:\n" + indented(doc.notes, "    ");
  return s;
}

}  // namespace engine
