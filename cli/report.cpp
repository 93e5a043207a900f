#include "cli/report.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/facts.h"
#include "cli/json_read.h"
#include "engine/output/output.h"
#include "engine/output/run_record.h"

namespace cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A report folder's marker: `blocksim report --out DIR` replaces DIR's runs/, figures/ and
/// diagrams/ only when DIR is new, empty or carries it.
constexpr const char* kMarker = ".blocksim-report";

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// ---- child processes ------------------------------------------------------------------------

/// One `blocksim ...` child: its argv, the file its stdout and stderr go to, and how it ended.
struct Job {
  std::vector<std::string> argv;
  std::string log;
  int status = -1;  ///< exit status; 128 + signal when killed
  double seconds = 0.0;
};

pid_t start(const Job& j) {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("report: fork failed");
  if (pid == 0) {
    const int fd = ::open(j.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_RDONLY);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    if (null >= 0) ::dup2(null, 0);
    std::vector<char*> args;
    for (const auto& a : j.argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    std::fprintf(stderr, "report: cannot execute %s\n", args[0]);
    ::_exit(127);
  }
  return pid;
}

/// Run every job, at most `parallel` at a time; returns when all have ended.
void run_jobs(std::vector<Job>& jobs, int parallel) {
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
  std::size_t next = 0;
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      running[start(jobs[next])] = {next, Clock::now()};
      ++next;
    }
    int st = 0;
    const pid_t pid = ::waitpid(-1, &st, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    Job& j = jobs[it->second.first];
    j.seconds = seconds_since(it->second.second);
    j.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    running.erase(it);
  }
}

std::string self_exe(const Options& o) {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) return p.string();
  return o.argv.empty() ? "blocksim" : o.argv.front();
}

// ---- HTML -------------------------------------------------------------------------------------

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

// A relative path inside the report folder as a URL: each segment percent-encoded where needed
// (run names may hold '=' or '+', which are fine; spaces and '#' are not).
std::string url(const std::string& rel) {
  std::string o;
  for (unsigned char c : rel) {
    if (std::isalnum(c) || std::string("/._-=+~").find(static_cast<char>(c)) != std::string::npos) {
      o += static_cast<char>(c);
    } else {
      char b[4];
      std::snprintf(b, sizeof b, "%%%02X", c);
      o += b;
    }
  }
  return o;
}

std::string num(double v) {
  if (std::isnan(v)) return "NaN";
  char b[40];
  std::snprintf(b, sizeof b, "%.7g", v);
  return b;
}

