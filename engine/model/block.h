#pragma once
/// Block: an immutable description of one diagram element.
///
/// A block declares, in its constructor, everything the engine needs: input and output ports
/// (name, shape, unit), the calc function of each output and the inputs it depends on *now*
/// (direct feedthrough), continuous states, discrete states with a sample time, major-step
/// memory ("modes"), zero-crossing functions, per-evaluation caches and scratch. Blocks never
/// hold time, state or signal values: those live in the per-simulation Workspace
/// (engine/running/workspace.h) and are reached through `Eval`, so every calc function is a pure
/// function of (t, x, u, memory).
///
/// THE RULE (what makes one CompiledDiagram shareable by any number of simulations on any
/// number of threads, as Drake's const System and per-run Context): after construction a
/// block is never written again. No `mutable` member, no `static` holding a value that
/// changes, no cache keyed on pointers, no object with hidden internal state (a muparser
/// `mu::Parser` evaluates on an internal stack: it is run state). What a block needs to write
/// during a run it declares, and the workspace holds one copy per simulation:
///   - states, discrete states, memory (modes): declare_state / declare_discrete_state /
///     declare_mode;
///   - a value shared by several outputs, computed once per evaluation: declare_cache (read
///     with `ev.cache(slot)`; see CacheSlot for the feedthrough rule);
///   - anything else (a parser bound to its own variables, work buffers): override
///     make_scratch(), read with `ev.scratch<T>()`.
/// What is parameter-independent (ports, sizes, the plan) belongs to the compiled model; what
/// a parameter change must rebuild is the block object itself (its members are parameters)
/// plus the scratch it creates from them (make_scratch is called per workspace).
///
/// Sizes may be inherited: a port declared `Shape::inherited()` gets its shape at compile time
/// from its connection, and `infer_sizes()` derives the remaining ones.

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "engine/model/kernel.h"
#include "engine/model/sample_time.h"
#include "engine/model/shape.h"

namespace engine {

class JacobianSink;

class Eval;
class SizeContext;
class MajorStep;

/// Writable view of an output, a derivative or a discrete-state slice (no allocation).
using VectorRef = Eigen::Map<Eigen::VectorXd>;
/// Read-only view of an input, a state or a memory slice.
using ConstVectorRef = Eigen::Map<const Eigen::VectorXd>;
using MatrixRef = Eigen::Map<Eigen::MatrixXd>;
using ConstMatrixRef = Eigen::Map<const Eigen::MatrixXd>;

/// Small handles returned by the declare_* calls (index into the block's own lists).
struct InputPort {
  int index = -1;
  bool operator==(const InputPort&) const = default;
};
struct OutputPort {
  int index = -1;
  bool operator==(const OutputPort&) const = default;
};
struct StateSlot {
  int index = -1;
};
struct DiscreteSlot {
  int index = -1;
};
struct ModeSlot {
  int index = -1;
};
struct ZeroCrossingSlot {
  int index = -1;
};

/// Per-simulation storage a block creates with make_scratch() (one per workspace): e.g. the
/// variables and the parser of an expression. Reached with `Eval::scratch<T>()`.
struct BlockScratch {
  virtual ~BlockScratch() = default;
  /// Called at the start of every run on the workspace (Workspace::reset): scratch that holds
  /// run state (a recorded input history) returns to its state before the first step here,
  /// keeping its storage so a later run does not allocate. Default: nothing.
  virtual void reset() {}
};

/// One cache entry's storage in a workspace: the value and the evaluation pass it belongs to.
struct CacheCell {
  virtual ~CacheCell() = default;
  std::uint64_t pass = 0;  ///< evaluation pass of the value; 0: never computed
  long fills = 0;          ///< times computed (for tests and benchmarks)
};
template <class T>
struct CacheValue final : CacheCell {
  T value{};
};

/// Handle of a per-evaluation cache entry of value type T (declare_cache). The entry is
/// computed at most once per evaluation pass, by the first of the block's calc functions that
/// reads it -- in execution order, so it sees current inputs provided every output that reads
/// it declares (at least) the cache's feedthrough. A cache may read an earlier cache.
template <class T>
struct CacheSlot {
  int index = -1;
};

/// The inputs an output depends on at the same instant: `Feedthrough::all()` (the safe choice:
/// a missing dependency would hide an algebraic loop), `kNoFeedthrough` / `Feedthrough::none()`,
/// or a list `{u_, v_}`. There is no default-constructed value: `Feedthrough{}` does not
/// compile, so neither "all" nor "none" is ever written as empty braces.
class Feedthrough {
 public:
  Feedthrough() = delete;
  Feedthrough(std::initializer_list<InputPort> ports) : all_(false), ports_(ports) {}
  explicit Feedthrough(std::vector<InputPort> ports) : all_(false), ports_(std::move(ports)) {}
  static Feedthrough all() { return Feedthrough(AllInputs{}); }
  static Feedthrough none() { return Feedthrough(std::vector<InputPort>{}); }
  bool is_all() const { return all_; }
  bool contains(InputPort p) const;
  const std::vector<InputPort>& ports() const { return ports_; }

