#include "cli/animate_cmd.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "anim/animation_spec.h"
#include "anim/render.h"
#include "blocksim/blocksim.h"
#include "cli/model_options.h"
#include "engine/infra/errors.h"
#include "engine/infra/suggest.h"
#include "engine/infra/text.h"
#include "report/facts.h"

namespace cli {
namespace {

namespace fs = std::filesystem;
using engine::text::quote;

[[noreturn]] void usage(const std::string& message) {
  UsageError e(message);
  e.command = "animate";
  throw e;
}

// The options that do not fit together, before anything is read.
void check_usage(const Options& o) {
  try {
    anim::output_format(*o.out);
  } catch (const std::invalid_argument& e) {
    usage(std::string("-o ") + e.what());
  }
  if (o.anim_from) return;
  if (*o.anim_kind == "arm")
    usage("--kind arm needs --from EXPERIMENT.xml: the arm is drawn with the DH table of that "
          "diagram's DhChain");
  if (o.anim_id)
    usage("--id picks an <animation> of --from EXPERIMENT.xml; without --from the defaults of "
          "a " + *o.anim_kind + " animation are drawn");
  const char* loading = !o.sets.empty()            ? "--set"
                        : !o.include_paths.empty() ? "--include-path"
                        : !o.plugins.empty()       ? "--plugin"
                                                   : nullptr;
  if (loading)
    usage(std::string(loading) + " needs --from EXPERIMENT.xml: it is an option of the diagram "
          "read");
}

// The run's CSV: t first, at least one row, t never decreasing.
engine::Log read_run_csv(const std::string& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status))
    throw std::runtime_error(path + ": no such file (the CSV of a run, written by blocksim run)");
  if (!fs::is_regular_file(status))
    throw std::runtime_error(path + ": not a regular file (the CSV of a run, written by blocksim "
                             "run)");
  engine::Log log = report::read_csv_log(path);
  if (log.columns.empty() || log.columns.front() != "t")
    throw std::runtime_error(
        path + ": the first column is " + quote(log.columns.empty() ? "" : log.columns.front()) +
        ", not t: a run's CSV begins with the time t (columns: " +
        engine::text::list(log.columns) + ")");
  if (log.rows() == 0) throw std::runtime_error(path + ": no rows: nothing to draw");
  for (long long k = 0; k < log.rows(); ++k) {
    const double t = log.at(k, 0);
    if (!std::isfinite(t))
      throw std::runtime_error(path + ": row " + std::to_string(k + 1) + ": t is not a finite "
                               "number");
    if (k > 0 && t < log.at(k - 1, 0))
      throw std::runtime_error(path + ": row " + std::to_string(k + 1) + ": t decreases (" +
                               engine::format_double(t) + " after " +
                               engine::format_double(log.at(k - 1, 0)) +
                               "): the rows of a run are in time order");
  }
  return log;
}

