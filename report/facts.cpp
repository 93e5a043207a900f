#include "report/facts.h"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/infra/file_read.h"
#include "engine/loading/xml_loader.h"
#include "engine/output/metrics.h"
#include "engine/output/output.h"
#include "report/json_object.h"
#include "report/json_read.h"

namespace report {
namespace {

namespace fs = std::filesystem;

std::string resolve(const fs::path& dir, const std::string& rel, const ObjectReader& r,
                    const std::string& key) {
  const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : dir / rel;
  if (!fs::is_regular_file(p))
    r.fail("\"" + key + "\": no file '" + p.string() + "' (paths are relative to the facts file)");
  return p.lexically_normal().string();
}

Fact read_fact(const Json& j, const std::string& where, const FigureEntry& fig,
               const fs::path& dir) {
  ObjectReader r(j, where);
  Fact f;
  f.where = where;
  f.statement = r.str("statement", true, "what SPEC states");
  f.tag = r.str("tag", false);
  const auto v = r.num("spec_value");
  if (!v) r.fail("missing \"spec_value\" (SPEC's number)");
  f.spec_value = *v;
  f.metric = r.str("metric", true, "an engine::Metric over the experiment's columns");
  try {
    engine::Metric::parse(f.metric);
  } catch (const engine::MetricError& e) {
    r.fail(e.what());
  }
  f.compare = r.str("compare", false);
  if (f.compare.empty()) f.compare = "near";
  if (f.compare != "near" && f.compare != "<=" && f.compare != ">=")
    r.fail("\"compare\" must be \"near\", \"<=\" or \">=\", got \"" + f.compare + "\"");
  const Json* tol = r.get("tol");
  if (!tol) r.fail("missing \"tol\" ({\"abs\": ...} and/or {\"rel\": ...})");
  ObjectReader t(*tol, where + ".tol");
  const auto a = t.num("abs"), rel = t.num("rel");
  t.finish();
  if (!a && !rel) t.fail("give \"abs\" and/or \"rel\"");
  f.tol.abs = a.value_or(0.0);
  f.tol.rel = rel.value_or(0.0);
  if (!(f.tol.abs >= 0.0) || !(f.tol.rel >= 0.0)) t.fail("tolerances must be >= 0");
  f.why = r.str("why", true, "the reason for the tolerance");
  const std::string exp = r.str("experiment", false);
  if (!exp.empty()) {
    f.experiment = resolve(dir, exp, r, "experiment");
    bool listed = false;
    for (const auto& e : fig.experiments) listed = listed || e == f.experiment;
    if (!listed) r.fail("\"experiment\" must be one of the figure's \"experiments\"");
  } else if (!fig.experiments.empty()) {
    f.experiment = fig.experiments.front();
  } else {
    r.fail("a fact needs an experiment: the figure lists no \"experiments\"");
  }
  r.finish();
  return f;
}

}  // namespace

FactsFile load_facts(const std::string& path) {
  const Json doc = parse_json_file(path, "facts file");  // its errors name the file
  const fs::path dir = fs::path(path).parent_path();
  ObjectReader top(doc, path);
  FactsFile out;
  out.path = path;
  out.chapter = top.str("chapter", true);
  out.title = top.str("title", true);
  out.source = top.str("source", false);
  if (const Json* n = top.get("errata")) {
    if (n->kind != Json::Kind::kObject) top.fail("\"errata\" must be an object {\"ER-n\": text}");
    for (const auto& m : n->object) {
      if (m.second.kind != Json::Kind::kString) top.fail("\"errata\": \"" + m.first + "\" must be a string");
      out.notes.emplace_back(m.first, m.second.string);
    }
  }
  const Json* figs = top.get("figures");
  if (!figs || figs->kind != Json::Kind::kArray) top.fail("missing \"figures\" (an array)");
  top.finish();
  for (std::size_t i = 0; i < figs->array.size(); ++i) {
    const std::string where0 = path + ": figures[" + std::to_string(i) + "]";
    ObjectReader r(figs->array[i], where0);
    FigureEntry fig;
    fig.id = r.str("id", true);
    const std::string where = where0 + " (" + fig.id + ")";
    ObjectReader rf(figs->array[i], where);
    fig.number = rf.str("number", true);
    fig.title = rf.str("title", true);
    rf.str("id", true);
    for (const auto& e : rf.strings("experiments"))
      fig.experiments.push_back(resolve(dir, e, rf, "experiments"));
    fig.figure_files = rf.strings("figure_files");
    if (fig.figure_files.empty() && !fig.experiments.empty()) fig.figure_files = {fig.id};
    const std::string diagram = rf.str("diagram", false);
    if (!diagram.empty())
      fig.diagram = resolve(dir, diagram, rf, "diagram");
    else if (!fig.experiments.empty())
      fig.diagram = fig.experiments.front();
    fig.note = rf.str("note", false);
    if (fig.diagram.empty() && fig.note.empty())
      rf.fail("a figure needs \"experiments\", a \"diagram\" or a \"note\" saying why it has neither");
    if (const auto d = rf.num("depth")) {
      // Checked before the conversion: a double out of int's range has no int value.
      if (!(*d >= 0 && *d <= engine::kMaxNesting) || *d != std::floor(*d))
        rf.fail("\"depth\" must be a whole number in 0.." + std::to_string(engine::kMaxNesting) +
                " (subsystems nest at most that deep), got " + engine::format_double(*d));
      fig.depth = static_cast<int>(*d);
    }
    if (const Json* s = rf.get("spec")) {
      ObjectReader rs(*s, where + ".spec");
      fig.spec_section = rs.str("section", true);
      fig.spec_text = rs.str("text", true);
      rs.finish();
    } else {
      rf.fail("missing \"spec\" ({\"section\": ..., \"text\": SPEC's description})");
    }
    fig.errata = rf.strings("errata");
    fig.proposals = rf.strings("proposals");
    if (const Json* fs_ = rf.get("facts")) {
      if (fs_->kind != Json::Kind::kArray) rf.fail("\"facts\" must be an array");
      for (std::size_t k = 0; k < fs_->array.size(); ++k)
        fig.facts.push_back(read_fact(fs_->array[k], where + ".facts[" + std::to_string(k) + "]",
                                      fig, dir));
    }
    rf.finish();
    out.figures.push_back(std::move(fig));
  }
  return out;
}

bool fact_holds(const Fact& f, double m) {
  if (!std::isfinite(m)) return false;
  const double tol = f.tol.abs + f.tol.rel * std::abs(f.spec_value);
  if (f.compare == "<=") return m <= f.spec_value + tol;
  if (f.compare == ">=") return m >= f.spec_value - tol;
  return std::abs(m - f.spec_value) <= tol;
}

FactResult evaluate_fact(const Fact& f, const engine::Log* log, const std::string& why_missing) {
  FactResult r;
  if (!log) {
    r.error = why_missing;
    return r;
  }
  try {
    r.measured = engine::Metric::parse(f.metric).evaluate(*log);
    r.evaluated = true;
    r.pass = fact_holds(f, r.measured);
    if (!std::isfinite(r.measured)) r.error = "the metric is not a finite number";
  } catch (const engine::MetricError& e) {
    r.error = e.what();
  }
  return r;
}

engine::Log read_csv_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  engine::Log log;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file (no header)");
  {
    std::string name;
    std::istringstream h(line);
    while (std::getline(h, name, ',')) log.columns.push_back(name);
  }
  const std::size_t n = log.columns.size();
  long long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    std::size_t count = 0;
    const char* p = line.data();
    const char* end = line.data() + line.size();
    while (p <= end) {
      const char* comma = std::find(p, end, ',');
      double v = 0.0;
      std::string cell(p, comma);
      // from_chars rejects "nan"/"inf" spellings of some writers: strtod takes them all
      char* stop = nullptr;
      v = std::strtod(cell.c_str(), &stop);
      if (cell.empty() || *stop != '\0')
        throw std::runtime_error(path + ":" + std::to_string(row) + ": not a number: '" +
                                 cell.substr(0, 40) + "'");
      log.data.push_back(v);
      ++count;
      p = comma + 1;
    }
    if (count != n)
      throw std::runtime_error(path + ":" + std::to_string(row) + ": " + std::to_string(count) +
                               " values, the header has " + std::to_string(n));
  }
  return log;
}

std::string describe_tolerance(const Fact& f) {
  std::string t;
  if (f.tol.abs > 0 && f.tol.rel > 0)
    t = "(" + engine::format_double(f.tol.abs) + " + " + engine::format_double(f.tol.rel) + " rel)";
  else if (f.tol.rel > 0)
    t = engine::format_double(f.tol.rel) + " rel";
  else
    t = engine::format_double(f.tol.abs);
  if (f.compare == "<=") return "\u2264 value + " + t;
  if (f.compare == ">=") return "\u2265 value \u2212 " + t;
  return "\u00b1" + t;
}

}  // namespace report
