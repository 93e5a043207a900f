// linearize() by composition of local Jacobians (engine/analysis/linearize.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "engine/analysis/linearize_internal.h"
#include "engine/infra/lti.h"
#include "engine/model/jacobian.h"
#include "engine/running/failure_report.h"
#include "engine/running/workspace.h"

namespace engine::linearize_detail {

namespace {

/// Sparse rows over the variables z, stored one after another in one pool.
class RowStore {
 public:
  explicit RowStore(int rows) : start_(static_cast<std::size_t>(rows), 0), len_(static_cast<std::size_t>(rows), 0) {}
  std::span<const int> cols(int r) const { return {cols_.data() + start_[r], len_[r]}; }
  std::span<const double> vals(int r) const { return {vals_.data() + start_[r], len_[r]}; }
  void begin(int r) {
    start_[r] = cols_.size();
    len_[r] = 0;
    open_ = r;
  }
  void push(int c, double v) {
    cols_.push_back(c);
    vals_.push_back(v);
    ++len_[open_];
  }
  std::size_t nonzeros() const { return cols_.size(); }

 private:
  std::vector<std::size_t> start_, len_;
  std::vector<int> cols_;
  std::vector<double> vals_;
  int open_ = 0;
};

/// One sparse row being summed: a dense array over z and the columns touched.
class RowAccumulator {
 public:
  explicit RowAccumulator(int n) : value_(static_cast<std::size_t>(n), 0.0), used_(static_cast<std::size_t>(n), 0) {}
  void add(int c, double v) {
    if (!used_[c]) {
      used_[c] = 1;
      touched_.push_back(c);
    }
    value_[c] += v;
  }
  /// The row's nonzero entries into row r of `store`, in column order; then empty again.
  void flush(RowStore& store, int r) {
    std::sort(touched_.begin(), touched_.end());
    store.begin(r);
    for (const int c : touched_) {
      if (value_[c] != 0.0) store.push(c, value_[c]);
      value_[c] = 0.0;
      used_[c] = 0;
    }
    touched_.clear();
  }

 private:
  std::vector<double> value_;
  std::vector<char> used_;
  std::vector<int> touched_;
};

/// Which of a block's results is differentiated.
enum class Result { kOutput, kDerivatives, kDiscrete };

/// One variable of a local Jacobian: the value perturbed, and its row of derivatives
/// with respect to z (a signal's row, or the unit row of a state).
struct Var {
  double* value = nullptr;
  int signal = -1;  ///< >= 0: the signal element whose row this is
  int col = -1;     ///< otherwise: the column of z (a state)
};

class Composer {
 public:
  Composer(const Problem& p, Workspace& ws)
      : p_(p),
        cd_(p.cd),
        tab_(p.cd.tables),
        ws_(ws),
        rs_(ws.rs),
        nx_(tab_.num_x),
        nxd_(p.h > 0.0 ? tab_.num_xd : 0),
        nxs_(p.h > 0.0 ? tab_.num_x : 0),
        col_xd_(nx_ + nxs_),
        col_u_(nx_ + nxs_ + nxd_),
        ncols_(col_u_ + p.nu),
        sig_(tab_.num_signals),
        xdot_(nx_),
        xnext_(nxd_),
        acc_(std::max(ncols_, 1)),
        var_of_signal_(static_cast<std::size_t>(tab_.num_signals), -1) {}

  double error_estimate() const { return err_; }

  void run() {
    rs_.t = p_.t;
    rs_.x = p_.x.data();
    rs_.major = false;
    outputs();
    derivatives();
    if (nxd_ > 0) discrete_updates();
    ws_.run.current_block = -1;
    ++rs_.pass;
  }

  /// The rows of signal elements [offset, offset + n), columns mapped: `merge` folds the
  /// sampled state x(t_k) of a discrete model into x (at a sample instant they are equal).
  void add_signal_row(int signal, double c, bool merge) {
    const auto cols = sig_.cols(signal);
    const auto vals = sig_.vals(signal);
    for (std::size_t i = 0; i < cols.size(); ++i) acc_.add(map(cols[i], merge), c * vals[i]);
  }

  const RowStore& signals() const { return sig_; }
  const RowStore& derivative_rows() const { return xdot_; }
  const RowStore& discrete_rows() const { return xnext_; }
  int col_xd() const { return col_xd_; }
  int col_u() const { return col_u_; }
  int nxs() const { return nxs_; }

