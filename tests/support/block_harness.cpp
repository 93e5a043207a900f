#include "tests/support/block_harness.h"

#include <stdexcept>

#include "engine/compiling/layout.h"
#include "engine/running/workspace.h"

namespace tests {

using engine::Shape;

struct BlockHarness::Impl {
  const engine::Block& block;
  std::vector<Eigen::MatrixXd> input_values;
  std::vector<bool> input_set;
  bool dirty = true;

  engine::EvalTables tab;
  engine::RunState rs;
  std::vector<double> signals, x, xd, mem;
  std::vector<int> fired;
  bool rate_hit[1] = {false};
  bool state_reset = false;
  engine::BlockStorage storage;  // the block's scratch and caches, as in a workspace

  explicit Impl(const engine::Block& b) : block(b) {
    input_values.resize(b.inputs().size());
    input_set.assign(b.inputs().size(), false);
  }

  void relayout() {
    if (!dirty) return;
    const int ni = static_cast<int>(block.inputs().size());
    const int no = static_cast<int>(block.outputs().size());
    std::vector<Shape> in(ni), out(no);
    for (int k = 0; k < ni; ++k) {
      in[k] = input_set[k] ? Shape::matrix(static_cast<int>(input_values[k].rows()),
                                           static_cast<int>(input_values[k].cols()))
                           : block.inputs()[k].shape;
      if (!input_set[k] && !in[k].known()) in[k] = Shape::scalar();  // unset inherited: scalar 0
    }
    for (int k = 0; k < no; ++k) out[k] = block.outputs()[k].shape;
    std::vector<std::string> errors;
    for (int final_pass = 0; final_pass < 2; ++final_pass) {
      for (int iter = 0; iter < 20; ++iter) {
        engine::SizeContext ctx(block, in, out, final_pass == 1);
        block.infer_sizes(ctx);
        if (final_pass == 1 && !ctx.changed()) errors = ctx.errors();
        if (!ctx.changed()) break;
      }
    }
    for (int k = 0; k < no; ++k)
      if (!out[k].known()) errors.push_back("cannot infer the size of output '" +
                                            block.outputs()[k].name + "'");
    for (int k = 0; k < ni; ++k) {
      const Shape declared = block.inputs()[k].shape;
      if (input_set[k] && declared.known() && !(declared == in[k]))
        errors.push_back("input '" + block.inputs()[k].name + "' expects size " +
                         declared.str() + ", got " + in[k].str());
    }
    if (!errors.empty()) {
      std::string m = "BlockHarness: block '" + block.id() + "' (" + block.type() + "):";
      for (const auto& e : errors) m += "\n  " + e;
      throw std::runtime_error(m);
    }
    tab = engine::EvalTables{};
    tab.blocks.resize(1);
    engine::BlockLayout& L = tab.blocks[0];
    L.block = &block;
    L.id = block.id();
    L.rate = block.sample_time().is_discrete() ? 0 : -1;
    int offset = 0;
    for (int k = 0; k < ni; ++k) {
      tab.input_offset.push_back(offset);
      tab.input_shape.push_back(in[k]);
      offset += in[k].size();
    }
    for (int k = 0; k < no; ++k) {
      tab.output_offset.push_back(offset);
      tab.output_shape.push_back(out[k]);
      offset += out[k].size();
    }
    tab.num_signals = offset;
    engine::detail::InitialValues init;
    errors.clear();
    engine::detail::place_slots(tab, L, block, in, out, block.id(), init, errors);
    if (!errors.empty()) throw std::runtime_error("BlockHarness: " + errors.front());
    tab.num_x = static_cast<int>(init.x.size());
    tab.num_xd = static_cast<int>(init.xd.size());
    tab.num_mem = static_cast<int>(init.mem.size());
    signals.assign(offset, 0.0);
    x = init.x;
    xd = init.xd;
    mem = init.mem;
    fired.assign(tab.num_g, 0);
    for (int k = 0; k < ni; ++k) {
      if (!input_set[k]) continue;
      const Eigen::MatrixXd& v = input_values[k];
      std::copy(v.data(), v.data() + v.size(), signals.begin() + tab.input_offset[k]);
    }
    storage.build(tab);
    dirty = false;
    bind();
  }

  void bind() {
    rs.signals = signals.data();
    rs.x = x.data();
    rs.xd = xd.data();
    rs.mem = mem.data();
    rs.g_fired = fired.data();
    rs.rate_hit = rate_hit;
    storage.bind(rs);
  }

