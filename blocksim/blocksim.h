#pragma once
/// blocksim as a library: load an experiment file, set parameters by path, run, read a logged
/// signal as an Eigen vector.
///
///   auto m = blocksim::Model::load("diagrams/cobot/exp_5_3_line_free_resize.xml");
///   m.set("kin.l_u", 1.0).set("rs.dl_1", 0.04);     // dotted paths, engine/loading/parameters.h
///   blocksim::Result r = m.run();                    // the file's run settings
///   Eigen::VectorXd l1 = r.column("l1");
///
/// Link with `find_package(blocksim REQUIRED)` and `target_link_libraries(app PRIVATE
/// blocksim::blocksim)`. Every block library is registered. A set() of a path the parameter
/// table has, whose dependents reach no block type, file name, address or run setting and
/// change no size, evaluates only those dependents again and swaps the blocks made again into
/// a copy of the compiled model (engine::reparameterize, engine/compiling/reinit.h): no file is read.
/// Otherwise the files are loaded again with every set() so far, and the fresh blocks are
/// swapped in (engine::reinitialize) or, when a size or the structure changed, the model is
/// compiled again. Errors throw engine::DiagramError (load, compile, unknown path) with the
/// file:line and a suggestion.
///
/// Threads. A Model is a value: a copy shares with the original only immutable state (the
/// registry, the loaded Diagram with its blocks and ParameterTable, the CompiledDiagram), and
/// set() never modifies what it shares — it builds new ones and points the copy at them. So
/// different copies may be set() and run() on different threads at once (a sweep: copy one
/// base model per point); their runs equal serial ones bit for bit
/// (tests/concurrency/model_sweep_test.cpp). One Model object is not to be set() from two
/// threads at once (like any value); run() is const and may be called concurrently.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/analysis/linearize.h"
#include "engine/compiling/compile.h"
#include "engine/model/diagram.h"
#include "engine/output/output.h"
#include "engine/loading/parameters.h"
#include "engine/model/registry.h"
#include "engine/compiling/reinit.h"
#include "engine/running/simulation.h"

namespace blocksim {

struct Options {
  /// Keep the <figure> and <animation> elements of experiment files (Diagram::extras,
  /// plot/figure.h, anim/animation_spec.h); when false they are an error like any other
  /// element the engine does not know.
  bool figures = true;
  /// Extra signals to log: (address, column name), as `--log ADDR=NAME`.
  std::vector<std::pair<std::string, std::string>> logs;
  /// Blocks whose internal states are logged (qualified ids), as `--log-state ID`.
  std::vector<std::string> log_states;
  /// Directories `<subsystem file=...>` may read besides the file's own directory tree, as
  /// `--include-path DIR` (engine::LoadOptions::include_paths).
  std::vector<std::string> include_paths;
  /// Block plugins to load (engine/loading/plugins.h), as `--plugin FILE`: paths relative to
  /// the current directory. Their types and those of the diagram's <plugin file=...> elements
  /// join the built-in ones in this model's registry only.
  std::vector<std::string> plugins;
  /// A run whose log, written as CSV, may exceed this many bytes is refused before it starts
  /// (engine::check_output_cap; 0: no cap), as `blocksim run --max-output`.
  double max_output_bytes = engine::kDefaultMaxOutputBytes;
  /// Parameter values set when the files are loaded, (dotted path, expression), as
  /// `--set PATH=EXPR`: overrides() starts with them, and every set() adds to them.
  std::vector<std::pair<std::string, std::string>> sets;
  /// Bind the inports of a subsystem file loaded on its own to zero placeholder sources
  /// (blocksim/free_inputs.h), so that it compiles, as `blocksim check|graph|draw` do;
  /// Model::free_inputs() names them.
  bool free_inputs = false;
  /// The file name in the messages about a bad `logs` or `log_states` entry ("--log" and
  /// "--log-state" on the command line).
  std::string log_origin = "log";
  std::string log_state_origin = "log-state";
  /// The file name in the messages about a bad `plugins` entry ("--plugin" on the command line).
  std::string plugin_origin = "plugins";
};

/// One run's logged columns and statistics.
class Result {
 public:
  explicit Result(engine::RunResult r) : r_(std::move(r)) {}
  bool completed() const { return r_.completed; }
  Eigen::VectorXd t() const { return r_.log.column("t"); }
  /// A logged column by name; throws std::out_of_range naming the known columns.
  Eigen::VectorXd column(const std::string& name) const { return r_.log.column(name); }
  const std::vector<std::string>& columns() const { return r_.log.columns; }
  const engine::RunResult& raw() const { return r_; }

 private:
  engine::RunResult r_;
};

class Model {
 public:
  /// Load and compile `file` (subsystem files relative to it).
  static Model load(const std::string& file, Options options = {});

