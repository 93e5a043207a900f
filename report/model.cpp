#include "report/model.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "report/html.h"
#include "report/json_object.h"
#include "report/json_read.h"

namespace report {
namespace {

namespace fs = std::filesystem;

// The files of `dir` named PREFIX*.EXT, in name order (paths as `dir` spells them).
std::vector<std::string> files_in(const fs::path& dir, const std::string& prefix,
                                  const std::string& ext) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(prefix, 0) == 0 && e.path().extension() == ext) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Calls `text(part)` for each run of plain text of a template and `name(id)` for each {id}.
// Throws (through `fail`) on a '{' without its '}'.
template <class Text, class Name, class Fail>
void walk_template(const std::string& t, Text text, Name name, Fail fail) {
  std::size_t pos = 0;
  while (pos < t.size()) {
    const std::size_t open = t.find('{', pos);
    if (open == std::string::npos) {
      text(t.substr(pos));
      return;
    }
    text(t.substr(pos, open - pos));
    const std::size_t close = t.find('}', open);
    if (close == std::string::npos) fail("a '{' without its '}' at character " + std::to_string(open + 1));
    name(t.substr(open + 1, close - open - 1));
    pos = close + 1;
  }
}

Document read_document(const Json& j, const std::string& where0, const fs::path& dir) {
  ObjectReader r0(j, where0);
  Document d;
  d.id = r0.str("id", true, "how the introduction refers to it");
  ObjectReader r(j, where0 + " (" + d.id + ")");
  r.str("id", true);
  d.title = r.str("title", true);
  d.italic = r.boolean("italic").value_or(false);
  if (r.has("cite")) d.cite = r.str("cite", true);
  walk_template(
      d.cite, [](const std::string&) {},
      [&](const std::string& n) {
        if (n != "title" && n != "id")
          r.fail("\"cite\": {" + n + "} is neither {title} nor {id}");
      },
      [&](const std::string& why) { r.fail("\"cite\": " + why); });
  const std::string folder = r.str("folder", true, "the folder of its facts files and experiments");
  const fs::path f = fs::path(folder).is_absolute() ? fs::path(folder) : dir / folder;
  if (!fs::is_directory(f))
    r.fail("\"folder\": no folder '" + f.string() + "' (paths are relative to the report file)");
  d.folder = f.string();
  if (r.has("facts")) {
    for (const auto& n : r.strings("facts")) {
      const fs::path p = f / n;
      if (!fs::is_regular_file(p))
        r.fail("\"facts\": no file '" + p.string() + "' (names are relative to the folder)");
      d.facts.push_back(p.string());
    }
  } else {
    d.facts = files_in(f, "facts_", ".json");
  }
  if (r.has("experiments")) {
    for (const auto& n : r.strings("experiments")) {
      const fs::path p = f / n;
      if (!fs::is_regular_file(p))
        r.fail("\"experiments\": no file '" + p.string() + "' (names are relative to the folder)");
      d.experiments.push_back(p.lexically_normal().string());
    }
  } else {
    for (const auto& p : files_in(f, "exp_", ".xml"))
      d.experiments.push_back(fs::path(p).lexically_normal().string());
  }
  r.finish();
  return d;
}

AnalysisEntry read_analysis(const Json& j, const std::string& where0, const fs::path& dir) {
  ObjectReader r0(j, where0);
  AnalysisEntry a;
  a.id = r0.str("id", true, "the HTML id of its section");
  a.where = where0 + " (" + a.id + ")";
  ObjectReader r(j, a.where);
  r.str("id", true);
  a.kind = r.str("kind", true, "steering_loop or error_dynamics");
  if (a.kind != "steering_loop" && a.kind != "error_dynamics")
    r.fail("\"kind\": '" + a.kind + "' is neither steering_loop nor error_dynamics");
  a.title = r.str("title", true);
  a.after = r.str("after", true, "the id of the figure section it follows");
  auto file = [&](const std::string& key, bool required) {
    const std::string n = r.str(key, required);
    if (n.empty()) return std::string();
    const fs::path p = fs::path(n).is_absolute() ? fs::path(n) : dir / n;
    if (!fs::is_regular_file(p))
      r.fail("\"" + key + "\": no file '" + p.string() + "' (paths are relative to the report file)");
    return p.lexically_normal().string();
  };
  a.diagram = file("diagram", true);
  a.experiment = file("experiment", true);
  a.variant = file("variant", false);
  a.sampled = file("sampled", false);
  if (!a.sampled.empty() && a.kind != "steering_loop")
    r.fail("\"sampled\": only a steering_loop analysis has a sampled variant");
  if (const Json* v = r.get("sweep")) {
    if (v->kind != Json::Kind::kArray) r.fail("\"sweep\" must be an array of numbers");
    for (const Json& e : v->array) {
      if (e.kind != Json::Kind::kNumber) r.fail("\"sweep\" must be an array of numbers");
      a.sweep.push_back(e.number);
    }
  }
  if (a.kind == "error_dynamics" && a.sweep.empty())
    r.fail("missing \"sweep\" (the G3 values of the error_dynamics analysis)");
  r.finish();
  return a;
}

}  // namespace