 private:
  const Problem& p_;
  const CompiledDiagram& cd_;
  const EvalTables& tab_;
  Workspace& ws_;
  RunState& rs_;
  const int nx_, nxd_, nxs_;
  const int col_xd_, col_u_, ncols_;
  RowStore sig_, xdot_, xnext_;
  RowAccumulator acc_;
  double err_ = 0.0;
  bool merge_ = false;  ///< while composing xd+ rows: sampled x is x
  bool sample_ = false;  ///< while composing a discrete output: x is the sampled x(t_k)

  // Scratch of one local Jacobian (allocated as the largest block needs, reused).
  std::vector<Var> vars_;
  std::vector<int> port_first_;  ///< per input port: its first element in port_var_, -1 none
  std::vector<int> port_var_;    ///< per input element of the ports differentiated: its variable
  std::vector<int> var_of_signal_;  ///< per signal element: its variable now, -1 (kept so)
  Eigen::MatrixXd local_;
  std::vector<double> yp_, ym_, d1_, d2_, d3_;
  std::vector<int> points_;  ///< columns of the input points on the output composed now
  JacobianSink sink_;
  const double h0_ = std::cbrt(std::numeric_limits<double>::epsilon());

  int map(int c, bool merge) const {
    if (merge && c >= nx_ && c < nx_ + nxs_) return c - nx_;
    if (sample_ && c < nx_ && nxs_ > 0) return c + nx_;
    return c;
  }

  bool runs(int b) const {
    if (cd_.groups.empty()) return true;
    const int g = cd_.calc_group[b];
    return g < 0 || ws_.group_active[g] != 0;
  }
  bool active(int b) const {
    if (cd_.groups.empty()) return true;
    const int g = cd_.block_group[b];
    return g < 0 || ws_.group_active[g] != 0;
  }

  /// Evaluate one result of block b into y (size m), at the values the buffers hold now.
  void evaluate(int b, Result r, int output, std::vector<double>& y) {
    const BlockLayout& L = tab_.blocks[b];
    ++rs_.pass;  // a value was perturbed: every cache is stale
    ws_.run.current_block = b;
    const Eval ev(tab_, rs_, b);
    VectorRef out(y.data(), static_cast<Eigen::Index>(y.size()));
    switch (r) {
      case Result::kOutput:
        L.block->outputs()[output].calc(*L.block, ev, out);
        break;
      case Result::kDerivatives:
        L.block->calc_derivatives(ev, out);
        break;
      case Result::kDiscrete:
        std::copy_n(ws_.xd.data() + L.xd_begin, L.xd_size, y.begin());
        L.block->update_discrete(ev, out);
        break;
    }
  }

