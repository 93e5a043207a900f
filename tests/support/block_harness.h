#pragma once
/// BlockHarness: evaluates one block with fixed inputs, no diagram.
///
///   blocks::Gain g("g", 2.0);
///   tests::BlockHarness h(g);
///   h.set("in", {1.0, 2.0});                 // input shapes come from the values set
///   CHECK_NEAR(h.eval("out"), Eigen::Vector2d(2, 4), tests::kRoundoff);
///
/// Shapes are inferred with the block's own infer_sizes() from the inputs set (an input never
/// set keeps its declared shape and is zero). Changing an input's shape re-lays the block out
/// and resets states to their initial values. Continuous states, discrete states and memory
/// start at the block's declared initial values and can be overwritten.

#include <Eigen/Core>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"

namespace tests {

class BlockHarness {
 public:
  explicit BlockHarness(const engine::Block& block);
  ~BlockHarness();

  BlockHarness& set(const std::string& input, double value);
  BlockHarness& set(const std::string& input, std::initializer_list<double> values);
  /// Any shape: an n x 1 value is an n-vector, r x c a matrix.
  BlockHarness& set(const std::string& input, const Eigen::MatrixXd& value);
  BlockHarness& set_time(double t);
  BlockHarness& set_states(const Eigen::VectorXd& x);           ///< all continuous states
  BlockHarness& set_discrete_states(const Eigen::VectorXd& xd); ///< all discrete states
  BlockHarness& set_memory(const Eigen::VectorXd& mem);         ///< all memory ("modes")
  /// Mark this as a sample hit of the block's rate (affects Eval::sample_hit()).
  BlockHarness& set_sample_hit(bool hit);

  /// Output value (evaluates every output of the block in declaration order first).
  Eigen::VectorXd eval(const std::string& output);
  double eval_scalar(const std::string& output) { return eval(output)[0]; }
  engine::Shape output_shape(const std::string& output);
  /// How many times the block's caches (Block::declare_cache) have been computed so far.
  long cache_fills() const;
  Eigen::VectorXd derivatives();
  /// The discrete states after one update (the harness keeps them).
  Eigen::VectorXd update_discrete();
  Eigen::VectorXd zero_crossings();
  /// Run update_major once with the given zero-crossing directions (+1, -1, 0 per element of
  /// all zero-crossing slots; empty means none fired). Returns what the block returned.
  bool major_step(const std::vector<int>& fired = {});
  /// Repeat output evaluation + update_major until the block reports no change (max 10), with
  /// the same zero-crossing directions at every call (as the engine does within a major step).
  void settle(const std::vector<int>& fired = {});

  Eigen::VectorXd states() const;
  Eigen::VectorXd discrete_states() const;
  Eigen::VectorXd memory() const;
  /// The block's scratch (Block::make_scratch; null when it makes none), for tests that look
  /// at what a block keeps between steps.
  const engine::BlockScratch* scratch();
  /// True if update_major reset a continuous state since the last call to this function.
  bool take_state_reset();

  /// The block's declared local Jacobians at the current point (Block::output_jacobian,
  /// derivative_jacobian, discrete_jacobian; outputs are evaluated first): false when the
  /// block declares none. `J` is cleared first.
  bool output_jacobian(const std::string& output, engine::JacobianSink& J);
  bool derivative_jacobian(engine::JacobianSink& J);
  bool discrete_jacobian(engine::JacobianSink& J);
  /// Block::nondifferentiable at the current point.
  std::string nondifferentiable();

  std::vector<std::string> input_names() const;
  std::vector<std::string> output_names() const;
  /// Declared feedthrough of `input` to `output`.
  bool feeds_through(const std::string& input, const std::string& output) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tests