 private:
  struct AllInputs {};
  explicit Feedthrough(AllInputs) : all_(true) {}
  bool all_ = true;
  std::vector<InputPort> ports_;
};

/// The output depends on no input now (states, memory or time only).
inline const Feedthrough kNoFeedthrough = Feedthrough::none();

/// How many elements a state/memory/zero-crossing slot has: fixed, or `factor` times the
/// width of a port (known after size inference).
struct SizeRule {
  enum class Kind { kFixed, kInput, kOutput };
  Kind kind = Kind::kFixed;
  int index = 0;   ///< port index for kInput/kOutput, element count for kFixed
  int factor = 1;
  static SizeRule fixed(int n) { return {Kind::kFixed, n, 1}; }
  static SizeRule like(InputPort p, int factor = 1) { return {Kind::kInput, p.index, factor}; }
  static SizeRule like(OutputPort p, int factor = 1) { return {Kind::kOutput, p.index, factor}; }
};

class Block {
 public:
  /// Type-erased output calc: called as calc(block, eval, y).
  using CalcFn = std::function<void(const Block&, const Eval&, VectorRef)>;

  struct InputDecl {
    std::string name;
    Shape shape;
    std::string unit;         ///< SI unit, "-" dimensionless, "" not stated
    std::string description;  ///< one line for the datasheet ("" not stated)
    std::string size_rule;    ///< the datasheet's size when it follows a parameter ("n", "shape
                              ///< of value"); "" prints the declared shape
  };
  struct OutputDecl {
    std::string name;
    Shape shape;
    CalcFn calc;
    Feedthrough feedthrough;
    std::string unit;
    std::string description;
    std::string size_rule;  ///< as InputDecl::size_rule
  };
  /// Continuous or discrete state vector: initial value x0, broadcast to `size` when x0 has a
  /// single element and the size rule gives more.
  struct StateDecl {
    std::string name;
    Eigen::VectorXd x0;
    std::optional<SizeRule> size;  ///< empty: x0.size()
  };
  struct ModeDecl {
    std::string name;
    SizeRule size;
    double initial = 0.0;
  };
  struct ZeroCrossingDecl {
    std::string name;
    SizeRule size;
  };
  struct CacheDecl {
    std::string name;
    Feedthrough feedthrough = Feedthrough::all();  ///< inputs the value depends on now
    std::function<std::unique_ptr<CacheCell>()> make;
    std::function<void(const Block&, const Eval&, CacheCell&)> calc;
  };

  Block(std::string id, std::string type) : id_(std::move(id)), type_(std::move(type)) {}
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  const std::string& id() const { return id_; }
  const std::string& type() const { return type_; }
  const SampleTime& sample_time() const { return sample_time_; }