  /// local_ (m x vars_) = the local Jacobian of one result of block b: declared, or numeric.
  void local_jacobian(int b, Result r, int output, int m) {
    const BlockLayout& L = tab_.blocks[b];
    const Block& blk = *L.block;
    vars_.clear();
    port_var_.clear();
    port_first_.assign(blk.inputs().size(), -1);
    const Feedthrough* ft = r == Result::kOutput ? &blk.outputs()[output].feedthrough : nullptr;
    for (std::size_t pi = 0; pi < blk.inputs().size(); ++pi) {
      const InputPort port{static_cast<int>(pi)};
      if (ft && !ft->contains(port)) continue;  // read later, not now: no derivative
      const int k = L.input_begin + static_cast<int>(pi);
      port_first_[pi] = static_cast<int>(port_var_.size());
      for (int j = 0; j < tab_.input_shape[k].size(); ++j) {
        // Ports that read the same signal share its variable: perturbing the signal moves
        // them all, so the derivative found is their sum, as the chain rule wants.
        const int s = tab_.input_offset[k] + j;
        if (var_of_signal_[s] < 0) {
          var_of_signal_[s] = static_cast<int>(vars_.size());
          vars_.push_back({ws_.signals.data() + s, s, -1});
        }
        port_var_.push_back(var_of_signal_[s]);
      }
    }
    for (const Var& v : vars_) var_of_signal_[v.signal] = -1;
    const int x_first = static_cast<int>(vars_.size());
    for (int k = 0; k < L.x_size; ++k)
      vars_.push_back({const_cast<double*>(p_.x.data()) + L.x_begin + k, -1, L.x_begin + k});
    const int xd_first = static_cast<int>(vars_.size());
    for (int k = 0; k < L.xd_size; ++k)
      vars_.push_back({ws_.xd.data() + L.xd_begin + k, -1,
                       nxd_ > 0 ? col_xd_ + L.xd_begin + k : -1});
    const int n = static_cast<int>(vars_.size());
    local_.setZero(m, n);
    if (n == 0) return;

    sink_.clear();
    ws_.run.current_block = b;
    const Eval ev(tab_, rs_, b);
    const bool declared = r == Result::kOutput      ? blk.output_jacobian(OutputPort{output}, ev, sink_)
                          : r == Result::kDerivatives ? blk.derivative_jacobian(ev, sink_)
                                                      : blk.discrete_jacobian(ev, sink_);
    if (declared) {
      for (const JacobianSink::Entry& e : sink_.entries()) {
        ENGINE_DEMAND(e.row >= 0 && e.row < m);
        int v = -1;
        switch (e.var) {
          case JacobianSink::Var::kInput: {
            ENGINE_DEMAND(e.port >= 0 && e.port < static_cast<int>(port_first_.size()));
            if (port_first_[e.port] < 0) continue;  // not fed through now
            const int k = L.input_begin + e.port;
            ENGINE_DEMAND(e.index >= 0 && e.index < tab_.input_shape[k].size());
            v = port_var_[port_first_[e.port] + e.index];
            break;
          }
          case JacobianSink::Var::kState:
            ENGINE_DEMAND(e.index >= 0 && e.index < L.x_size);
            v = x_first + e.index;
            break;
          case JacobianSink::Var::kDiscreteState:
            ENGINE_DEMAND(e.index >= 0 && e.index < L.xd_size);
            v = xd_first + e.index;
            break;
        }
        local_(e.row, v) += e.value;
      }
      return;
    }
    // Numeric: central differences at h, h/2 and h/4; Richardson on (h, h/2) is the value,
    // its distance to Richardson on (h/2, h/4) the error estimate.
    const std::size_t um = static_cast<std::size_t>(m);
    yp_.resize(um);
    ym_.resize(um);
    d1_.resize(um);
    d2_.resize(um);
    d3_.resize(um);
    const auto central = [&](double* v, double v0, double h, std::vector<double>& d) {
      *v = v0 + h;
      evaluate(b, r, output, yp_);
      *v = v0 - h;
      evaluate(b, r, output, ym_);
      *v = v0;
      const double step = (v0 + h) - (v0 - h);  // the step taken, in floating point
      for (std::size_t i = 0; i < um; ++i) d[i] = (yp_[i] - ym_[i]) / step;
    };
    for (int j = 0; j < n; ++j) {
      double* v = vars_[j].value;
      const double v0 = *v;
      const double h = h0_ * std::max(std::abs(v0), 1.0);
      try {
        central(v, v0, h, d1_);
        central(v, v0, h / 2, d2_);
        central(v, v0, h / 4, d3_);
      } catch (...) {
        *v = v0;
        throw;
      }
      for (int i = 0; i < m; ++i) {
        const double r1 = (4.0 * d2_[i] - d1_[i]) / 3.0, r2 = (4.0 * d3_[i] - d2_[i]) / 3.0;
        local_(i, j) = r1;
        err_ = std::max(err_, std::abs(r1 - r2));
      }
    }
  }

  /// Row r of `store` = sum over variables of local_(i, v) times the variable's row, plus
  /// the unit columns points_[k] + i (the input points on this output).
  void compose_row(int i, RowStore& store, int r) {
    for (int v = 0; v < static_cast<int>(vars_.size()); ++v) {
      const double c = local_(i, v);
      if (c == 0.0) continue;
      const Var& var = vars_[v];
      if (var.signal >= 0) {
        add_signal_row(var.signal, c, merge_);
      } else if (var.col >= 0) {
        acc_.add(map(var.col, merge_), c);
      }
    }
    for (const int first : points_) acc_.add(first + i, 1.0);
    acc_.flush(store, r);
  }

  void outputs() {
    for (const ExecEntry& e : cd_.order) {
      const BlockLayout& L = tab_.blocks[e.block];
      const int k = L.output_begin + e.output;
      const int off = tab_.output_offset[k];
      const int m = tab_.output_shape[k].size();
      // the input points on this output: each adds its du where the output is computed (a
      // constant's too), as the perturbed evaluation of a run would
      points_.clear();
      for (const Point& pt : p_.in)
        if (pt.block == e.block && pt.output == e.output) points_.push_back(col_u_ + pt.first);
      if (e.rate == -2 || !runs(e.block)) {  // constant, or held: no derivative
        if (e.rate != -2) points_.clear();
        for (int i = 0; i < m; ++i) {
          for (const int first : points_) acc_.add(first + i, 1.0);
          acc_.flush(sig_, off + i);
        }
        continue;
      }
      sample_ = e.rate >= 0 && nxs_ > 0;
      local_jacobian(e.block, Result::kOutput, e.output, m);
      for (int i = 0; i < m; ++i) compose_row(i, sig_, off + i);
      sample_ = false;
    }
    points_.clear();
  }