const char* kStyle = R"(
body { font-family: sans-serif; margin: 0 auto; max-width: 1250px; padding: 0 1.2em 3em;
       color: #222; line-height: 1.4; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 2px solid #ccc; margin-top: 2.2em; }
section.figure { border-top: 1px solid #ddd; margin-top: 2em; padding-top: 0.5em; }
.meta { color: #666; font-size: 0.9em; }
table { border-collapse: collapse; margin: 0.6em 0; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
td.num { text-align: right; font-family: monospace; white-space: nowrap; }
tr.pass td.result { background: #d9f2d9; color: #135e13; font-weight: bold; }
tr.fail td.result { background: #f8d0d0; color: #8b0000; font-weight: bold; }
.badge { display: inline-block; padding: 0 0.45em; border-radius: 0.3em; font-size: 0.8em;
         font-weight: bold; vertical-align: middle; }
.badge.pass { background: #d9f2d9; color: #135e13; } .badge.fail { background: #f8d0d0; color: #8b0000; }
.badge.none { background: #eee; color: #555; }
#summary { font-size: 1.1em; } #summary td { padding: 0.3em 0.8em; }
#summary.failed { outline: 3px solid #c00; }
.pictures { display: flex; flex-wrap: wrap; gap: 1em; align-items: flex-start; }
.pictures figure { margin: 0; max-width: 100%; }
.pictures img.plot { max-width: 100%; width: 760px; height: auto; border: 1px solid #ddd; }
img.diagram { max-width: 100%; max-height: 520px; border: 1px solid #ddd; background: #fff; }
blockquote { margin: 0.5em 0; padding: 0.3em 0.9em; border-left: 4px solid #9ab; background: #f6f8fa; }
.why { color: #555; font-size: 0.85em; }
table.facts { width: 100%; }
td.tol { min-width: 12em; max-width: 26em; }
.tolv { font-family: monospace; white-space: nowrap; }
td.metric { max-width: 24em; }
td.metric code { overflow-wrap: anywhere; }
td.result { text-align: center; }
.missing { color: #8b0000; font-weight: bold; }
ul.toc { columns: 3; font-size: 0.9em; }
code { font-size: 0.9em; }
)";

// ---- the report -------------------------------------------------------------------------------

struct Experiment {
  std::string path;  ///< as given (relative to the current directory)
  std::string stem;  ///< run name
  std::size_t job = 0;
  std::optional<engine::Log> log;
  std::string log_error;  ///< why there is no log
  double wall = 0.0;      ///< wall_seconds of the run record, else the child's time
  bool completed = false;
  std::vector<std::string> figures;  ///< <figure> ids rendered (PNG found)
};

struct Picture {
  std::string rel;  ///< diagrams/<name>.svg
  std::size_t job = 0;
};

std::vector<std::string> default_facts() {
  std::vector<std::string> out;
  for (const char* dir : {"diagrams/cobot", "diagrams/arm"}) {
    std::vector<std::string> here;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("facts_", 0) == 0 && e.path().extension() == ".json") here.push_back(e.path().string());
    }
    std::sort(here.begin(), here.end());
    out.insert(out.end(), here.begin(), here.end());
  }
  return out;
}

std::vector<std::string> experiments_in(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("exp_", 0) == 0 && e.path().extension() == ".xml") out.push_back(e.path().lexically_normal().string());
  }
  std::sort(out.begin(), out.end());
  return out;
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

}  // namespace

int cmd_report(const Options& o) {
  const auto t0 = Clock::now();
  const fs::path out = o.out.value_or("results/report");
  std::vector<std::string> fact_paths = o.facts.empty() ? default_facts() : o.facts;
  if (fact_paths.empty())
    throw std::runtime_error(
        "report: no facts files (diagrams/cobot/facts_*.json, diagrams/arm/facts_*.json): run it "
        "from the repository root or give --facts FILE");
  std::vector<FactsFile> files;
  for (const auto& p : fact_paths) files.push_back(load_facts(p));  // a malformed file: no page

  // Experiments: those the facts name, and (default facts) every exp_*.xml beside them.
  std::vector<Experiment> exps;
  std::map<std::string, std::size_t> by_path;
  auto add_exp = [&](const std::string& p) {
    const std::string key = fs::path(p).lexically_normal().string();
    if (by_path.count(key)) return;
    Experiment e;
    e.path = key;
    e.stem = fs::path(p).stem().string();
    for (const auto& x : exps)
      if (x.stem == e.stem)
        throw std::runtime_error("report: two experiments named '" + e.stem + "': " + x.path +
                                 " and " + e.path + " (their runs would overwrite each other)");
    by_path[key] = exps.size();
    exps.push_back(std::move(e));
  };
  for (const auto& f : files)
    for (const auto& fig : f.figures)
      for (const auto& e : fig.experiments) add_exp(e);
  if (o.facts.empty())
    for (const char* dir : {"diagrams/cobot", "diagrams/arm"})
      for (const auto& e : experiments_in(dir)) add_exp(e);

  // Start from empty output folders of our own (never the whole DIR the user named), and only
  // in a folder that is new, empty or an earlier report (its marker file): `--out results`
  // must not delete results/figures.
  {
    std::error_code ec;
    const bool fresh = !fs::exists(out) || fs::is_empty(out, ec);
    if (!fresh && !fs::exists(out / kMarker))
      throw std::runtime_error("report: " + out.string() +
                               " is not empty and holds no earlier report (no " + kMarker +
                               "): give --out a new or empty folder");
  }
  for (const char* sub : {"runs", "figures", "diagrams"}) fs::remove_all(out / sub);
  fs::create_directories(out);
  engine::write_file_atomic((out / kMarker).string(),
                            "written by blocksim report; the folder may be replaced by the next report\n");
  fs::create_directories(out / "runs");
  fs::create_directories(out / "figures");
  fs::create_directories(out / "diagrams");

  const std::string exe = self_exe(o);
  std::vector<Job> jobs;
  for (auto& e : exps) {
    e.job = jobs.size();
    jobs.push_back({{exe, "run", e.path, "--out", (out / "runs").string(), "--figures",
                     (out / "figures").string(), "--quiet"},
                    (out / "runs" / (e.stem + ".log")).string()});
  }
  std::map<std::string, Picture> pictures;  // key: diagram path + depth
  auto picture_key = [](const FigureEntry& f) {
    return f.diagram + (f.depth ? "#" + std::to_string(*f.depth) : "");
  };
  for (const auto& f : files)
    for (const auto& fig : f.figures) {
      if (fig.diagram.empty()) continue;  // a figure the project does not simulate
      const std::string key = picture_key(fig);
      if (pictures.count(key)) continue;
      const std::string name =
          fs::path(fig.diagram).stem().string() + (fig.depth ? "_depth" + std::to_string(*fig.depth) : "");
      Picture p{"diagrams/" + name + ".svg", jobs.size()};
      Job j{{exe, "draw", fig.diagram, "-o", (out / p.rel).string(), "--quiet"},
            (out / "diagrams" / (name + ".log")).string()};
      if (fig.depth) {
        j.argv.push_back("--depth");
        j.argv.push_back(std::to_string(*fig.depth));
      }
      jobs.push_back(std::move(j));
      pictures[key] = p;
    }
  for (Job& j : jobs)  // every run and draw searches the report's --include-path directories
    for (const auto& dir : o.include_paths) {
      j.argv.push_back("--include-path");
      j.argv.push_back(dir);
    }
  const int parallel = std::max(1, o.report_jobs.value_or(2));
  if (!o.quiet)
    std::cout << "report: " << exps.size() << " experiments, " << pictures.size()
              << " diagram pictures, " << parallel << " at a time\n" << std::flush;
  run_jobs(jobs, parallel);
  for (const auto& [key, p] : pictures) {  // a draw that succeeded quietly leaves no log
    std::error_code ec;
    if (jobs[p.job].status == 0 && fs::file_size(jobs[p.job].log, ec) == 0) fs::remove(jobs[p.job].log, ec);
  }

  // Results of each run: the CSV (also of an incomplete run: what it computed), the record.
  int failed_exps = 0;
  for (auto& e : exps) {
    const Job& j = jobs[e.job];
    e.completed = j.status == 0;
    failed_exps += e.completed ? 0 : 1;
    e.wall = j.seconds;
    const fs::path json = out / "runs" / (e.stem + ".json");
    if (fs::exists(json)) {
      try {
        const Json rec = parse_json_file(json.string(), "run record");
        if (const Json* w = find_key(rec, "wall_seconds"); w && w->kind == Json::Kind::kNumber)
          e.wall = w->number;
      } catch (const std::exception&) {
      }
    }
    const fs::path csv = out / "runs" / (e.stem + ".csv");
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
    for (const auto& f : fs::directory_iterator(out / "figures" / e.stem, ec))
      if (f.path().extension() == ".png") e.figures.push_back(f.path().stem().string());
    std::sort(e.figures.begin(), e.figures.end());
  }

  // Evaluate every fact. A fact of an experiment that did not complete fails, even if its
  // partial rows would satisfy it.
  struct Row {
    const Fact* fact;
    FactResult result;
  };
  std::map<const FigureEntry*, std::vector<Row>> rows;
  int checked = 0, passed = 0;
  for (const auto& f : files)
    for (const auto& fig : f.figures)
      for (const auto& fact : fig.facts) {
        const Experiment& e = exps[by_path.at(fact.experiment)];
        const engine::Log* log = e.completed && e.log ? &*e.log : nullptr;
        Row r{&fact, evaluate_fact(fact, log, e.log_error.empty() ? "no results" : e.log_error)};
        ++checked;
        passed += r.result.pass ? 1 : 0;
        rows[&fig].push_back(std::move(r));
      }
  const int failed = checked - passed;
  const double wall = seconds_since(t0);

  // ---- the page ----
  std::ostringstream h;
  const bool ok = failed == 0 && failed_exps == 0;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>blocksim conformance report" << (ok ? "" : " (FAILURES)") << "</title>\n"
    << "<style>" << kStyle << "</style>\n</head>\n<body>\n";
  h << "<h1>blocksim conformance report</h1>\n<p class=\"meta\">The simulations of <i>A Resizable "
       "Collaborative Robot</i> (Doc A) and the KUKA KR C 125/2 chapter (Doc B) against the "
       "facts SPEC.md states about each figure. Generated "
    << esc(engine::utc_now_iso8601()) << " by blocksim " << esc(engine::blocksim_version())
    << ", source " << esc(engine::blocksim_source_commit()) << ".</p>\n";
  h << "<table id=\"summary\"" << (ok ? "" : " class=\"failed\"") << ">\n"
    << "<tr><th>facts checked</th><td class=\"num\" id=\"facts-checked\">" << checked
    << "</td><th>passed</th><td class=\"num\" id=\"facts-passed\">" << passed
    << "</td><th>failed</th><td class=\"num\" id=\"facts-failed\">" << failed << "</td></tr>\n"
    << "<tr><th>experiments run</th><td class=\"num\" id=\"experiments-run\">" << exps.size()
    << "</td><th>completed</th><td class=\"num\" id=\"experiments-completed\">"
    << exps.size() - failed_exps << "</td><th>failed</th><td class=\"num\" id=\"experiments-failed\">"
    << failed_exps << "</td></tr>\n<tr><th>wall time</th><td class=\"num\" id=\"wall-time\">"
    << num(wall) << " s</td><th>result</th><td colspan=\"3\" id=\"result\">"
    << (ok ? "<span class=\"badge pass\">all facts hold</span>"
           : "<span class=\"badge fail\">FAILURES: see the marked rows</span>")
    << "</td></tr>\n</table>\n";

  // contents
  h << "<h2 id=\"contents\">Contents</h2>\n";
  for (const auto& f : files) {
    h << "<h3>" << esc(f.title) << "</h3>\n<ul class=\"toc\">\n";
    for (const auto& fig : f.figures) {
      const auto& rs = rows[&fig];
      const auto bad = std::count_if(rs.begin(), rs.end(), [](const Row& r) { return !r.result.pass; });
      h << "<li><a href=\"#" << esc(fig.id) << "\">Fig. " << esc(fig.number) << "</a> "
        << esc(fig.title) << " "
        << (rs.empty() ? "<span class=\"badge none\">no numeric fact</span>"
                       : bad ? "<span class=\"badge fail\">" + std::to_string(bad) + " failed</span>"
                             : "<span class=\"badge pass\">" + std::to_string(rs.size()) + " ok</span>")
        << "</li>\n";
    }
    h << "</ul>\n";
  }
  h << "<p><a href=\"#experiments\">Experiments</a> · <a href=\"#other\">Other figures</a></p>\n";

  std::set<std::string> shown;  // "stem/figure" already in a figure section
  for (const auto& f : files) {
    h << "<h2 id=\"" << esc("chapter-" + f.chapter) << "\">" << esc(f.title) << "</h2>\n";
    if (!f.source.empty()) h << "<p class=\"meta\">" << esc(f.source) << " · facts: <code>"
                             << esc(f.path) << "</code></p>\n";
    for (const auto& fig : f.figures) {
      const auto& rs = rows[&fig];
      const auto bad = std::count_if(rs.begin(), rs.end(), [](const Row& r) { return !r.result.pass; });
      h << "<section class=\"figure\" id=\"" << esc(fig.id) << "\">\n<h3>Fig. " << esc(fig.number)
        << " — " << esc(fig.title) << " "
        << (rs.empty() ? "" : bad ? "<span class=\"badge fail\">FAIL</span>" : "<span class=\"badge pass\">PASS</span>")
        << "</h3>\n";
      if (!fig.experiments.empty()) {
        h << "<p class=\"meta\">Experiment" << (fig.experiments.size() > 1 ? "s" : "") << ": ";
        for (std::size_t k = 0; k < fig.experiments.size(); ++k) {
          const Experiment& e = exps[by_path.at(fig.experiments[k])];
          h << (k ? ", " : "") << "<code>" << esc(e.path) << "</code>"
            << (e.completed ? "" : " <span class=\"missing\">(FAILED, see <a href=\"" +
                                       url("runs/" + e.stem + ".log") + "\">its log</a>)</span>");
        }
        h << "</p>\n";
      }
      h << "<div class=\"pictures\">\n";
      for (const auto& ep : fig.experiments) {
        const Experiment& e = exps[by_path.at(ep)];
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
      const std::string key = fig.diagram + (fig.depth ? "#" + std::to_string(*fig.depth) : "");
      const auto pit = pictures.find(key);
      if (pit == pictures.end()) {
        // no diagram: the note says why
      } else if (const Picture& pic = pit->second; jobs[pic.job].status == 0 && fs::exists(out / pic.rel)) {
        h << "<figure><a href=\"" << url(pic.rel) << "\"><img class=\"diagram\" src=\"" << url(pic.rel)
          << "\" alt=\"block diagram of " << esc(fig.diagram) << "\"></a><figcaption class=\"meta\">"
          << "block diagram: <code>" << esc(fig.diagram) << "</code>"
          << (fig.depth ? " (subsystems below depth " + std::to_string(*fig.depth) + " collapsed)" : "")
          << "</figcaption></figure>\n";
      } else {
        h << "<p class=\"missing\">block picture of " << esc(fig.diagram) << " not drawn: "
          << esc(tail_lines(read_text_file((out / "diagrams").string() + "/" +
                                           fs::path(pit->second.rel).stem().string() + ".log"), 3))
          << "</p>\n";
      }
      h << "</div>\n";
      h << "<blockquote><b>SPEC " << esc(fig.spec_section) << ":</b> " << esc(fig.spec_text)
        << "</blockquote>\n";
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
      if (rs.empty()) {
        h << "<p class=\"meta\">SPEC states no numeric fact for this figure that a run can check"
          << (fig.experiments.empty() && !fig.diagram.empty() ? " (a block diagram: compare the picture)" : "")
          << ".</p>\n";
      } else {
        h << "<table class=\"facts\">\n<tr><th>SPEC statement</th><th>SPEC value</th>"
             "<th>measured</th><th>tolerance</th><th>metric</th><th>result</th></tr>\n";
        for (const Row& r : rs) {
          const Fact& fa = *r.fact;
          const Experiment& e = exps[by_path.at(fa.experiment)];
          h << "<tr class=\"fact " << (r.result.pass ? "pass" : "fail") << "\"><td>"
            << (fa.tag.empty() ? "" : esc(fa.tag) + " ") << esc(fa.statement)
            << (fig.experiments.size() > 1 ? " <span class=\"meta\">(" + esc(e.stem) + ")</span>" : "")
            << "</td><td class=\"num\">" << (fa.compare == "near" ? "" : esc(fa.compare) + " ")
            << num(fa.spec_value) << "</td><td class=\"num\">"
            << (r.result.evaluated ? num(r.result.measured) : "—") << "</td><td class=\"tol\">"
            << "<span class=\"tolv\">" << esc(describe_tolerance(fa)) << "</span><div class=\"why\">"
            << esc(fa.why) << "</div></td>"
            << "<td class=\"metric\"><code>" << esc(fa.metric) << "</code>"
            << (r.result.error.empty() ? "" : "<div class=\"missing\">" + esc(r.result.error) + "</div>")
            << "</td><td class=\"result\">" << (r.result.pass ? "pass" : "FAIL") << "</td></tr>\n";
        }
        h << "</table>\n";
      }
      h << "</section>\n";
    }
  }

  // experiments
  h << "<h2 id=\"experiments\">Experiments</h2>\n<table id=\"experiment-table\">\n<tr><th>file</th>"
       "<th>status</th><th>wall time of the run</th><th>rows</th><th>figures</th><th>files</th></tr>\n";
  for (const auto& e : exps) {
    const Job& j = jobs[e.job];
    h << "<tr class=\"experiment " << (e.completed ? "pass" : "fail") << "\"><td><code>" << esc(e.path)
      << "</code></td><td class=\"result\">"
      << (e.completed ? "completed" : "FAILED (exit " + std::to_string(j.status) + ")")
      << "</td><td class=\"num\">" << num(e.wall) << " s</td><td class=\"num\">"
      << (e.log ? std::to_string(e.log->rows()) : "—") << "</td><td class=\"num\">" << e.figures.size()
      << "</td><td><a href=\"" << url("runs/" + e.stem + ".csv") << "\">CSV</a> · <a href=\""
      << url("runs/" + e.stem + ".json") << "\">JSON</a> · <a href=\"" << url("runs/" + e.stem + ".log")
      << "\">log</a>";
    if (!e.completed)
      h << "<pre>" << esc(tail_lines(read_text_file(j.log), 6)) << "</pre>";
    h << "</td></tr>\n";
  }
  h << "</table>\n";

  // figures no thesis-figure section shows (variants, figures that are not in the thesis)
  h << "<h2 id=\"other\">Other figures</h2>\n<p class=\"meta\">Figures the experiments render that "
       "no thesis-figure section above shows (figures that are not in the dissertation).</p>\n";
  bool any_other = false;
  for (const auto& e : exps)
    for (const auto& id : e.figures) {
      if (shown.count(e.stem + "/" + id)) continue;
      if (!any_other) h << "<div class=\"pictures\">\n";
      any_other = true;
      const std::string rel = "figures/" + e.stem + "/" + id;
      h << "<figure><a href=\"" << url(rel + ".svg") << "\"><img class=\"plot\" src=\"" << url(rel + ".png")
        << "\" alt=\"" << esc(id + " of " + e.stem) << "\"></a><figcaption class=\"meta\">"
        << esc(e.stem + " / " + id) << "</figcaption></figure>\n";
    }
  h << (any_other ? "</div>\n" : "<p>None.</p>\n");
  h << "</body>\n</html>\n";
  engine::write_file_atomic((out / "index.html").string(), h.str());

  std::cout << "report: " << checked << " facts, " << passed << " passed, " << failed << " failed; "
            << exps.size() << " experiments, " << failed_exps << " failed; " << num(wall)
            << " s; wrote " << (out / "index.html").string() << "\n";
  if (failed > 0) {
    for (const auto& f : files)
      for (const auto& fig : f.figures)
        for (const Row& r : rows[&fig])
          if (!r.result.pass)
            std::cerr << "report: FAIL " << r.fact->where << " (Fig. " << fig.number << "): "
                      << r.fact->statement << ": SPEC " << num(r.fact->spec_value) << ", measured "
                      << (r.result.evaluated ? num(r.result.measured) : "none") << " ("
                      << describe_tolerance(*r.fact) << ")"
                      << (r.result.error.empty() ? "" : ": " + r.result.error) << "\n";
  }
  for (const auto& e : exps)
    if (!e.completed)
      std::cerr << "report: experiment " << e.path << " failed (exit " << jobs[e.job].status
                << "): see " << jobs[e.job].log << "\n";
  return ok ? 0 : 1;
}

}  // namespace cli