// The declared <animation> of --from to draw (--id's, else the only one of --kind), or a
// default element {id=kind, kind} when it declares none of that kind.
engine::ExtraElement declared_animation(const Options& o, const engine::Diagram& d) {
  anim::parse_animations(d);  // every declaration valid, ids unique (located errors)
  std::vector<const engine::ExtraElement*> all, of_kind;
  std::vector<std::string> ids, kind_ids;
  for (const auto& e : d.extras) {
    if (e.tag != "animation") continue;
    all.push_back(&e);
    ids.push_back(e.get("id"));
    if (e.get("kind") == *o.anim_kind) {
      of_kind.push_back(&e);
      kind_ids.push_back(e.get("id"));
    }
  }
  const std::string& from = *o.anim_from;
  if (o.anim_id) {
    for (const auto* e : all) {
      if (e->get("id") != *o.anim_id) continue;
      if (e->get("kind") != *o.anim_kind)
        throw std::runtime_error("--id " + *o.anim_id + ": the <animation> " + quote(*o.anim_id) +
                                 " of " + from + " has kind " + e->get("kind") +
                                 ", not --kind " + *o.anim_kind);
      return *e;
    }
    std::string msg = "--id " + *o.anim_id + ": " + from + " declares no <animation> " +
                      quote(*o.anim_id);
    if (ids.empty()) throw std::runtime_error(msg + " (it declares none)");
    const auto close = engine::closest_names(*o.anim_id, ids, 3);
    if (!close.empty()) msg += "; " + engine::did_you_mean(close);
    throw std::runtime_error(msg + " (its animations: " + engine::text::list(ids) + ")");
  }
  if (of_kind.size() > 1)
    throw std::runtime_error(from + " declares " + std::to_string(of_kind.size()) + " " +
                             *o.anim_kind + " animations (" + engine::text::list(kind_ids) +
                             "): pick one with --id");
  if (of_kind.size() == 1) return *of_kind.front();
  engine::ExtraElement e;
  e.tag = "animation";
  e.attributes = {{"id", *o.anim_kind}, {"kind", *o.anim_kind}};
  return e;
}

// `e` with the attributes of --fps, --speed, --trail, --size and --column replaced or added;
// each is first checked on its own, so a bad one is named by its option.
anim::AnimationSpec with_overrides(engine::ExtraElement e, const Options& o) {
  for (const auto& [name, value] : o.anim_overrides) {
    engine::ExtraElement alone;
    alone.tag = "animation";
    alone.attributes = {{"id", e.get("id")}, {"kind", e.get("kind")}, {name, value}};
    alone.loc = engine::SourceLoc{"--column " + name + "=" + value, 0, 0};
    try {
      anim::parse_animation(alone);
    } catch (const engine::DiagramError& err) {
      usage(err.what());
    }
    bool replaced = false;
    for (auto& [k, v] : e.attributes)
      if (k == name) v = value, replaced = true;
    if (!replaced) e.attributes.emplace_back(name, value);
  }
  return anim::parse_animation(e);
}

}  // namespace

int cmd_animate(const Options& o, const std::atomic<bool>& stop) {
  check_usage(o);
  const std::string& csv = o.file;
  const std::string& out = *o.out;
  const engine::Log log = read_run_csv(csv);

  std::shared_ptr<const engine::Diagram> diagram;  // --from: the DhChain of an arm is in it
  engine::ExtraElement element;
  if (o.anim_from) {
    diagram = blocksim::Model::read(*o.anim_from, model_options(o));
    element = declared_animation(o, *diagram);
  } else {
    element.tag = "animation";
    element.attributes = {{"id", *o.anim_kind}, {"kind", *o.anim_kind}};
  }
  const anim::AnimationSpec spec = with_overrides(element, o);
  anim::ResolvedAnimation resolved;
  try {
    resolved = anim::resolve(spec, log.columns, diagram.get());
  } catch (const engine::DiagramError& e) {
    throw std::runtime_error(csv + ": cannot draw animation " + quote(spec.id) + " (" +
                             spec.kind + ") from the columns of this CSV:\n" + e.what());
  }

  const auto interrupted = [&] {
    std::cerr << "blocksim: interrupted: " << out << " not written\n";
    return 130;
  };
  if (stop.load()) return interrupted();
  if (const fs::path dir = fs::path(out).parent_path(); !dir.empty()) fs::create_directories(dir);
  anim::RenderOptions options;
  options.stop = &stop;
  try {
    anim::render(resolved, log, out, options);
  } catch (const std::exception&) {
    // ffmpeg stopped by the same Ctrl-C (its process group) fails the render: an interrupt
    if (stop.load()) return interrupted();
    throw;
  }
  if (stop.load()) {  // the signal came after the last frame: the render is not kept
    std::error_code ec;
    fs::remove(out, ec);
    return interrupted();
  }
  if (!o.quiet) std::cout << "wrote " << out << "\n";
  return 0;
}

}  // namespace cli