  void derivatives() {
    for (const int b : cd_.state_blocks) {
      const BlockLayout& L = tab_.blocks[b];
      if (!runs(b)) {
        for (int i = 0; i < L.x_size; ++i) acc_.flush(xdot_, L.x_begin + i);
        continue;
      }
      local_jacobian(b, Result::kDerivatives, 0, L.x_size);
      for (int i = 0; i < L.x_size; ++i) compose_row(i, xdot_, L.x_begin + i);
    }
    // the continuous states of a disabled subsystem stay where they are
    for (std::size_t g = 0; g < cd_.groups.size(); ++g)
      if (!ws_.group_active[g])
        for (int i = cd_.groups[g].x_begin; i < cd_.groups[g].x_end; ++i) acc_.flush(xdot_, i);
  }

  void discrete_updates() {
    std::vector<char> updated(tab_.blocks.size(), 0);
    for (const std::vector<int>& blocks : cd_.discrete_blocks)
      for (const int b : blocks) updated[b] = 1;
    merge_ = true;
    for (int b = 0; b < static_cast<int>(tab_.blocks.size()); ++b) {
      const BlockLayout& L = tab_.blocks[b];
      if (L.xd_size == 0) continue;
      if (!updated[b] || !active(b)) {  // held: xd+ = xd
        for (int i = 0; i < L.xd_size; ++i) {
          acc_.add(col_xd_ + L.xd_begin + i, 1.0);
          acc_.flush(xnext_, L.xd_begin + i);
        }
        continue;
      }
      local_jacobian(b, Result::kDiscrete, 0, L.xd_size);
      for (int i = 0; i < L.xd_size; ++i) compose_row(i, xnext_, L.xd_begin + i);
    }
    merge_ = false;
  }
};

using Triplets = std::vector<Eigen::Triplet<double>>;

Eigen::SparseMatrix<double> sparse(int rows, int cols, const Triplets& t) {
  Eigen::SparseMatrix<double> M(rows, cols);
  M.setFromTriplets(t.begin(), t.end());
  return M;
}

/// Columns [from, from + n) of the given rows of `store` as a dense block (rows x n); `merge`
/// adds the columns [merge_from, merge_from + n) too.
Eigen::MatrixXd dense_part(const RowStore& store, const std::vector<int>& rows, int from, int n,
                           int merge_from = -1) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), n);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto cols = store.cols(rows[i]);
    const auto vals = store.vals(rows[i]);
    for (std::size_t k = 0; k < cols.size(); ++k) {
      if (cols[k] >= from && cols[k] < from + n) M(static_cast<Eigen::Index>(i), cols[k] - from) += vals[k];
      if (merge_from >= 0 && cols[k] >= merge_from && cols[k] < merge_from + n)
        M(static_cast<Eigen::Index>(i), cols[k] - merge_from) += vals[k];
    }
  }
  return M;
}

}  // namespace

