#include "engine/loading/parameters.h"
#include "engine/infra/suggest.h"

#include <algorithm>
#include <cctype>

#include "engine/infra/huge_pages.h"
#include "engine/model/registry.h"

namespace engine {

namespace {

std::string last_segment(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

}  // namespace

void ParameterTable::add_scope(const std::string& prefix, const std::string& parent_prefix,
                               bool inherits) {
  scopes_[prefix] = {parent_prefix, inherits};
}

std::string own_prefix(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot + 1);
}

ParameterEntry& ParameterTable::add(ParameterEntry entry) {
  return entries_[add_index(std::move(entry))];
}

std::size_t ParameterTable::add_index(ParameterEntry entry) {
  if (!pending_uses_.empty())
    if (auto p = pending_uses_.find(entry.path); p != pending_uses_.end()) {
      // Uses noted by path come first, then those noted on the entry itself (once each).
      std::vector<std::size_t> uses = std::move(p->second);
      for (std::size_t k : entry.uses)
        if (std::find(uses.begin(), uses.end(), k) == uses.end())
          uses.push_back(k);
      entry.uses = std::move(uses);
      pending_uses_.erase(p);
    }
  if (const long i = index_of(entry.path); i >= 0) {
    entry.feeds = std::move(entries_[i].feeds);
    entries_[i] = std::move(entry);
    return static_cast<std::size_t>(i);
  }
  const std::size_t i = entries_.size();
  index_.insert(entry.path, i);
  if (entry.kind == ParameterEntry::Kind::kParam)
    scope_params_[own_prefix(entry.path)].push_back(i);
  entries_.push_back(std::move(entry));
  return i;
}

void ParameterTable::reserve(std::size_t entries, std::size_t blocks) {
  reserve_more(entries_, entries);
  index_.reserve(entries_.capacity());
  reserve_more(blocks_, blocks);
}

int ParameterTable::add_block(BlockSource block) {
  blocks_.push_back(std::move(block));
  return static_cast<int>(blocks_.size()) - 1;
}

const ParameterEntry* ParameterTable::find(const std::string& path) const {
  const long i = index_of(path);
  return i < 0 ? nullptr : &entries_[i];
}

long ParameterTable::index_of(const std::string& path) const {
  return index_.find(path,
                     [this](std::size_t i) -> const std::string& { return entries_[i].path; });
}

long ParameterTable::resolve(const std::string& prefix, const std::string& name,
                             std::size_t limit) const {
  std::string p = prefix;
  std::string path;
  for (int depth = 0; depth < 1000; ++depth) {
    path.assign(p).append(name);
    if (const long i = index_of(path); i >= 0 && static_cast<std::size_t>(i) < limit) {
      if (entries_[i].kind == ParameterEntry::Kind::kParam)
        return i;
    }
    auto s = scopes_.find(p);
    if (s == scopes_.end() || !s->second.second)
      return -1;
    p = s->second.first;
  }
  return -1;
}

template <class F>
void ParameterTable::for_each_use(const std::string& prefix, const std::string& text,
                                  std::size_t limit, F&& f) const {
  for (std::size_t i = 0; i < text.size();) {
    if (!ident_start(text[i]) ||
        (i > 0 && (std::isdigit(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '.'))) {
      ++i;  // not a name (or the exponent of a number such as 1e-3)
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && ident_char(text[j])) ++j;
    const std::string name = text.substr(i, j - i);
    long e = resolve(prefix, name, limit);
    if (e < 0) {  // `v__2`: element 2 of vector param v (engine/loading/muparser_support.h)
      const auto u = name.rfind("__");
      if (u != std::string::npos && u > 0 && u + 2 < name.size() &&
          name.find_first_not_of("0123456789", u + 2) == std::string::npos)
        e = resolve(prefix, name.substr(0, u), limit);
    }
    if (e >= 0)
      f(static_cast<std::size_t>(e));
    i = j;
  }
}

void ParameterTable::note_uses(const std::string& prefix, const std::string& text,
                               const std::string& user) {
  // A repeated name in one text is found in the user's own (short) list of uses, never by a
  // search of the parameter's feeds: a parameter used by every block of a 100k-block diagram
  // has 100k feeds, and searching them per use made loading quadratic.
  // Most users name no parameter (plain numbers): nothing is stored for them.
  std::vector<std::size_t> fresh;
  auto p = pending_uses_.empty() ? pending_uses_.end() : pending_uses_.find(user);
  std::vector<std::size_t>& uses = p != pending_uses_.end() ? p->second : fresh;
  for_each_use(prefix, text, entries_.size(), [&](std::size_t k) {
    ParameterEntry& e = entries_[k];
    if (e.path == user || std::find(uses.begin(), uses.end(), k) != uses.end()) return;
    e.feeds.push_back(user);
    uses.push_back(k);
  });
  if (&uses == &fresh && !fresh.empty())
    pending_uses_.emplace(user, std::move(fresh));
}

void ParameterTable::note_uses(const std::string& prefix, const std::string& text,
                               ParameterEntry& user) {
  if (!pending_uses_.empty() && pending_uses_.count(user.path)) {
    note_uses(prefix, text, user.path);  // uses noted by path already: add to those
    return;
  }
  std::vector<std::size_t>& uses = user.uses;
  for_each_use(prefix, text, entries_.size(), [&](std::size_t k) {
    ParameterEntry& e = entries_[k];
    if (e.path == user.path || std::find(uses.begin(), uses.end(), k) != uses.end())
      return;
    e.feeds.push_back(user.path);
    uses.push_back(k);
  });
}

void ParameterTable::note_structure(const std::string& prefix, const std::string& text,
                                    bool setting) {
  for_each_use(prefix, text, entries_.size(), [&](std::size_t k) {
    (setting ? entries_[k].setting : entries_[k].structure) = true;
  });
}

void ParameterTable::set_uses(std::size_t i, const std::string& prefix, const std::string& text) {
  ParameterEntry& user = entries_[i];
  for (std::size_t k : user.uses) {
    auto& f = entries_[k].feeds;
    f.erase(std::remove(f.begin(), f.end(), user.path), f.end());
  }
  user.uses.clear();
  for_each_use(prefix, text, i, [&](std::size_t k) {
    ParameterEntry& e = entries_[k];
    if (std::find(e.feeds.begin(), e.feeds.end(), user.path) != e.feeds.end())
      return;
    e.feeds.push_back(user.path);
    user.uses.push_back(k);
  });
}

namespace {
void set_value(ExpressionScope& scope, const ParameterEntry& e) {
  const std::string name = last_segment(e.path);
  if (e.type == "string") {
    scope.set_string(name, e.value);
  } else {
    scope.set(name, e.number);
  }
}
}  // namespace

void ParameterTable::add_scope_values(const std::string& prefix, ExpressionScope& scope,
                                      int depth) const {
  auto s = scopes_.find(prefix);
  if (s != scopes_.end() && s->second.second && depth < 1000)
    add_scope_values(s->second.first, scope, depth + 1);  // the enclosing scope first
  if (auto p = scope_params_.find(prefix); p != scope_params_.end())
    for (std::size_t k : p->second) set_value(scope, entries_[k]);
}

ExpressionScope ParameterTable::block_scope(const std::string& prefix,
                                            ExpressionParser* parser) const {
  ExpressionScope scope(parser);
  add_scope_values(prefix, scope, 0);
  return scope;
}

ExpressionScope ParameterTable::uses_scope(std::size_t i, ExpressionParser* parser) const {
  ExpressionScope scope(parser);
  for (std::size_t k : entries_[i].uses) set_value(scope, entries_[k]);
  return scope;
}

std::vector<std::string> ParameterTable::suggestions(const std::string& path, int max) const {
  std::vector<std::string> paths;
  paths.reserve(entries_.size());
  for (const auto& e : entries_) paths.push_back(e.path);
  std::vector<std::string> out = closest_names(path, paths, 2, max);
  const std::string last = lower(last_segment(path));
  for (const auto& p : paths) {
    if (static_cast<int>(out.size()) >= max)
      break;
    if (p != path && lower(last_segment(p)) == last &&
        std::find(out.begin(), out.end(), p) == out.end())
      out.push_back(p);
  }
  return out;
}

void evaluate_attribute(ParameterEntry& e, const std::string& block_type,
                        const std::string& substituted, const ExpressionScope& scope,
                        const Registry& registry) {
  const std::string name = last_segment(e.path);
  const ParamDoc* doc = nullptr;
  if (const Registry::Entry* reg = registry.find(block_type))
    for (const auto& pd : reg->doc.params)
      if (pd.name == name)
        doc = &pd;
  evaluate_attribute(e, doc, substituted, scope, nullptr);
}

void evaluate_attribute(ParameterEntry& e, const ParamDoc* doc, const std::string& substituted,
                        const ExpressionScope& scope, const Value* known) {
  e.expression = substituted;
  e.type = doc ? doc->type : "";
  e.unit = doc && doc->unit != "-" ? doc->unit : "";
  const bool textual = doc && (doc->type == "string" || doc->type == "bool" ||
                               doc->type == "expr");
  e.value = substituted;
  if (!textual) {
    try {
      e.value = format_value(known ? *known : scope.evaluate(substituted));
      if (e.type.empty())
        e.type = "number";
    } catch (const ExpressionError&) {
      if (e.type.empty())
        e.type = "string";  // text the block reads as such (signs="+-", path="line")
    }
  }
}

PathOverrides::PathOverrides(const std::vector<std::pair<std::string, std::string>>& sets) {
  for (const auto& [path, value] : sets) {
    if (!items_.count(path))
      order_.push_back(path);
    items_[path] = {value, false};
  }
}

std::optional<std::string> PathOverrides::take(const std::string& path) {
  auto it = items_.find(path);
  if (it == items_.end())
    return std::nullopt;
  it->second.used = true;
  return it->second.value;
}

std::vector<std::pair<std::string, std::string>> PathOverrides::take_children(
    const std::string& prefix, const std::vector<std::string>& except) {
  std::vector<std::pair<std::string, std::string>> out;
  for (auto it = items_.lower_bound(prefix);
       it != items_.end() && it->first.compare(0, prefix.size(), prefix) == 0; ++it) {
    const std::string name = it->first.substr(prefix.size());
    if (name.empty() || name.find('.') != std::string::npos ||
        std::find(except.begin(), except.end(), name) != except.end())
      continue;
    it->second.used = true;
    out.emplace_back(name, it->second.value);
  }
  return out;
}

void PathOverrides::check_all_used(const ParameterTable& table, const std::string& file) const {
  for (const auto& path : order_) {
    if (items_.at(path).used)
      continue;
    std::string msg = "--set: unknown parameter '" + path + "'";
    std::vector<std::string> close;
    if (path.find('.') == std::string::npos) {
      std::vector<std::string> top;
      for (const auto& e : table.entries())
        if (e.kind == ParameterEntry::Kind::kParam && e.path.find('.') == std::string::npos)
          top.push_back(e.path);
      std::string list;
      for (const auto& t : top) list += (list.empty() ? "" : ", ") + t;
      msg += top.empty() ? " (the diagram has no parameters)" : " (parameters: " + list + ")";
      close = closest_names(path, top, 2, 1);
      for (const auto& s : table.suggestions(path, 3))
        if (close.size() < 3 && std::find(close.begin(), close.end(), s) == close.end())
          close.push_back(s);
    } else {
      close = table.suggestions(path, 3);
    }
    if (!close.empty())
      msg += "; " + did_you_mean(close);
    Diagnostic d;
    d.loc = SourceLoc{file, 0, 0};
    d.message = msg;
    d.hint = "`blocksim params " + file + "` lists every settable parameter by its path";
    throw DiagramError(std::move(d));
  }
}

}  // namespace engine