  const std::vector<InputDecl>& inputs() const { return inputs_; }
  const std::vector<OutputDecl>& outputs() const { return outputs_; }
  const std::vector<StateDecl>& states() const { return states_; }
  const std::vector<StateDecl>& discrete_states() const { return discrete_states_; }
  const std::vector<ModeDecl>& modes() const { return modes_; }
  const std::vector<ZeroCrossingDecl>& zero_crossings() const { return zero_crossings_; }
  const std::vector<CacheDecl>& caches() const { return caches_; }

  /// Port lookup by name; -1 when absent.
  int input_index(std::string_view name) const;
  int output_index(std::string_view name) const;

  // ---- behaviour, overridden as needed; all default to "nothing to do" -------------------

  /// Derive inherited shapes from known ones (called repeatedly until nothing changes; on the
  /// final pass `ctx.final_pass()` is true and defaults may be applied). The default copies a
  /// single known input shape to every inherited output when the block has exactly one input.
  virtual void infer_sizes(SizeContext& ctx) const;
  /// x' for this block's continuous states (all slots, concatenated in declaration order).
  virtual void calc_derivatives(const Eval& ev, VectorRef xdot) const;
  /// New discrete state at a sample hit; `xd` holds the current value on entry.
  virtual void update_discrete(const Eval& ev, VectorRef xd) const;
  /// Zero-crossing functions (all slots, concatenated); a sign change is an event.
  virtual void calc_zero_crossings(const Eval& ev, VectorRef g) const;
  /// Called at every major step (after each accepted step, event and sample hit, and at t0):
  /// may update memory and reset continuous or discrete states through `m`. Returns true if
  /// it changed something that affects outputs, derivatives or zero-crossing functions (the
  /// engine then re-evaluates outputs, calls again until nothing changes, and restarts the
  /// solver); pure bookkeeping (histories, edge memory) is written silently and returns false.
  ///
  /// Who is called: every block that declares memory (declare_mode), a continuous state or a
  /// discrete state — exactly the blocks that have something `MajorStep` can write. A block
  /// with none of them has nothing update_major could change, so overriding it there is
  /// pointless (it is not called); a block with only zero crossings must declare a mode for
  /// what it remembers. Discrete-state blocks are called before their update_discrete.
  virtual bool update_major(const Eval& ev, MajorStep& m) const;
  /// False when update_major can never do anything for this instance (its parameters rule
  /// out every reset, limit and memory it would look at): compile() then leaves it out of
  /// the major-step calls. Default true.
  virtual bool updates_at_major_steps() const { return true; }
  /// Non-fatal findings about the block's own parameters, printed by `blocksim check`
  /// (e.g. a user path whose tangent disagrees with finite differences of its position).
  virtual std::vector<std::string> check_warnings() const { return {}; }
  /// Run-time scratch of this block, created once per workspace (default: none). It must
  /// depend on the block's parameters only; the block reaches it with `ev.scratch<T>()`.
  virtual std::unique_ptr<BlockScratch> make_scratch() const { return nullptr; }
  /// The output's behaviour as a kernel descriptor (engine/model/kernel.h), for the devirtualised
  /// execution plan; KernelOp::kNone (the default) runs the output's calc function. A block
  /// that returns a kernel must compute that output with run_kernel() on the same
  /// descriptor in its calc function too (Eval::kernel_args), so both paths are one code.
  virtual Kernel kernel(OutputPort) const { return {}; }
  /// The same for calc_derivatives (y is ẋ): kNone (the default) calls calc_derivatives;
  /// a block that returns a kernel computes its derivatives with run_kernel() on it too.
  virtual Kernel derivative_kernel() const { return {}; }

  // ---- linearization (engine/model/jacobian.h); the defaults declare nothing --------------