void compose(const Problem& p, LinearModel& lm) {
  const CompiledDiagram& cd = p.cd;
  const EvalTables& tab = cd.tables;
  Workspace& ws = p.sim.workspace();
  Composer c(p, ws);
  try {
    c.run();
  } catch (const SimulationError&) {
    ws.run.current_block = -1;
    throw;
  } catch (const std::exception& e) {  // a block failed: name it
    const SimulationError err = failure_report(cd, ws.rs, ws.run, nullptr, "", 0, p.t, e.what());
    ws.run.current_block = -1;
    throw err;
  }
  lm.error_estimate = c.error_estimate();

  const int nx = tab.num_x, nu = p.nu, ny = p.ny;
  // y rows: the output points' signal rows
  std::vector<int> y_signal;
  for (const Point& pt : p.out)
    for (int j = 0; j < pt.size; ++j) y_signal.push_back(pt.offset + j);

  if (p.h <= 0.0) {  // continuous: read A, B, C, D off the rows
    Triplets a, b, cc, d;
    const RowStore& xr = c.derivative_rows();
    for (int i = 0; i < nx; ++i) {
      const auto cols = xr.cols(i);
      const auto vals = xr.vals(i);
      for (std::size_t k = 0; k < cols.size(); ++k)
        (cols[k] < nx ? a : b).emplace_back(i, cols[k] < nx ? cols[k] : cols[k] - c.col_u(), vals[k]);
    }
    for (int i = 0; i < ny; ++i) {
      const auto cols = c.signals().cols(y_signal[i]);
      const auto vals = c.signals().vals(y_signal[i]);
      for (std::size_t k = 0; k < cols.size(); ++k)
        (cols[k] < nx ? cc : d).emplace_back(i, cols[k] < nx ? cols[k] : cols[k] - c.col_u(), vals[k]);
    }
    lm.A = sparse(nx, nx, a);
    lm.B = sparse(nx, nu, b);
    lm.C = sparse(ny, nx, cc);
    lm.D = sparse(ny, nu, d);
    lm.state_names = cd.state_names;
    lm.x = Eigen::Map<const Eigen::VectorXd>(p.x.data(), nx);
    return;
  }

  // Discrete model of one period H: state [x; xd]. Over [t_k, t_k + H) the continuous part
  // sees x' = Ax x + Axs x(t_k) + Axd xd[k] + Bu u[k] (discrete outputs and inputs held), so
  // x(t_k + H) = Phi x_k + Gamma (Axs x_k + Axd xd_k + Bu u_k), with
  // [[Phi, Gamma M], [0, I]] = expm([[Ax, M], [0, 0]] H).
  const int nxd = tab.num_xd, nxs = c.nxs();
  const int n = nx + nxd;
  std::vector<int> xrows(static_cast<std::size_t>(nx)), drows(static_cast<std::size_t>(nxd));
  for (int i = 0; i < nx; ++i) xrows[i] = i;
  for (int i = 0; i < nxd; ++i) drows[i] = i;
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Zero(n, n), Bd = Eigen::MatrixXd::Zero(n, nu);
  if (nx > 0) {
    const Eigen::MatrixXd Ax = dense_part(c.derivative_rows(), xrows, 0, nx);
    Eigen::MatrixXd M(nx, nxs + nxd + nu);
    M.leftCols(nxs) = dense_part(c.derivative_rows(), xrows, nx, nxs);
    M.middleCols(nxs, nxd) = dense_part(c.derivative_rows(), xrows, c.col_xd(), nxd);
    M.rightCols(nu) = dense_part(c.derivative_rows(), xrows, c.col_u(), nu);
    const lti::Discrete z = lti::c2d_zoh(Ax, M, p.h);
    Ad.topLeftCorner(nx, nx) = z.A;
    if (nxs > 0) Ad.topLeftCorner(nx, nx) += z.B.leftCols(nxs);
    Ad.topRightCorner(nx, nxd) = z.B.middleCols(nxs, nxd);
    Bd.topRows(nx) = z.B.rightCols(nu);
  }
  if (nxd > 0) {  // xd+ rows: x and x(t_k) already folded together
    Ad.bottomLeftCorner(nxd, nx) = dense_part(c.discrete_rows(), drows, 0, nx);
    Ad.bottomRightCorner(nxd, nxd) = dense_part(c.discrete_rows(), drows, c.col_xd(), nxd);
    Bd.bottomRows(nxd) = dense_part(c.discrete_rows(), drows, c.col_u(), nu);
  }
  Eigen::MatrixXd Cd(ny, n);
  Cd.leftCols(nx) = dense_part(c.signals(), y_signal, 0, nx, nxs > 0 ? nx : -1);
  Cd.rightCols(nxd) = dense_part(c.signals(), y_signal, c.col_xd(), nxd);
  const Eigen::MatrixXd Dd = dense_part(c.signals(), y_signal, c.col_u(), nu);
  lm.A = Ad.sparseView();
  lm.B = Bd.sparseView();
  lm.C = Cd.sparseView();
  lm.D = Dd.sparseView();
  lm.sample_time = p.h;
  lm.state_names = cd.state_names;
  for (const BlockLayout& L : tab.blocks) {  // discrete states, named as the continuous ones
    int slot = L.discrete_slot_begin;
    for (const Block::StateDecl& s : L.block->discrete_states()) {
      const int size = tab.slot_size[slot++];
      for (int j = 0; j < size; ++j)
        lm.state_names.push_back(L.id + "." + s.name + (size > 1 ? "[" + std::to_string(j + 1) + "]" : ""));
    }
  }
  lm.x.resize(n);
  for (int i = 0; i < nx; ++i) lm.x[i] = p.x[i];
  for (int i = 0; i < nxd; ++i) lm.x[nx + i] = ws.xd[i];
}

}  // namespace engine::linearize_detail
