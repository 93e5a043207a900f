#include "engine/parameters.h"

#include <algorithm>
#include <cctype>

#include "engine/registry.h"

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

ParameterEntry& ParameterTable::add(ParameterEntry entry) {
  if (auto it = index_.find(entry.path); it != index_.end()) {
    entry.feeds = std::move(entries_[it->second].feeds);
    entries_[it->second] = std::move(entry);
    return entries_[it->second];
  }
  index_[entry.path] = entries_.size();
  entries_.push_back(std::move(entry));
  return entries_.back();
}

const ParameterEntry* ParameterTable::find(const std::string& path) const {
  auto it = index_.find(path);
  return it == index_.end() ? nullptr : &entries_[it->second];
}

ParameterEntry* ParameterTable::resolve(const std::string& prefix, const std::string& name) {
  std::string p = prefix;
  for (int depth = 0; depth < 1000; ++depth) {
    if (auto it = index_.find(p + name); it != index_.end()) {
      ParameterEntry& e = entries_[it->second];
      if (e.kind == ParameterEntry::Kind::kParam)
        return &e;
    }
    auto s = scopes_.find(p);
    if (s == scopes_.end() || !s->second.second)
      return nullptr;
    p = s->second.first;
  }
  return nullptr;
}

void ParameterTable::note_uses(const std::string& prefix, const std::string& text,
                               const std::string& user) {
  for (std::size_t i = 0; i < text.size();) {
    if (!ident_start(text[i]) ||
        (i > 0 && (std::isdigit(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '.'))) {
      ++i;  // not a name (or the exponent of a number such as 1e-3)
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && ident_char(text[j])) ++j;
    if (ParameterEntry* e = resolve(prefix, text.substr(i, j - i))) {
      if (e->path != user && std::find(e->feeds.begin(), e->feeds.end(), user) == e->feeds.end())
        e->feeds.push_back(user);
    }
    i = j;
  }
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