  /// Load `file` with `options` (its `sets`, figures, include paths) without compiling it: the
  /// diagram with its parameter table, as load() reads it (no free inputs bound).
  static std::shared_ptr<const engine::Diagram> read(const std::string& file,
                                                     const Options& options = {});

  /// Set a parameter or block attribute by its dotted path ("loop.G3", "mu"); `expression` is
  /// evaluated where the parameter stands. Throws engine::DiagramError for an unknown path
  /// (with the closest paths), leaving the model as it was.
  Model& set(const std::string& path, const std::string& expression);
  Model& set(const std::string& path, const char* expression) {
    return set(path, std::string(expression));
  }
  Model& set(const std::string& path, double value);
  Model& set(const std::string& path, const Eigen::VectorXd& value);
  /// Several changes as one: each applied in turn, or, when one of them alone does not load
  /// (a TimeSeries' times and values that change length together), all of them in one load.
  /// Throws engine::DiagramError, leaving the model as it was.
  Model& set(const std::vector<std::pair<std::string, std::string>>& changes);

  /// Run with the file's settings, each overridden by `settings` where given.
  Result run(const engine::SimSettings& settings = {}) const;

  /// A, B, C, D around the simulated state at time `at` (engine/analysis/linearize.h):
  /// `inputs` are signal addresses perturbed where they are read, `outputs` signal addresses
  /// read; run settings as run()'s. Throws engine::DiagramError for an address that is not a
  /// signal, `at` outside the run, a sample time a discrete block does not run at. A diagram
  /// with discrete states or sample times gives a discrete model of period `sample_time`
  /// (0: its smallest period); a continuous one with sample_time > 0 its zero-order-hold
  /// discretisation.
  engine::LinearModel linearize(const std::vector<std::string>& inputs,
                                const std::vector<std::string>& outputs, double at = 0.0,
                                const engine::SimSettings& settings = {},
                                double sample_time = 0.0) const;

  /// A copy that also logs `logs` (address, column name) and the states of `log_states`
  /// (compiled again; the loaded diagram and the values set are shared). Throws
  /// engine::DiagramError for an address or block that does not exist.
  Model with_logs(const std::vector<std::pair<std::string, std::string>>& logs,
                  const std::vector<std::string>& log_states) const;

  const std::string& file() const { return file_; }
  const Options& options() const { return options_; }
  /// The block types this model was loaded with: the built-in ones and its plugins'.
  const engine::Registry& registry() const { return *registry_; }

  /// The loaded diagram (with Options::free_inputs, the wrapper that binds the inports).
  const engine::Diagram& diagram() const { return *diagram_; }
  /// The inports bound to placeholders (Options::free_inputs), in order; empty otherwise.
  const std::vector<std::string>& free_inputs() const { return free_inputs_; }
  std::shared_ptr<const engine::CompiledDiagram> compiled() const { return compiled_; }
  const engine::ParameterTable& parameters() const { return *diagram_->parameters; }
  const std::vector<std::pair<std::string, std::string>>& overrides() const { return sets_; }
  /// How the last set() was applied: recompiled, or the report of the re-initialisation.
  bool last_recompiled() const { return recompiled_; }
  const engine::ReinitReport& last_reinit() const { return reinit_; }
  /// Whether the last set() loaded the files again (else only its dependents were evaluated
  /// again, engine::reparameterize; last_reinit().block_ids are the blocks made again).
  bool last_reloaded() const { return reloaded_; }

 private:
  Model() = default;
  std::shared_ptr<engine::Diagram> load_with(
      const std::vector<std::pair<std::string, std::string>>& sets) const;
  /// load_with(sets), its inports bound to placeholders (named in `free_inputs`) when
  /// Options::free_inputs says so; `registry` is the block types the load used (the built-in
  /// ones and the plugins').
  std::shared_ptr<engine::Diagram> load_bound(
      const std::vector<std::pair<std::string, std::string>>& sets,
      std::vector<std::string>& free_inputs,
      std::shared_ptr<const engine::Registry>& registry) const;
  std::vector<engine::LogRequest> extra_logs() const;

  std::string file_;
  Options options_;
  std::shared_ptr<const engine::Registry> builtins_;  // what every load starts from
  std::shared_ptr<const engine::Registry> registry_;  // builtins_ and the plugins of the last load
  std::vector<std::pair<std::string, std::string>> sets_;
  std::shared_ptr<const engine::Diagram> diagram_;
  std::shared_ptr<const engine::CompiledDiagram> compiled_;
  std::vector<std::string> free_inputs_;
  bool recompiled_ = true;
  bool reloaded_ = true;
  engine::ReinitReport reinit_;
};

}  // namespace blocksim
