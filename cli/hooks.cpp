// Domain hooks of the run and check commands. The engine knows nothing of figures; the CLI
// links the plot library and calls it here.

#include <filesystem>
#include <iostream>

#include "cli/model_options.h"
#include "cli/options.h"
#include "anim/animation_spec.h"
#include "anim/render.h"
#include "plot/gnuplot.h"
#include "report/facts.h"

namespace cli {

blocksim::Options model_options(const Options& o) {
  blocksim::Options mo;  // figures: the <figure> elements are kept (plot/figure.h)
  mo.sets = o.sets;
  mo.logs = o.logs;
  mo.log_states = o.log_states;
  mo.log_origin = "--log";
  mo.log_state_origin = "--log-state";
  mo.include_paths = o.include_paths;
  mo.plugins = o.plugins;
  mo.plugin_origin = "--plugin";
  mo.max_output_bytes = o.max_output_bytes.value_or(engine::kDefaultMaxOutputBytes);
  mo.free_inputs = o.command != "run";  // a subsystem file on its own: its inports are free
  return mo;
}

std::string run_name_of(const std::string& base) {
  return std::filesystem::path(base).filename().string();
}

std::string figure_dir(const Options& o, const std::string& base) {
  return (std::filesystem::path(o.figures.value_or("figures")) / run_name_of(base)).string();
}

std::string animation_dir(const Options& o, const std::string& base) {
  return (std::filesystem::path(o.animations.value_or("animations")) / run_name_of(base)).string();
}

void before_run(const Options& o, const engine::Diagram& d, const engine::CompiledDiagram& cd) {
  // A misspelt column or a bad value of an <animation> fails now, not after the simulation
  // (so does one of more frames than an animation may have, from the run's t_end).
  anim::check_animations(d, plot::logged_columns(cd),
                         o.settings.t_end ? o.settings.t_end : d.settings.t_end);
  if (o.animations && anim::parse_animations(d).empty())
    std::cerr << "blocksim: warning: " << o.file << " declares no <animation>: --animations "
              << *o.animations << " draws nothing\n";
  if (!o.animations && !o.animation_formats.empty())
    std::cerr << "blocksim: warning: --animation-format without --animations DIR: no "
                 "animation is drawn\n";
  if (!o.figures) return;
  // A misspelt column in a figure fails now, not after the whole simulation.
  if (plot::check_figures(d, plot::logged_columns(cd)).empty())
    std::cerr << "blocksim: warning: " << o.file
              << " declares no <figure>: --figures " << *o.figures << " draws nothing\n";
}

void after_run(const Options& o, const engine::Diagram& d, const engine::CompiledDiagram&,
               const engine::RunResult& r, const std::string& base) {
  if (!o.figures) return;
  if (r.log.rows() == 0) {
    std::cerr << "blocksim: no rows logged: figures not drawn\n";
    return;
  }
  try {
    const plot::RunInfo run{run_name_of(base), o.sets};
    for (const plot::Rendered& f : plot::render_all(d, r.log, base + ".csv", figure_dir(o, base), run)) {
      if (!f.warnings.empty()) std::cerr << "blocksim: gnuplot (" << f.script << "):\n" << f.warnings;
      if (!o.quiet) std::cout << "wrote " << f.png << " and " << f.svg << "\n";
    }
  } catch (const std::exception& e) {
    if (r.completed) throw;  // an incomplete run's own error is the one to report
    std::cerr << "blocksim: figures not drawn: " << e.what() << "\n";
  }
}

int render_animations(const Options& o, const engine::Diagram& d, const engine::RunResult& r,
                      const std::string& base, const std::atomic<bool>* stop) {
  namespace fs = std::filesystem;
  if (!o.animations || anim::parse_animations(d).empty()) return 0;
  const auto stopped = [&] { return stop && stop->load(); };
  if (stopped()) {  // the run itself was interrupted: nothing more is started
    std::cerr << "blocksim: interrupted: animations not drawn\n";
    return 130;
  }
  if (r.log.rows() == 0) {
    std::cerr << "blocksim: no rows logged: animations not drawn\n";
    return 0;
  }
  std::vector<anim::ResolvedAnimation> animations;
  engine::Log csv_log;  // --format csv keeps no row in memory: the CSV is read back
  const engine::Log* log = &r.log;
  try {
    if (!r.log.kept()) {
      csv_log = report::read_csv_log(base + ".csv");
      log = &csv_log;
    }
    animations = anim::check_animations(d, log->columns);
    fs::create_directories(animation_dir(o, base));
  } catch (const std::exception& e) {
    std::cerr << "blocksim: animations not drawn: " << e.what() << "\n";
    return 1;
  }
  const std::vector<std::string> formats =
      o.animation_formats.empty() ? std::vector<std::string>{"mp4", "html"} : o.animation_formats;
  anim::RenderOptions options;
  options.stop = stop;
  int status = 0;
  for (const auto& a : animations)
    for (const auto& format : formats) {
      const std::string path = (fs::path(animation_dir(o, base)) / (a.spec.id + "." + format)).string();
      const auto interrupted = [&] {
        std::cerr << "blocksim: interrupted: animation '" << a.spec.id << "' not written to "
                  << path << "\n";
        return 130;
      };
      try {
        anim::render(a, *log, path, options);
      } catch (const std::exception& e) {
        // ffmpeg stopped by the same Ctrl-C (its process group) fails the render: an interrupt
        if (stopped() || dynamic_cast<const anim::Interrupted*>(&e)) return interrupted();
        std::cerr << "blocksim: animation '" << a.spec.id << "' not written to " << path << ": "
                  << e.what() << "\n";
        status = 1;
        continue;
      }
      if (stopped()) {  // the signal came after the last frame: the render is not kept
        std::error_code ec;
        fs::remove(path, ec);
        return interrupted();
      }
      if (!o.quiet) std::cout << "wrote " << path << "\n";
    }
  return status;
}

std::vector<std::string> check_warnings(const engine::Diagram& d,
                                        const engine::CompiledDiagram& cd) {
  plot::check_figures(d, plot::logged_columns(cd));  // throws DiagramError per problem
  anim::check_animations(d, plot::logged_columns(cd), d.settings.t_end);
  std::vector<std::string> out;
  for (int b = 0; b < cd.num_blocks(); ++b) {
    const auto& L = cd.layout(b);
    for (const auto& w : L.block->check_warnings())
      out.push_back((L.loc.known() ? L.loc.str() + ": " : "") + "block '" + L.id + "' (" +
                    L.block->type() + "): " + w);
  }
  return out;
}

}  // namespace cli