  void eval_outputs() {
    relayout();
    ++rs.pass;  // inputs, t or states may have been set: caches are stale
    engine::Eval ev(tab, rs, 0);
    for (std::size_t k = 0; k < block.outputs().size(); ++k) {
      block.outputs()[k].calc(block, ev,
                              engine::VectorRef(signals.data() + tab.output_offset[k],
                                                tab.output_shape[k].size()));
    }
  }

  int output(const std::string& name) const {
    const int k = block.output_index(name);
    if (k < 0) throw std::out_of_range("block '" + block.id() + "' has no output '" + name + "'");
    return k;
  }
  int input(const std::string& name) const {
    const int k = block.input_index(name);
    if (k < 0) throw std::out_of_range("block '" + block.id() + "' has no input '" + name + "'");
    return k;
  }
};

BlockHarness::BlockHarness(const engine::Block& block) : impl_(std::make_unique<Impl>(block)) {}
BlockHarness::~BlockHarness() = default;

BlockHarness& BlockHarness::set(const std::string& input, double value) {
  return set(input, Eigen::MatrixXd::Constant(1, 1, value));
}

BlockHarness& BlockHarness::set(const std::string& input, std::initializer_list<double> values) {
  Eigen::MatrixXd v(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index i = 0;
  for (double d : values) v(i++, 0) = d;
  return set(input, v);
}

BlockHarness& BlockHarness::set(const std::string& input, const Eigen::MatrixXd& value) {
  Impl& m = *impl_;
  const int k = m.input(input);
  const bool same_shape = m.input_set[k] && m.input_values[k].rows() == value.rows() &&
                          m.input_values[k].cols() == value.cols();
  m.input_values[k] = value;
  m.input_set[k] = true;
  if (!same_shape) {
    m.dirty = true;
  } else if (!m.dirty) {
    std::copy(value.data(), value.data() + value.size(),
              m.signals.begin() + m.tab.input_offset[k]);
  }
  return *this;
}

BlockHarness& BlockHarness::set_time(double t) {
  impl_->rs.t = t;
  return *this;
}

BlockHarness& BlockHarness::set_states(const Eigen::VectorXd& x) {
  impl_->relayout();
  if (x.size() != static_cast<Eigen::Index>(impl_->x.size()))
    throw std::invalid_argument("set_states: block has " + std::to_string(impl_->x.size()) +
                                " states, got " + std::to_string(x.size()));
  std::copy(x.data(), x.data() + x.size(), impl_->x.begin());
  return *this;
}

BlockHarness& BlockHarness::set_discrete_states(const Eigen::VectorXd& xd) {
  impl_->relayout();
  if (xd.size() != static_cast<Eigen::Index>(impl_->xd.size()))
    throw std::invalid_argument("set_discrete_states: wrong size");
  std::copy(xd.data(), xd.data() + xd.size(), impl_->xd.begin());
  return *this;
}

BlockHarness& BlockHarness::set_memory(const Eigen::VectorXd& mem) {
  impl_->relayout();
  if (mem.size() != static_cast<Eigen::Index>(impl_->mem.size()))
    throw std::invalid_argument("set_memory: wrong size");
  std::copy(mem.data(), mem.data() + mem.size(), impl_->mem.begin());
  return *this;
}

BlockHarness& BlockHarness::set_sample_hit(bool hit) {
  impl_->rate_hit[0] = hit;
  return *this;
}

Eigen::VectorXd BlockHarness::eval(const std::string& output) {
  Impl& m = *impl_;
  m.eval_outputs();
  const int k = m.output(output);
  return Eigen::Map<const Eigen::VectorXd>(m.signals.data() + m.tab.output_offset[k],
                                           m.tab.output_shape[k].size());
}

long BlockHarness::cache_fills() const {
  return impl_->storage.cache_fills();
}

Shape BlockHarness::output_shape(const std::string& output) {
  impl_->relayout();
  return impl_->tab.output_shape[impl_->output(output)];
}

Eigen::VectorXd BlockHarness::derivatives() {
  Impl& m = *impl_;
  m.eval_outputs();
  Eigen::VectorXd xdot = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.x.size()));
  engine::Eval ev(m.tab, m.rs, 0);
  m.block.calc_derivatives(ev, engine::VectorRef(xdot.data(), xdot.size()));
  return xdot;
}

Eigen::VectorXd BlockHarness::update_discrete() {
  Impl& m = *impl_;
  m.eval_outputs();
  engine::Eval ev(m.tab, m.rs, 0);
  m.block.update_discrete(ev, engine::VectorRef(m.xd.data(), static_cast<Eigen::Index>(m.xd.size())));
  return discrete_states();
}

