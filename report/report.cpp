#include "report/report.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/output/output.h"
#include "engine/output/run_record.h"
#include "report/analysis.h"
#include "report/animations.h"
#include "report/facts.h"
#include "report/html.h"
#include "report/jobs.h"
#include "report/json_read.h"

namespace report {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A report folder's marker: `blocksim report --out DIR` replaces DIR's runs/, figures/ and
/// diagrams/ only when DIR is new, empty or carries it.
constexpr const char* kMarker = ".blocksim-report";

struct Experiment {
  std::string path;  ///< as given (relative to the current directory)
  std::string stem;  ///< run name
  std::size_t job = 0;
  std::optional<engine::Log> log;
  std::string log_error;  ///< why there is no log
  double wall = 0.0;      ///< wall_seconds of the run record, else the child's time
  bool completed = false;
  std::vector<std::string> figures;  ///< <figure> ids rendered (PNG found)
  std::vector<RunAnimation> animations;  ///< its <animation>s, drawn or why not
};

struct Picture {
  std::string rel;  ///< diagrams/<name>.svg
  std::size_t job = 0;
};

/// One fact and how it came out.
struct Row {
  const Fact* fact;
  FactResult result;
};

/// The report as it is built: what it covers, the children that make it, their results.
struct Report {
  Report(const Model& m, const Settings& s) : model(m), settings(s), out(s.out) {}
  const Model& model;
  const Settings& settings;
  fs::path out;
  std::vector<FactsFile> files;
  std::vector<Experiment> exps;
  std::map<std::string, std::size_t> by_path;  ///< experiment path -> index in exps
  std::map<std::string, Picture> pictures;     ///< key: picture_key()
  std::vector<Job> jobs;                       ///< the runs, then the draws
  int failed_exps = 0;
  std::map<const FigureEntry*, std::vector<Row>> rows;
  int checked = 0, passed = 0;
  double wall = 0.0;
  /// The analysis sections (report/analysis.h), by the id of the figure each follows.
  std::map<std::string, std::vector<std::pair<const AnalysisEntry*, AnalysisSection>>> analyses;
  int failed_analyses = 0;

