#include "cli/sweep_cmd.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "blocksim/sweep.h"
#include "cli/json_read.h"
#include "engine/output/mat_output.h"
#include "engine/infra/file_read.h"
#include "engine/output/output.h"
#include "engine/output/run_record.h"
#include "engine/infra/sha256.h"
#include "engine/infra/text.h"

namespace cli {
namespace {

namespace fs = std::filesystem;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string json_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i)
    out += (i ? ", " : "") + engine::json_string(items[i]);
  return out + "]";
}

std::string manifest_stem(const std::optional<std::pair<int, int>>& shard) {
  if (!shard) return "sweep";
  return "sweep.shard-" + std::to_string(shard->first) + "-of-" + std::to_string(shard->second);
}

// The side JSON of a manifest: what sweep-merge checks.
std::string sweep_json(const blocksim::Sweep& s, long points, const std::string& fp,
                       const std::string& file_sha, const std::optional<std::pair<int, int>>& shard,
                       const std::string& manifest, long listed, bool interrupted,
                       const std::vector<std::string>& merged_from) {
  std::vector<std::string> vary, sets, metrics;
  for (const auto& a : s.axes) vary.push_back(a.spec);
  for (const auto& [k, v] : s.sets) sets.push_back(k + "=" + v);
  for (const auto& m : s.metrics) metrics.push_back(m.name + "=" + m.metric.text());
  std::string j = "{\n";
  j += "  \"kind\": \"blocksim sweep manifest\",\n";
  j += "  \"fingerprint\": " + engine::json_string(fp) + ",\n";
  j += "  \"file\": " + engine::json_string(s.file) + ",\n";
  j += "  \"file_sha256\": " + engine::json_string(file_sha) + ",\n";
  j += "  \"vary\": " + json_list(vary) + ",\n";
  j += std::string("  \"zip\": ") + (s.zip ? "true" : "false") + ",\n";
  j += "  \"sets\": " + json_list(sets) + ",\n";
  j += "  \"metrics\": " + json_list(metrics) + ",\n";
  j += "  \"points\": " + std::to_string(points) + ",\n";
  j += "  \"shard\": " +
       (shard ? "{\"k\": " + std::to_string(shard->first) + ", \"n\": " +
                    std::to_string(shard->second) + "}"
              : std::string("null")) +
       ",\n";
  if (!merged_from.empty()) j += "  \"merged_from\": " + json_list(merged_from) + ",\n";
  j += "  \"manifest\": " + engine::json_string(manifest) + ",\n";
  j += "  \"runs_listed\": " + std::to_string(listed) + ",\n";
  j += std::string("  \"interrupted\": ") + (interrupted ? "true" : "false") + ",\n";
  j += "  \"blocksim_version\": " + engine::json_string(engine::blocksim_version()) + "\n";
  return j + "}\n";
}

// The equivalent `blocksim run` command of one point (so `blocksim rerun RUN.json` works):
// the sweep's arguments without the sweep options, plus the point's --set values, its --out
// and --run-name.
// The `blocksim run` command a point's record holds: the sweep's options that run also takes
// (read from the option table, so a new sweep-only option is never passed on to run), the
// point's values as --set, and its folder and name.
std::vector<std::string> run_argv(const Options& o, const blocksim::PointResult& r) {
  std::vector<std::string> out{"run"};
  for (std::size_t i = 2; i < o.argv.size(); ++i) {
    const std::string& a = o.argv[i];
    const OptionSpec* sweep = find_option(a, "sweep");
    if (!sweep) {  // the diagram FILE
      out.push_back(a);
      continue;
    }
    const bool takes_value = !sweep->metavar.empty();
    if (sweep->name != "--out" && find_option(a, "run")) {
      out.push_back(a);
      if (takes_value && i + 1 < o.argv.size()) out.push_back(o.argv[i + 1]);
    }
    if (takes_value) ++i;
  }
  for (const auto& [k, v] : r.params) {
    out.push_back("--set");
    out.push_back(k + "=" + v);
  }
  out.insert(out.end(), {"--out", *o.out, "--run-name", r.name});
  return out;
}

