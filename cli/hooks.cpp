// Domain hooks of the run and check commands. The engine knows nothing of figures; the CLI
// links the plot library and calls it here.

#include <filesystem>
#include <iostream>

#include "cli/model_options.h"
#include "cli/options.h"
#include "anim/animation_spec.h"
#include "plot/gnuplot.h"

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

void before_run(const Options& o, const engine::Diagram& d, const engine::CompiledDiagram& cd) {
  // A misspelt column or a bad value of an <animation> fails now, not after the simulation
  // (so does one of more frames than an animation may have, from the run's t_end).
  anim::check_animations(d, plot::logged_columns(cd),
                         o.settings.t_end ? o.settings.t_end : d.settings.t_end);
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