  const Experiment& experiment(const std::string& path) const { return exps[by_path.at(path)]; }
  int failed() const { return checked - passed; }
  bool ok() const { return failed() == 0 && failed_exps == 0 && failed_analyses == 0; }
};

std::string picture_key(const FigureEntry& f) {
  return f.diagram + (f.depth ? "#" + std::to_string(*f.depth) : "");
}

const Json* find_key(const Json& j, const std::string& key) {
  if (const Json* v = j.get(key)) return v;
  for (const auto& m : j.object)
    if (const Json* v = find_key(m.second, key)) return v;
  return nullptr;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string tail_lines(const std::string& text, int n) {
  std::size_t pos = text.size();
  for (int k = 0; k <= n && pos != std::string::npos && pos > 0; ++k) pos = text.rfind('\n', pos - 1);
  return pos == std::string::npos ? text : text.substr(pos + 1);
}

// ---- what the report covers -------------------------------------------------------------------

/// The facts files (--facts, else the model's documents'), each read and checked: a malformed
/// file throws before anything is run.
void load_facts_files(Report& r) {
  const std::vector<std::string> paths =
      r.settings.facts.empty() ? facts_files(r.model) : r.settings.facts;
  if (paths.empty()) {
    std::string where;
    for (const auto& d : r.model.documents)
      where += (where.empty() ? "" : ", ") + (fs::path(d.folder) / "facts_*.json").string();
    throw std::runtime_error(
        "report: no facts files (" + (where.empty() ? std::string("the report file names no documents") : where) +
        (r.model.path.empty() ? "" : "; report file " + r.model.path) + "): give --facts FILE");
  }
  for (const auto& p : paths) r.files.push_back(load_facts(p));
}

/// The experiments: those the facts name and, without --facts, every one of the documents'.
void list_experiments(Report& r) {
  auto add = [&](const std::string& p) {
    const std::string key = fs::path(p).lexically_normal().string();
    if (r.by_path.count(key)) return;
    Experiment e;
    e.path = key;
    e.stem = fs::path(p).stem().string();
    for (const auto& x : r.exps)
      if (x.stem == e.stem)
        throw std::runtime_error("report: two experiments named '" + e.stem + "': " + x.path +
                                 " and " + e.path + " (their runs would overwrite each other)");
    r.by_path[key] = r.exps.size();
    r.exps.push_back(std::move(e));
  };
  for (const auto& f : r.files)
    for (const auto& fig : f.figures)
      for (const auto& e : fig.experiments) add(e);
  if (r.settings.facts.empty())
    for (const auto& d : r.model.documents)
      for (const auto& e : d.experiments) add(e);
}

/// Start from empty output folders of our own (never the whole DIR the user named), and only in
/// a folder that is new, empty or an earlier report (its marker file): `--out results` must not
/// delete results/figures.
void prepare_folder(const fs::path& out) {
  {
    std::error_code ec;
    const bool fresh = !fs::exists(out) || fs::is_empty(out, ec);
    if (!fresh && !fs::exists(out / kMarker))
      throw std::runtime_error("report: " + out.string() +
                               " is not empty and holds no earlier report (no " + kMarker +
                               "): give --out a new or empty folder");
  }
  for (const char* sub : {"runs", "figures", "diagrams", "analysis", kAnimationsDir})
    fs::remove_all(out / sub);
  fs::create_directories(out);
  engine::write_file_atomic((out / kMarker).string(),
                            "written by blocksim report; the folder may be replaced by the next report\n");
  fs::create_directories(out / "runs");
  fs::create_directories(out / "figures");
  fs::create_directories(out / "diagrams");
}

/// One `blocksim run` per experiment, then one `blocksim draw` per diagram picture.
void plan_jobs(Report& r) {
  const std::string& exe = r.settings.exe;
  const fs::path& out = r.out;
  for (auto& e : r.exps) {
    e.job = r.jobs.size();
    r.jobs.push_back({{exe, "run", e.path, "--out", (out / "runs").string(), "--figures",
                       (out / "figures").string(), "--quiet"},
                      (out / "runs" / (e.stem + ".log")).string()});
  }
  for (const auto& f : r.files)
    for (const auto& fig : f.figures) {
      if (fig.diagram.empty()) continue;  // a figure the project does not simulate
      const std::string key = picture_key(fig);
      if (r.pictures.count(key)) continue;
      const std::string name =
          fs::path(fig.diagram).stem().string() + (fig.depth ? "_depth" + std::to_string(*fig.depth) : "");
      Picture p{"diagrams/" + name + ".svg", r.jobs.size()};
      Job j{{exe, "draw", fig.diagram, "-o", (out / p.rel).string(), "--quiet"},
            (out / "diagrams" / (name + ".log")).string()};
      if (fig.depth) {
        j.argv.push_back("--depth");
        j.argv.push_back(std::to_string(*fig.depth));
      }
      r.jobs.push_back(std::move(j));
      r.pictures[key] = p;
    }
  for (Job& j : r.jobs)  // every run and draw searches the report's --include-path directories
    for (const auto& dir : r.settings.include_paths) {
      j.argv.push_back("--include-path");
      j.argv.push_back(dir);
    }
}

// ---- the steps --------------------------------------------------------------------------------

/// Run the children and read each run's results: the CSV (also of an incomplete run: what it
/// computed), the record's wall time, the figures it rendered.
void collect_runs(Report& r) {
  const int parallel = std::max(1, r.settings.jobs);
  if (!r.settings.quiet)
    std::cout << "report: " << r.exps.size() << " experiments, " << r.pictures.size()
              << " diagram pictures, " << parallel << " at a time\n" << std::flush;
  run_jobs(r.jobs, parallel);
  for (const auto& [key, p] : r.pictures) {  // a draw that succeeded quietly leaves no log
    std::error_code ec;
    if (r.jobs[p.job].status == 0 && fs::file_size(r.jobs[p.job].log, ec) == 0)
      fs::remove(r.jobs[p.job].log, ec);
  }
  for (auto& e : r.exps) {
    const Job& j = r.jobs[e.job];
    e.completed = j.status == 0;
    r.failed_exps += e.completed ? 0 : 1;
    e.wall = j.seconds;
    const fs::path json = r.out / "runs" / (e.stem + ".json");
    if (fs::exists(json)) {
      try {
        const Json rec = parse_json_file(json.string(), "run record");
        if (const Json* w = find_key(rec, "wall_seconds"); w && w->kind == Json::Kind::kNumber)
          e.wall = w->number;
      } catch (const std::exception&) {
      }
    }
    const fs::path csv = r.out / "runs" / (e.stem + ".csv");
    if (fs::exists(csv)) {
      try {
        e.log = read_csv_log(csv.string());
      } catch (const std::exception& ex) {
        e.log_error = ex.what();
      }
    } else {
      e.log_error = "the run wrote no CSV (exit status " + std::to_string(j.status) + ", see runs/" +
                    e.stem + ".log)";
    }
    if (!e.completed && e.log_error.empty())
      e.log_error = "the run did not complete (exit status " + std::to_string(j.status) + ")";
    std::error_code ec;
    for (const auto& f : fs::directory_iterator(r.out / "figures" / e.stem, ec))
      if (f.path().extension() == ".png") e.figures.push_back(f.path().stem().string());
    std::sort(e.figures.begin(), e.figures.end());
  }
}

/// The viewers of every run's declared animations (report/animations.h), drawn from its CSV;
/// each one not drawn is a warning on stderr (and on the page).
void draw_animations(Report& r) {
  bool any = false;
  for (auto& e : r.exps) {
    e.animations = render_animations(e.path, e.stem, e.log ? &*e.log : nullptr,
                                     r.settings.include_paths, r.out);
    for (const auto& a : e.animations) any = any || !a.rel.empty();
  }
  // three.js once beside the viewers' folders, when there is a viewer to load it
  if (const std::string three = any ? prepare_animations(r.out) : ""; !three.empty())
    for (auto& e : r.exps)
      for (auto& a : e.animations)
        if (!a.rel.empty()) a.rel.clear(), a.warning = "three.js not copied: " + three;
  for (const auto& e : r.exps)
    for (const auto& a : e.animations)
      if (!a.warning.empty())
        std::cerr << "report: warning: " << e.path << ": animation "
                  << (a.id.empty() ? std::string("declarations") : "'" + a.id + "'")
                  << " not drawn: " << a.warning << "\n";
}

/// Evaluate every fact. A fact of an experiment that did not complete fails, even if its
/// partial rows would satisfy it.
void compare_facts(Report& r) {
  for (const auto& f : r.files)
    for (const auto& fig : f.figures)
      for (const auto& fact : fig.facts) {
        const Experiment& e = r.experiment(fact.experiment);
        const engine::Log* log = e.completed && e.log ? &*e.log : nullptr;
        Row row{&fact, evaluate_fact(fact, log, e.log_error.empty() ? "no results" : e.log_error)};
        ++r.checked;
        r.passed += row.result.pass ? 1 : 0;
        r.rows[&fig].push_back(std::move(row));
      }
}

/// The analyses of the report file whose figure is on the page (with --facts, those of the
/// chosen chapters only), each computed and drawn into DIR/analysis/<id>/.
void compute_analyses(Report& r) {
  for (const auto& a : r.model.analyses) {
    bool shown = false;
    for (const auto& f : r.files)
      for (const auto& fig : f.figures) shown = shown || fig.id == a.after;
    if (!shown) continue;
    AnalysisSection sec = build_analysis(a, r.out.string());
    r.failed_analyses += sec.ok ? 0 : 1;
    r.analyses[a.after].emplace_back(&a, std::move(sec));
  }
}

// ---- the page ---------------------------------------------------------------------------------

void render_head(std::ostream& h, const Report& r) {
  const bool ok = r.ok();
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>" << esc(r.model.title) << (ok ? "" : " (FAILURES)") << "</title>\n"
    << "<style>" << kStyle << "</style>\n</head>\n<body>\n";
  h << "<h1>" << esc(r.model.title) << "</h1>\n<p class=\"meta\">" << intro_html(r.model)
    << " Generated " << esc(engine::utc_now_iso8601()) << " by blocksim "
    << esc(engine::blocksim_version()) << ", source " << esc(engine::blocksim_source_commit())
    << ".</p>\n";
}

void render_summary(std::ostream& h, const Report& r) {
  const bool ok = r.ok();
  h << "<table id=\"summary\"" << (ok ? "" : " class=\"failed\"") << ">\n"
    << "<tr><th>facts checked</th><td class=\"num\" id=\"facts-checked\">" << r.checked
    << "</td><th>passed</th><td class=\"num\" id=\"facts-passed\">" << r.passed
    << "</td><th>failed</th><td class=\"num\" id=\"facts-failed\">" << r.failed() << "</td></tr>\n"
    << "<tr><th>experiments run</th><td class=\"num\" id=\"experiments-run\">" << r.exps.size()
    << "</td><th>completed</th><td class=\"num\" id=\"experiments-completed\">"
    << r.exps.size() - r.failed_exps << "</td><th>failed</th><td class=\"num\" id=\"experiments-failed\">"
    << r.failed_exps << "</td></tr>\n<tr><th>wall time</th><td class=\"num\" id=\"wall-time\">"
    << num(r.wall) << " s</td><th>result</th><td colspan=\"3\" id=\"result\">"
    << (ok ? "<span class=\"badge pass\">all facts hold</span>"
           : "<span class=\"badge fail\">FAILURES: see the marked rows</span>")
    << "</td></tr>\n</table>\n";
}

long failures(const std::vector<Row>& rs) {
  return std::count_if(rs.begin(), rs.end(), [](const Row& x) { return !x.result.pass; });
}

void render_contents(std::ostream& h, const Report& r) {
  h << "<h2 id=\"contents\">Contents</h2>\n";
  for (const auto& f : r.files) {
    h << "<h3>" << esc(f.title) << "</h3>\n<ul class=\"toc\">\n";
    for (const auto& fig : f.figures) {
      const auto it = r.rows.find(&fig);
      const std::vector<Row> none;
      const auto& rs = it == r.rows.end() ? none : it->second;
      const auto bad = failures(rs);
      h << "<li><a href=\"#" << esc(fig.id) << "\">Fig. " << esc(fig.number) << "</a> "
        << esc(fig.title) << " "
        << (rs.empty() ? "<span class=\"badge none\">no numeric fact</span>"
                       : bad ? "<span class=\"badge fail\">" + std::to_string(bad) + " failed</span>"
                             : "<span class=\"badge pass\">" + std::to_string(rs.size()) + " ok</span>")
        << "</li>\n";
      if (const auto a = r.analyses.find(fig.id); a != r.analyses.end())
        for (const auto& [entry, sec] : a->second)
          h << "<li><a href=\"#" << esc(entry->id) << "\">Analysis</a> " << esc(entry->title) << " "
            << (sec.ok ? "<span class=\"badge pass\">ok</span>" : "<span class=\"badge fail\">failed</span>")
            << "</li>\n";
    }
    h << "</ul>\n";
  }
  h << "<p><a href=\"#experiments\">Experiments</a> · <a href=\"#other\">Other figures</a></p>\n";
}

/// The regenerated figures of one figure's experiments; `shown` collects "stem/figure".
void render_figures(std::ostream& h, const Report& r, const FigureEntry& fig,
                    std::set<std::string>& shown) {
  for (const auto& ep : fig.experiments) {
    const Experiment& e = r.experiment(ep);
    for (const auto& id : fig.figure_files) {
      const std::string rel = "figures/" + e.stem + "/" + id;
      const bool has = std::find(e.figures.begin(), e.figures.end(), id) != e.figures.end();
      // A figure id the experiment does not declare is simply not one of its pictures
      // (a variant may declare only some); one it should have drawn but did not is marked.
      if (!has) {
        if (!e.completed)
          h << "<p class=\"missing\">" << esc(id) << " of " << esc(e.stem)
            << ": not rendered (the run failed)</p>\n";
        continue;
      }
      shown.insert(e.stem + "/" + id);
      h << "<figure><a href=\"" << url(rel + ".svg") << "\"><img class=\"plot\" src=\""
        << url(rel + ".png") << "\" alt=\"" << esc(id + " of " + e.stem) << "\"></a>"
        << "<figcaption class=\"meta\">" << esc(e.stem + " / " + id) << " (<a href=\""
        << url(rel + ".svg") << "\">SVG</a>, <a href=\"" << url(rel + ".gp") << "\">gnuplot</a>)"
        << "</figcaption></figure>\n";
    }
  }
}

/// The viewers of an experiment's animations (each an iframe sized like a figure, with a link
/// to open it), once per experiment: in the first section that shows it. `shown` collects the
/// experiment's run name (figures are "stem/figure").
void render_animations_of(std::ostream& h, const Experiment& e, std::set<std::string>& shown) {
  if (!shown.insert(e.stem).second) return;
  for (const auto& a : e.animations) {
    const std::string what = (a.id.empty() ? std::string("animations") : "animation " + a.id) +
                             " of " + e.stem;
    if (a.rel.empty()) {
      h << "<p class=\"warning\">" << esc(what) << ": not drawn: " << esc(a.warning) << "</p>\n";
      continue;
    }
    h << "<figure class=\"animation\"><iframe class=\"viewer\" src=\"" << url(a.rel)
      << "\" title=\"" << esc(what) << "\" loading=\"lazy\"></iframe><figcaption class=\"meta\">"
      << esc(e.stem + " / " + a.id) << ": animation, " << a.frames << " frames (<a href=\""
      << url(a.rel) << "\" target=\"_blank\">open</a>)</figcaption></figure>\n";
  }
}

/// The block picture of a figure's diagram, or why it is missing.
void render_picture(std::ostream& h, const Report& r, const FigureEntry& fig) {
  const auto pit = r.pictures.find(picture_key(fig));
  if (pit == r.pictures.end()) {
    // no diagram: the note says why
  } else if (const Picture& pic = pit->second; r.jobs[pic.job].status == 0 && fs::exists(r.out / pic.rel)) {
    h << "<figure><a href=\"" << url(pic.rel) << "\"><img class=\"diagram\" src=\"" << url(pic.rel)
      << "\" alt=\"block diagram of " << esc(fig.diagram) << "\"></a><figcaption class=\"meta\">"
      << "block diagram: <code>" << esc(fig.diagram) << "</code>"
      << (fig.depth ? " (subsystems below depth " + std::to_string(*fig.depth) + " collapsed)" : "")
      << "</figcaption></figure>\n";
  } else {
    h << "<p class=\"missing\">block picture of " << esc(fig.diagram) << " not drawn: "
      << esc(tail_lines(read_text_file((r.out / "diagrams").string() + "/" +
                                       fs::path(pit->second.rel).stem().string() + ".log"), 3))
      << "</p>\n";
  }
}

void render_facts_table(std::ostream& h, const Report& r, const FigureEntry& fig,
                        const std::vector<Row>& rs) {
  const std::string spec = esc(r.model.spec);
  if (rs.empty()) {
    h << "<p class=\"meta\">" << spec << " states no numeric fact for this figure that a run can check"
      << (fig.experiments.empty() && !fig.diagram.empty() ? " (a block diagram: compare the picture)" : "")
      << ".</p>\n";
    return;
  }
  h << "<table class=\"facts\">\n<tr><th>" << spec << " statement</th><th>" << spec
    << " value</th><th>measured</th><th>tolerance</th><th>metric</th><th>result</th></tr>\n";
  for (const Row& row : rs) {
    const Fact& fa = *row.fact;
    const Experiment& e = r.experiment(fa.experiment);
    h << "<tr class=\"fact " << (row.result.pass ? "pass" : "fail") << "\"><td>"
      << (fa.tag.empty() ? "" : esc(fa.tag) + " ") << esc(fa.statement)
      << (fig.experiments.size() > 1 ? " <span class=\"meta\">(" + esc(e.stem) + ")</span>" : "")
      << "</td><td class=\"num\">" << (fa.compare == "near" ? "" : esc(fa.compare) + " ")
      << num(fa.spec_value) << "</td><td class=\"num\">"
      << (row.result.evaluated ? num(row.result.measured) : "—") << "</td><td class=\"tol\">"
      << "<span class=\"tolv\">" << esc(describe_tolerance(fa)) << "</span><div class=\"why\">"
      << esc(fa.why) << "</div></td>"
      << "<td class=\"metric\"><code>" << esc(fa.metric) << "</code>"
      << (row.result.error.empty() ? "" : "<div class=\"missing\">" + esc(row.result.error) + "</div>")
      << "</td><td class=\"result\">" << (row.result.pass ? "pass" : "FAIL") << "</td></tr>\n";
  }
  h << "</table>\n";
}

/// One figure's section: heading, experiments, figures and block picture, the source's text,
/// note, errata and proposals, facts.
void render_figure(std::ostream& h, const Report& r, const FactsFile& f, const FigureEntry& fig,
                   std::set<std::string>& shown) {
  const auto it = r.rows.find(&fig);
  const std::vector<Row> none;
  const auto& rs = it == r.rows.end() ? none : it->second;
  const auto bad = failures(rs);
  h << "<section class=\"figure\" id=\"" << esc(fig.id) << "\">\n<h3>Fig. " << esc(fig.number)
    << " — " << esc(fig.title) << " "
    << (rs.empty() ? "" : bad ? "<span class=\"badge fail\">FAIL</span>" : "<span class=\"badge pass\">PASS</span>")
    << "</h3>\n";
  if (!fig.experiments.empty()) {
    h << "<p class=\"meta\">Experiment" << (fig.experiments.size() > 1 ? "s" : "") << ": ";
    for (std::size_t k = 0; k < fig.experiments.size(); ++k) {
      const Experiment& e = r.experiment(fig.experiments[k]);
      h << (k ? ", " : "") << "<code>" << esc(e.path) << "</code>"
        << (e.completed ? "" : " <span class=\"missing\">(FAILED, see <a href=\"" +
                                   url("runs/" + e.stem + ".log") + "\">its log</a>)</span>");
    }
    h << "</p>\n";
  }
  h << "<div class=\"pictures\">\n";
  render_figures(h, r, fig, shown);
  for (const auto& ep : fig.experiments) render_animations_of(h, r.experiment(ep), shown);
  render_picture(h, r, fig);
  h << "</div>\n";
  h << "<blockquote><b>" << esc(r.model.spec) << " " << esc(fig.spec_section) << ":</b> "
    << esc(fig.spec_text) << "</blockquote>\n";
  if (!fig.note.empty()) h << "<p class=\"note\"><b>Note:</b> " << esc(fig.note) << "</p>\n";
  if (!fig.errata.empty() || !fig.proposals.empty()) {
    h << "<p><b>Errata and proposals that apply:</b></p>\n<ul>\n";
    auto item = [&](const std::string& id) {
      std::string text;
      for (const auto& [k, v] : f.notes)
        if (k == id) text = v;
      h << "<li><b>" << esc(id) << "</b>" << (text.empty() ? "" : ": " + esc(text)) << "</li>\n";
    };
    for (const auto& id : fig.errata) item(id);
    for (const auto& id : fig.proposals) item(id);
    h << "</ul>\n";
  }
  render_facts_table(h, r, fig, rs);
  h << "</section>\n";
  if (const auto a = r.analyses.find(fig.id); a != r.analyses.end())
    for (const auto& [entry, sec] : a->second) h << sec.html;
}

void render_chapters(std::ostream& h, const Report& r, std::set<std::string>& shown) {
  for (const auto& f : r.files) {
    h << "<h2 id=\"" << esc("chapter-" + f.chapter) << "\">" << esc(f.title) << "</h2>\n";
    if (!f.source.empty()) h << "<p class=\"meta\">" << esc(f.source) << " · facts: <code>"
                             << esc(f.path) << "</code></p>\n";
    for (const auto& fig : f.figures) render_figure(h, r, f, fig, shown);
  }
}

void render_experiments(std::ostream& h, const Report& r) {
  h << "<h2 id=\"experiments\">Experiments</h2>\n<table id=\"experiment-table\">\n<tr><th>file</th>"
       "<th>status</th><th>wall time of the run</th><th>rows</th><th>figures</th><th>files</th></tr>\n";
  for (const auto& e : r.exps) {
    const Job& j = r.jobs[e.job];
    h << "<tr class=\"experiment " << (e.completed ? "pass" : "fail") << "\"><td><code>" << esc(e.path)
      << "</code></td><td class=\"result\">"
      << (e.completed ? "completed" : "FAILED (exit " + std::to_string(j.status) + ")")
      << "</td><td class=\"num\">" << num(e.wall) << " s</td><td class=\"num\">"
      << (e.log ? std::to_string(e.log->rows()) : "—") << "</td><td class=\"num\">" << e.figures.size()
      << "</td><td><a href=\"" << url("runs/" + e.stem + ".csv") << "\">CSV</a> · <a href=\""
      << url("runs/" + e.stem + ".json") << "\">JSON</a> · <a href=\"" << url("runs/" + e.stem + ".log")
      << "\">log</a>";
    for (const auto& a : e.animations)
      if (!a.rel.empty()) h << " · <a href=\"" << url(a.rel) << "\">animation " << esc(a.id) << "</a>";
    if (!e.completed)
      h << "<pre>" << esc(tail_lines(read_text_file(j.log), 6)) << "</pre>";
    h << "</td></tr>\n";
  }
  h << "</table>\n";
}

/// The figures (and animations) of the experiments that no figure section shows.
void render_other_figures(std::ostream& h, const Report& r, std::set<std::string>& shown) {
  h << "<h2 id=\"other\">Other figures</h2>\n<p class=\"meta\">" << esc(r.model.other_figures)
    << "</p>\n";
  bool any_other = false;
  for (const auto& e : r.exps)
    for (const auto& id : e.figures) {
      if (shown.count(e.stem + "/" + id)) continue;
      if (!any_other) h << "<div class=\"pictures\">\n";
      any_other = true;
      const std::string rel = "figures/" + e.stem + "/" + id;
      h << "<figure><a href=\"" << url(rel + ".svg") << "\"><img class=\"plot\" src=\"" << url(rel + ".png")
        << "\" alt=\"" << esc(id + " of " + e.stem) << "\"></a><figcaption class=\"meta\">"
        << esc(e.stem + " / " + id) << "</figcaption></figure>\n";
    }
  for (const auto& e : r.exps) {
    if (shown.count(e.stem) || e.animations.empty()) continue;
    if (!any_other) h << "<div class=\"pictures\">\n";
    any_other = true;
    render_animations_of(h, e, shown);
  }
  h << (any_other ? "</div>\n" : "<p>None.</p>\n");
}

/// DIR/index.html, written whole (never a half-written page).
void write_page(const Report& r) {
  std::ostringstream h;
  std::set<std::string> shown;  // "stem/figure" (and "stem": its animations) already shown
  render_head(h, r);
  render_summary(h, r);
  render_contents(h, r);
  render_chapters(h, r, shown);
  render_experiments(h, r);
  render_other_figures(h, r, shown);
  h << "</body>\n</html>\n";
  engine::write_file_atomic((r.out / "index.html").string(), h.str());
}

/// The summary line on stdout; each failed fact and experiment on stderr.
void print_summary(const Report& r) {
  std::cout << "report: " << r.checked << " facts, " << r.passed << " passed, " << r.failed()
            << " failed; " << r.exps.size() << " experiments, " << r.failed_exps << " failed; "
            << num(r.wall) << " s; wrote " << (r.out / "index.html").string() << "\n";
  if (r.failed() > 0) {
    for (const auto& f : r.files)
      for (const auto& fig : f.figures) {
        const auto it = r.rows.find(&fig);
        if (it == r.rows.end()) continue;
        for (const Row& row : it->second)
          if (!row.result.pass)
            std::cerr << "report: FAIL " << row.fact->where << " (Fig. " << fig.number << "): "
                      << row.fact->statement << ": " << r.model.spec << " "
                      << num(row.fact->spec_value) << ", measured "
                      << (row.result.evaluated ? num(row.result.measured) : "none") << " ("
                      << describe_tolerance(*row.fact) << ")"
                      << (row.result.error.empty() ? "" : ": " + row.result.error) << "\n";
      }
  }
  for (const auto& [after, secs] : r.analyses)
    for (const auto& [entry, sec] : secs)
      if (!sec.ok) std::cerr << "report: analysis FAIL " << sec.failure << "\n";
  for (const auto& e : r.exps)
    if (!e.completed)
      std::cerr << "report: experiment " << e.path << " failed (exit " << r.jobs[e.job].status
                << "): see " << r.jobs[e.job].log << "\n";
}

}  // namespace

int build_report(const Model& model, const Settings& s) {
  const auto t0 = Clock::now();
  Report r(model, s);
  load_facts_files(r);  // a malformed file: no page
  list_experiments(r);
  prepare_folder(r.out);
  plan_jobs(r);
  collect_runs(r);
  draw_animations(r);
  compare_facts(r);
  compute_analyses(r);
  r.wall = seconds_since(t0);
  write_page(r);
  print_summary(r);
  return r.ok() ? 0 : 1;
}

}  // namespace report