// A manifest in `dir` (sweep.json or sweep.shard-K-of-N.json) of a sweep whose fingerprint is
// not `fp`: its path and fingerprint ("" when there is none). An unreadable record counts as
// another sweep's.
std::string other_sweep_in(const std::string& dir, const std::string& fp) {
  static const std::regex manifest_name(R"(sweep(\.shard-[0-9]+-of-[0-9]+)?\.json)");
  std::error_code ec;
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (std::regex_match(e.path().filename().string(), manifest_name)) found.push_back(e.path());
  std::sort(found.begin(), found.end());
  for (const auto& p : found) {
    std::string theirs;
    try {
      const Json rec = parse_json_file(p.string(), "sweep record");
      if (const Json* f = rec.get("fingerprint")) theirs = f->string;
    } catch (const std::exception&) {
      theirs.clear();
    }
    if (theirs != fp)
      return p.string() + " has fingerprint " +
             (theirs.empty() ? std::string("(unreadable)") : theirs.substr(0, 12) + "...");
  }
  return "";
}

struct Row {
  long index;
  std::string text;  // one manifest line
  blocksim::PointStatus status;
};

}  // namespace

int cmd_sweep(const Options& o, const std::atomic<bool>& stop) {
  blocksim::Sweep sweep;
  sweep.file = o.file;
  sweep.zip = o.zip;
  sweep.sets = o.sets;
  sweep.settings = o.settings;
  sweep.max_output_bytes = o.max_output_bytes.value_or(engine::kDefaultMaxOutputBytes);
  std::optional<blocksim::Grid> grid;
  std::optional<blocksim::Model> base;
  try {
    for (const auto& v : o.varies) sweep.axes.push_back(blocksim::parse_axis(v));
    for (const auto& m : o.metrics) sweep.metrics.push_back(blocksim::parse_named_metric(m));
    grid.emplace(sweep.axes, sweep.zip);
    if (o.format != "csv")  // refused before any point runs: the plugin is loaded here
      if (const std::string why = engine::mat_unavailable(); !why.empty())
        throw blocksim::SweepError("--format " + o.format + ": " + why);
    blocksim::Options mo;
    mo.logs = o.logs;
    mo.log_states = o.log_states;
    mo.include_paths = o.include_paths;
    mo.plugins = o.plugins;
    mo.plugin_origin = "--plugin";
    base.emplace(blocksim::prepare_base(sweep, mo));
    (void)engine::resolve_settings(base->diagram().settings, sweep.settings, sweep.file);
  } catch (const blocksim::SweepError& e) {
    std::cerr << "blocksim: " << e.what() << "\n";
    return 2;
  } catch (const engine::DiagramError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }

  std::vector<long> indices;
  for (long i = 0; i < grid->size(); ++i)
    if (!o.shard || i % o.shard->second == o.shard->first - 1) indices.push_back(i);

  if (o.jobs > blocksim::hardware_threads())  // more threads than cores finish no sooner
    std::cerr << "blocksim: --jobs " << o.jobs << ": this machine has "
              << blocksim::hardware_threads() << " hardware threads; running at most "
              << blocksim::hardware_threads() << " at once\n";
  const std::string dir = *o.out;
  fs::create_directories(dir);
  const std::string fp = blocksim::fingerprint(sweep, *base);
  // The run names leave out the fixed --set values: a folder that holds another sweep's runs
  // (a manifest with another fingerprint) is refused before any run would overwrite them.
  if (const std::string other = other_sweep_in(dir, fp); !other.empty()) {
    std::cerr << "blocksim: --out " << dir << " holds the runs of another sweep (" << other
              << ", this sweep's " << fp.substr(0, 12)
              << "...: the diagram files, --vary, --zip, --set, run settings or --metric "
                 "differ), which this sweep would overwrite\n"
              << "  hint: use another --out, or remove that manifest to reuse the folder\n";
    return 2;
  }
  const std::string file_sha = engine::sha256_hex(read_file(sweep.file));
  const std::string start_time = engine::utc_now_iso8601();
  const auto t0 = std::chrono::steady_clock::now();

  std::mutex mu;
  std::vector<Row> rows;
  long finished = 0;
  blocksim::run_points(
      *base, sweep, *grid, indices, o.jobs,
      [&](blocksim::PointResult&& r) {
        if (r.interrupted) return;  // not a finished run: not listed, no files
        if (r.run) {
          // A point whose files cannot be written is an error row: the sweep goes on and the
          // manifest lists every point that finished (exit 3).
          try {
            write_point_files(dir, sweep, r, run_argv(o, r), start_time, o.format != "mat");
            if (o.format != "csv") {
              const std::string json = read_file((fs::path(dir) / (r.name + ".json")).string());
              std::vector<std::pair<std::string, std::string>> rec{
                  {"diagram", r.model->compiled()->file}, {"name", r.model->compiled()->name},
                  {"run_name", r.name}, {"start_time", start_time},
                  {"completed", r.run->completed ? "true" : "false"}, {"json", json}};
              engine::write_mat((fs::path(dir) / (r.name + ".mat")).string(), *r.model->compiled(),
                        r.run->log, rec);
            }
          } catch (const std::exception& e) {
            r.status = blocksim::PointStatus::kError;
            r.message = std::string("its files could not be written: ") + e.what() +
                        (r.message.empty() ? "" : "; " + r.message);
          }
        }
        Row row{r.index, blocksim::manifest_row(sweep, r), r.status};
        r.run.reset();
        r.model.reset();
        std::lock_guard<std::mutex> lock(mu);
        rows.push_back(std::move(row));
        ++finished;
        if (!o.quiet) {
          std::fprintf(stderr, "[%ld/%zu] %s %s (%.3g s)%s%s\n", finished, indices.size(),
                       r.name.c_str(), blocksim::status_name(r.status), r.wall_s,
                       r.message.empty() ? "" : ": ",
                       engine::text::clip(r.message.substr(0, r.message.find('\n'))).c_str());
        }
      },
      &stop);

  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.index < b.index; });
  std::string csv = blocksim::manifest_header(sweep);
  long failed = 0;
  for (const Row& r : rows) {
    csv += r.text;
    failed += r.status != blocksim::PointStatus::kCompleted;
  }
  const bool interrupted = stop.load() && rows.size() < indices.size();
  const std::string stem = manifest_stem(o.shard);
  const std::string manifest = (fs::path(dir) / (stem + ".csv")).string();
  engine::write_file_atomic(manifest, csv);
  engine::write_file_atomic((fs::path(dir) / (stem + ".json")).string(),
                            sweep_json(sweep, grid->size(), fp, file_sha, o.shard, stem + ".csv",
                                       static_cast<long>(rows.size()), interrupted, {}));
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (interrupted) {
    std::cerr << "blocksim: sweep interrupted: " << rows.size() << " of " << indices.size()
              << " runs finished and are listed in " << manifest << "\n";
    return 130;
  }
  if (!o.quiet)
    std::cout << "sweep: " << rows.size() << " runs (" << rows.size() - failed << " completed, "
              << failed << " failed) in " << wall << " s; wrote " << manifest << "\n";
  if (failed > 0) {
    std::cerr << "blocksim: " << failed << " of " << rows.size() << " runs failed (see the "
              << "status and message columns of " << manifest << ")\n";
    return 3;
  }
  return 0;
}