Eigen::VectorXd BlockHarness::zero_crossings() {
  Impl& m = *impl_;
  m.eval_outputs();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m.tab.num_g);
  engine::Eval ev(m.tab, m.rs, 0);
  m.block.calc_zero_crossings(ev, engine::VectorRef(g.data(), g.size()));
  return g;
}

bool BlockHarness::major_step(const std::vector<int>& fired) {
  Impl& m = *impl_;
  m.eval_outputs();
  if (!fired.empty() && fired.size() != m.fired.size())
    throw std::invalid_argument("major_step: " + std::to_string(m.fired.size()) +
                                " zero-crossing elements, got " + std::to_string(fired.size()));
  std::fill(m.fired.begin(), m.fired.end(), 0);
  std::copy(fired.begin(), fired.end(), m.fired.begin());
  m.rs.major = true;
  engine::Eval ev(m.tab, m.rs, 0);
  engine::MajorStep ms(m.tab, m.rs, m.x.data(), 0);
  const bool changed = m.block.update_major(ev, ms);
  m.state_reset = m.state_reset || ms.state_reset();
  m.rs.major = false;
  std::fill(m.fired.begin(), m.fired.end(), 0);
  return changed;
}

void BlockHarness::settle(const std::vector<int>& fired) {
  // Like the engine: the directions hold for every call within one major step.
  bool changed = major_step(fired);
  for (int i = 0; changed && i < 10; ++i) changed = major_step(fired);
  impl_->eval_outputs();
}

Eigen::VectorXd BlockHarness::states() const {
  impl_->relayout();  // lays the block out if nothing has yet
  return Eigen::Map<const Eigen::VectorXd>(impl_->x.data(),
                                           static_cast<Eigen::Index>(impl_->x.size()));
}
Eigen::VectorXd BlockHarness::discrete_states() const {
  impl_->relayout();  // lays the block out if nothing has yet
  return Eigen::Map<const Eigen::VectorXd>(impl_->xd.data(),
                                           static_cast<Eigen::Index>(impl_->xd.size()));
}
Eigen::VectorXd BlockHarness::memory() const {
  impl_->relayout();  // lays the block out if nothing has yet
  return Eigen::Map<const Eigen::VectorXd>(impl_->mem.data(),
                                           static_cast<Eigen::Index>(impl_->mem.size()));
}

const engine::BlockScratch* BlockHarness::scratch() {
  impl_->relayout();
  return impl_->rs.scratch ? impl_->rs.scratch[0] : nullptr;
}

bool BlockHarness::take_state_reset() {
  const bool r = impl_->state_reset;
  impl_->state_reset = false;
  return r;
}

bool BlockHarness::output_jacobian(const std::string& output, engine::JacobianSink& J) {
  Impl& m = *impl_;
  m.eval_outputs();
  J.clear();
  engine::Eval ev(m.tab, m.rs, 0);
  return m.block.output_jacobian(engine::OutputPort{m.output(output)}, ev, J);
}

bool BlockHarness::derivative_jacobian(engine::JacobianSink& J) {
  Impl& m = *impl_;
  m.eval_outputs();
  J.clear();
  engine::Eval ev(m.tab, m.rs, 0);
  return m.block.derivative_jacobian(ev, J);
}

bool BlockHarness::discrete_jacobian(engine::JacobianSink& J) {
  Impl& m = *impl_;
  m.eval_outputs();
  J.clear();
  engine::Eval ev(m.tab, m.rs, 0);
  return m.block.discrete_jacobian(ev, J);
}

std::string BlockHarness::nondifferentiable() {
  Impl& m = *impl_;
  m.eval_outputs();
  engine::Eval ev(m.tab, m.rs, 0);
  return m.block.nondifferentiable(ev);
}

std::vector<std::string> BlockHarness::input_names() const {
  std::vector<std::string> v;
  for (const auto& i : impl_->block.inputs()) v.push_back(i.name);
  return v;
}

std::vector<std::string> BlockHarness::output_names() const {
  std::vector<std::string> v;
  for (const auto& o : impl_->block.outputs()) v.push_back(o.name);
  return v;
}

bool BlockHarness::feeds_through(const std::string& input, const std::string& output) const {
  const int i = impl_->input(input);
  const int o = impl_->output(output);
  return impl_->block.outputs()[o].feedthrough.contains(engine::InputPort{i});
}

}  // namespace tests