  /// The exact Jacobian of output `o` at the point `ev` shows: write ∂y_i/∂u, ∂y_i/∂x and
  /// ∂y_i/∂xd through `J` and return true. False (the default): not declared, the engine
  /// differentiates the output numerically.
  virtual bool output_jacobian(OutputPort o, const Eval& ev, JacobianSink& J) const;
  /// The same for ẋ (rows: the block's continuous states, all slots concatenated).
  virtual bool derivative_jacobian(const Eval& ev, JacobianSink& J) const;
  /// The same for the new discrete state of update_discrete (rows: the block's discrete
  /// states).
  virtual bool discrete_jacobian(const Eval& ev, JacobianSink& J) const;
  /// At a point where the block is not differentiable (a saturation exactly at a limit, a
  /// switch exactly at its threshold, a relay), one line saying where and which side's
  /// derivative the Jacobians above (or the numerical ones) take, e.g. "input at the upper
  /// limit 2: the saturated side (slope 0) is taken"; "" (the default) where it is smooth.
  virtual std::string nondifferentiable(const Eval& ev) const;

 protected:
  /// An input: name, shape, unit, a one-line description and, when the size follows a
  /// parameter, its rule for the datasheet ("n"). These declarations are the only description
  /// of a block's ports: the datasheet's port table, `blocksim blocks TYPE`, is built from them.
  InputPort declare_input(std::string name, Shape shape, std::string unit = "",
                          std::string description = "", std::string size_rule = "");

  /// An output: name, shape, calc function, the inputs it feeds through from (omitted:
  /// Feedthrough::all()), unit, a one-line description and a size rule (as declare_input).
  template <class B>
  OutputPort declare_output(std::string name, Shape shape,
                            void (B::*calc)(const Eval&, VectorRef) const,
                            Feedthrough feedthrough = Feedthrough::all(), std::string unit = "",
                            std::string description = "", std::string size_rule = "") {
    CalcFn fn = [calc](const Block& b, const Eval& ev, VectorRef y) {
      (static_cast<const B&>(b).*calc)(ev, y);
    };
    return add_output(std::move(name), shape, std::move(fn), std::move(feedthrough),
                      std::move(unit), std::move(description), std::move(size_rule));
  }
  OutputPort add_output(std::string name, Shape shape, CalcFn fn, Feedthrough feedthrough,
                        std::string unit, std::string description = "",
                        std::string size_rule = "");

  StateSlot declare_state(std::string name, Eigen::VectorXd x0,
                          std::optional<SizeRule> size = std::nullopt);
  DiscreteSlot declare_discrete_state(std::string name, Eigen::VectorXd x0,
                                      std::optional<SizeRule> size = std::nullopt);
  ModeSlot declare_mode(std::string name, SizeRule size, double initial = 0.0);
  ZeroCrossingSlot declare_zero_crossing(std::string name, SizeRule size);
  void set_sample_time(SampleTime st) { sample_time_ = st; }

  /// A value of type T computed by `calc` at most once per evaluation and read by any of the
  /// block's functions through `ev.cache(slot)`. `feedthrough`: the inputs calc reads now;
  /// every output that reads the cache must declare at least these (see CacheSlot).
  template <class B, class T>
  CacheSlot<T> declare_cache(std::string name, void (B::*calc)(const Eval&, T&) const,
                             Feedthrough feedthrough = Feedthrough::all()) {
    CacheDecl d;
    d.name = std::move(name);
    d.feedthrough = std::move(feedthrough);
    d.make = [] { return std::unique_ptr<CacheCell>(new CacheValue<T>()); };
    d.calc = [calc](const Block& b, const Eval& ev, CacheCell& cell) {
      (static_cast<const B&>(b).*calc)(ev, static_cast<CacheValue<T>&>(cell).value);
    };
    caches_.push_back(std::move(d));
    return CacheSlot<T>{static_cast<int>(caches_.size()) - 1};
  }

 private:
  std::string id_;
  std::string type_;
  SampleTime sample_time_;
  std::vector<InputDecl> inputs_;
  std::vector<OutputDecl> outputs_;
  std::vector<StateDecl> states_;
  std::vector<StateDecl> discrete_states_;
  std::vector<ModeDecl> modes_;
  std::vector<ZeroCrossingDecl> zero_crossings_;
  std::vector<CacheDecl> caches_;
};

}  // namespace engine