int cmd_sweep_merge(const Options& o) {
  struct Piece {
    std::string json_path, csv_path;
    std::string fingerprint;
    long points = 0;
    int k = 0, n = 0;
    bool interrupted = false;
    Json record;
  };
  const std::regex shard_name(R"(sweep\.shard-([0-9]+)-of-([0-9]+)\.json)");
  std::vector<Piece> pieces;
  auto fail = [](const std::string& msg) -> int {
    std::cerr << "blocksim: sweep-merge: " << msg << "\n";
    return 2;
  };
  for (const auto& d : o.files) {
    if (!fs::is_directory(d)) return fail("'" + d + "' is not a directory");
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(d))
      if (std::regex_match(e.path().filename().string(), shard_name)) found.push_back(e.path());
    std::sort(found.begin(), found.end());
    if (found.empty())
      return fail("'" + d + "' holds no sweep.shard-K-of-N.json (written by blocksim sweep "
                  "--shard K/N)");
    for (const auto& p : found) {
      Piece pc;
      pc.json_path = p.string();
      try {
        pc.record = parse_json_file(pc.json_path, "shard record");
      } catch (const std::exception& e) {
        return fail(e.what());
      }
      const Json* fp = pc.record.get("fingerprint");
      const Json* pts = pc.record.get("points");
      const Json* sh = pc.record.get("shard");
      const Json* man = pc.record.get("manifest");
      const Json* intr = pc.record.get("interrupted");
      if (!fp || !pts || !sh || !man || !sh->get("k") || !sh->get("n"))
        return fail(pc.json_path + ": not a shard record of blocksim sweep (fingerprint, points, "
                    "shard, manifest)");
      // Every count is checked before it is converted or used: a double outside long's or
      // int's range has no integer value, and the points bound what is allocated below.
      auto whole = [](const Json* v, double lo, double hi) {
        return v->kind == Json::Kind::kNumber && v->number >= lo && v->number <= hi &&
               v->number == std::floor(v->number);
      };
      const double max_points = static_cast<double>(blocksim::Grid::kMaxPoints);
      if (fp->kind != Json::Kind::kString)
        return fail(pc.json_path + ": \"fingerprint\" must be a string");
      if (!whole(pts, 0, max_points))
        return fail(pc.json_path + ": \"points\" must be a whole number in 0.." +
                    std::to_string(blocksim::Grid::kMaxPoints) + " (a sweep's largest grid)");
      const Json* k = sh->get("k");
      const Json* n = sh->get("n");
      if (!whole(n, 1, max_points) || !whole(k, 1, n->kind == Json::Kind::kNumber ? n->number : 0))
        return fail(pc.json_path + ": \"shard\" must hold whole numbers k and n with 1 <= k <= "
                    "n <= " + std::to_string(blocksim::Grid::kMaxPoints));
      pc.fingerprint = fp->string;
      pc.points = static_cast<long>(pts->number);
      pc.k = static_cast<int>(k->number);
      pc.n = static_cast<int>(n->number);
      const std::string expected_name = "sweep.shard-" + std::to_string(pc.k) + "-of-" +
                                        std::to_string(pc.n) + ".json";
      if (p.filename().string() != expected_name)
        return fail(pc.json_path + ": its \"shard\" says " + std::to_string(pc.k) + " of " +
                    std::to_string(pc.n) + ", its name " + p.filename().string());
      pc.interrupted = intr && intr->kind == Json::Kind::kBool && intr->boolean;
      // The manifest is a file beside the record, named by a plain file name: a record naming
      // a path elsewhere ("/etc/passwd", "../x.csv") is refused before anything is read.
      const std::string m = man->kind == Json::Kind::kString ? man->string : "";
      if (m.empty() || m == "." || m == ".." || m.find('/') != std::string::npos ||
          m.find('\0') != std::string::npos)
        return fail(pc.json_path + ": \"manifest\" must be a plain file name in the shard's "
                    "folder (such as sweep.shard-1-of-2.csv), got " +
                    (man->kind == Json::Kind::kString ? engine::text::quote(m) : "no string"));
      pc.csv_path = (fs::path(d) / m).string();
      pieces.push_back(std::move(pc));
    }
  }
  const Piece& first = pieces.front();
  for (const auto& p : pieces) {
    if (p.fingerprint != first.fingerprint)
      return fail(p.json_path + " and " + first.json_path +
                  " come from different sweeps (fingerprint " + p.fingerprint.substr(0, 12) +
                  "... vs " + first.fingerprint.substr(0, 12) +
                  "...: the diagram files, --vary, --zip, --set, run settings or --metric differ)");
    if (p.n != first.n)
      return fail(p.json_path + " is a shard of " + std::to_string(p.n) + ", " + first.json_path +
                  " of " + std::to_string(first.n));
    if (p.points != first.points)
      return fail(p.json_path + " says the sweep has " + std::to_string(p.points) + " points, " +
                  first.json_path + " " + std::to_string(first.points));
  }
  std::map<int, std::vector<std::string>> shard_sources;
  for (const auto& p : pieces) shard_sources[p.k].push_back(p.json_path);

  std::string header;
  std::map<long, std::vector<std::pair<std::string, std::string>>> by_index;  // line, source
  for (const auto& p : pieces) {
    std::string text;
    try {
      text = engine::read_regular_file(p.csv_path, engine::kMaxDataFileBytes, "shard manifest");
    } catch (const std::exception& e) {
      return fail(e.what());
    }
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    if (header.empty()) header = line;
    if (line != header)
      return fail(p.csv_path + ": its header differs from " + pieces.front().csv_path + "'s");
    int lineno = 1;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.empty()) continue;
      const auto comma = line.find(',');
      long idx = -1;
      try {
        std::size_t used = 0;
        idx = std::stol(line.substr(0, comma), &used);
        if (used != comma) idx = -1;
      } catch (const std::exception&) {
        idx = -1;
      }
      if (idx < 0 || idx >= p.points)
        return fail(p.csv_path + ":" + std::to_string(lineno) + ": index '" +
                    engine::text::clip(line.substr(0, comma)) + "' is not in 0.." +
                    std::to_string(p.points - 1));
      by_index[idx].emplace_back(line, p.csv_path);
    }
  }
  // Missing indices: the gaps between the listed ones (only the first few are named, so their
  // number never costs more than the manifests did).
  long missing_count = first.points - static_cast<long>(by_index.size());
  std::vector<std::string> missing, dup;
  long expect = 0;
  auto note_missing = [&](long upto) {
    for (; expect < upto && missing.size() < engine::text::kListLimit; ++expect)
      missing.push_back(std::to_string(expect));
  };
  for (const auto& [i, lines] : by_index) {
    note_missing(i);
    expect = i + 1;
    if (lines.size() > 1 && dup.size() < 5) {
      std::string where;
      for (const auto& [line, src] : lines) where += (where.empty() ? "" : ", ") + src;
      dup.push_back(std::to_string(i) + " (in " + where + ")");
    }
  }
  note_missing(first.points);
  long dup_count = 0;
  for (const auto& [i, lines] : by_index) dup_count += lines.size() > 1 ? 1 : 0;
  auto more = [](long total, std::size_t shown) {
    return total > static_cast<long>(shown)
               ? ", \u2026 (" + std::to_string(total - static_cast<long>(shown)) + " more)"
               : std::string();
  };
  if (missing_count > 0 || dup_count > 0) {
    std::string msg;
    if (missing_count > 0) {
      msg += std::to_string(missing_count) + " of " + std::to_string(first.points) +
             " indices missing: " + engine::text::list(missing) + more(missing_count, missing.size());
      std::vector<std::string> absent;  // every k is in 1..n (checked above)
      const long absent_count = first.n - static_cast<long>(shard_sources.size());
      for (int k = 1; k <= first.n && absent.size() < engine::text::kListLimit &&
                      static_cast<long>(absent.size()) < absent_count; ++k)
        if (!shard_sources.count(k)) absent.push_back(std::to_string(k));
      if (!absent.empty())
        msg += "; shards not given (of " + std::to_string(first.n) + "): " +
               engine::text::list(absent) + more(absent_count, absent.size());
      for (const auto& p : pieces)
        if (p.interrupted) msg += "; " + p.json_path + " was interrupted";
    }
    if (dup_count > 0)
      msg += std::string(msg.empty() ? "" : "; ") + "indices listed more than once: " +
             engine::text::list(dup, 5) + more(dup_count, dup.size());
    return fail(msg);
  }

  const std::string out = o.out.value_or(o.files.front());
  fs::create_directories(out);
  std::string csv = header + "\n";
  for (const auto& [i, lines] : by_index) csv += lines.front().first + "\n";
  const std::string manifest = (fs::path(out) / "sweep.csv").string();
  engine::write_file_atomic(manifest, csv);
  // The merged record: the first shard's, without its shard, naming the pieces.
  std::vector<std::string> from;
  for (const auto& p : pieces) from.push_back(p.csv_path);
  std::string merged = "{\n  \"kind\": \"blocksim sweep manifest\",\n  \"fingerprint\": " +
                       engine::json_string(first.fingerprint) + ",\n  \"points\": " +
                       std::to_string(first.points) + ",\n  \"shard\": null,\n  \"merged_from\": " +
                       json_list(from) + ",\n  \"manifest\": \"sweep.csv\",\n  \"runs_listed\": " +
                       std::to_string(by_index.size()) + ",\n  \"interrupted\": false,\n";
  for (const char* key : {"file", "file_sha256"})
    if (const Json* v = first.record.get(key))
      merged += std::string("  \"") + key + "\": " + engine::json_string(v->string) + ",\n";
  merged += "  \"blocksim_version\": " + engine::json_string(engine::blocksim_version()) + "\n}\n";
  engine::write_file_atomic((fs::path(out) / "sweep.json").string(), merged);
  if (!o.quiet)
    std::cout << "sweep-merge: " << pieces.size() << " shards, " << by_index.size()
              << " runs; wrote " << manifest << "\n";
  return 0;
}

}  // namespace cli