Model load_model(const std::string& path) {
  const Json doc = parse_json_file(path, "report file");  // its errors name the file
  const fs::path dir = fs::path(path).parent_path();
  ObjectReader top(doc, path);
  Model m;
  m.path = path;
  top.strings("format");  // the file's own description of its members: not used
  m.title = top.str("title", true, "the page's title");
  m.intro = top.str("intro", true, "the sentence under the title");
  if (top.has("spec")) m.spec = top.str("spec", true);
  m.other_figures = top.str("other_figures", true, "the note above the figures no section shows");
  const Json* docs = top.get("documents");
  if (!docs || docs->kind != Json::Kind::kArray) top.fail("missing \"documents\" (an array)");
  const Json* analyses = top.get("analyses");
  if (analyses && analyses->kind != Json::Kind::kArray) top.fail("\"analyses\" must be an array");
  top.finish();
  if (analyses)
    for (std::size_t i = 0; i < analyses->array.size(); ++i) {
      AnalysisEntry a = read_analysis(analyses->array[i], path + ": analyses[" + std::to_string(i) + "]", dir);
      for (const auto& e : m.analyses)
        if (e.id == a.id)
          throw std::runtime_error(a.where + ": a second analysis with this id");
      m.analyses.push_back(std::move(a));
    }
  for (std::size_t i = 0; i < docs->array.size(); ++i) {
    Document d = read_document(docs->array[i], path + ": documents[" + std::to_string(i) + "]", dir);
    for (const auto& e : m.documents)
      if (e.id == d.id)
        throw std::runtime_error(path + ": documents[" + std::to_string(i) + "]: a second document '" +
                                 d.id + "'");
    m.documents.push_back(std::move(d));
  }
  walk_template(
      m.intro, [](const std::string&) {},
      [&](const std::string& id) {
        for (const auto& d : m.documents)
          if (d.id == id) return;
        std::string ids;
        for (const auto& d : m.documents) ids += (ids.empty() ? "" : ", ") + d.id;
        throw std::runtime_error(path + ": \"intro\": {" + id + "} names no document (documents: " +
                                 (ids.empty() ? "none" : ids) + ")");
      },
      [&](const std::string& why) { throw std::runtime_error(path + ": \"intro\": " + why); });
  return m;
}

Model builtin_model() {
  Model m;
  m.intro = "The experiments of the facts files against the facts stated about each figure.";
  m.other_figures = "Figures the experiments render that no figure section above shows.";
  return m;
}

std::vector<std::string> facts_files(const Model& m) {
  std::vector<std::string> out;
  for (const auto& d : m.documents) out.insert(out.end(), d.facts.begin(), d.facts.end());
  return out;
}

std::string intro_html(const Model& m) {
  std::string out;
  auto text = [&](const std::string& s) { out += esc(s); };
  walk_template(
      m.intro, text,
      [&](const std::string& id) {
        const Document* doc = nullptr;
        for (const auto& d : m.documents)
          if (d.id == id) doc = &d;
        if (!doc) return;  // load_model refused it
        walk_template(
            doc->cite, text,
            [&](const std::string& n) {
              if (n == "id") out += esc(doc->id);
              if (n == "title") out += doc->italic ? "<i>" + esc(doc->title) + "</i>" : esc(doc->title);
            },
            [](const std::string&) {});
      },
      [](const std::string&) {});
  return out;
}

}  // namespace report
