#include "solvers/cvode_solver.h"
#include "solvers/system_check.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <dlfcn.h>

namespace solvers {
namespace {

// SUNDIALS's KLU solver and sparse matrix are loaded on the first linear_solver="klu" run, not
// linked: they and SuiteSparse are 7 shared objects (~1 ms of every process's start-up) that a
// dense or band run never uses. Loaded once per process, never unloaded; no run state.
struct KluLibrary {
  SUNMatrix (*sparse_matrix)(sunindextype, sunindextype, sunindextype, int, SUNContext) = nullptr;
  SUNLinearSolver (*klu)(N_Vector, SUNMatrix, SUNContext) = nullptr;
  std::string error;
};

KluLibrary load_klu_library() {
  KluLibrary k;
  // SUNLinSol_KLU's library needs the sparse matrix's: one handle finds both functions.
  void* h = dlopen(BLOCKSIM_SUNLINSOLKLU_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (h) {
    k.sparse_matrix = reinterpret_cast<decltype(k.sparse_matrix)>(dlsym(h, "SUNSparseMatrix"));
    k.klu = reinterpret_cast<decltype(k.klu)>(dlsym(h, "SUNLinSol_KLU"));
  }
  if (!k.sparse_matrix || !k.klu) {
    const char* why = dlerror();
    k.error = std::string("linear_solver klu: cannot load SUNDIALS's KLU solver (") +
              (why ? why : BLOCKSIM_SUNLINSOLKLU_SONAME) +
              "; Debian: libsundials-dev, libsuitesparse-dev)";
    k.sparse_matrix = nullptr;
    k.klu = nullptr;
  }
  return k;
}

const KluLibrary& klu_library() {
  static const KluLibrary k = load_klu_library();  // thread-safe initialisation
  return k;
}

// Shortest decimal form that reads back to the same double ("3.2175", not "3.217500").
std::string format_time(double t) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), t);
  return std::string(buf, res.ptr);
}

// CVODE's error handler: silent. CVODE's messages would go to stderr; the engine alone reports
// errors, from the flag that every call returns.
void ignore_cvode_error(int /*error_code*/, const char* /*module*/, const char* /*function*/,
                        char* /*msg*/, void* /*eh_data*/) {}

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
constexpr double kMinStepUlps = 10.0;  // hmin = kMinStepUlps * eps * |t|
// Finite-difference Jacobian, as cvLsDenseDQJac: CVODE's unit roundoff (UNIT_ROUNDOFF), its
// square root, and the multiplier of the smallest increment (MIN_INC_MULT in cvode_ls.c).
constexpr double kUround = kEpsilon;
const double kSqrtUround = std::sqrt(kUround);
constexpr double kMinIncMult = 1000.0;

struct FreeDeleter {
  void operator()(char* p) const { std::free(p); }
};

// Replaces SUNLinSolInitialize_KLU, which CVODE calls on the first step after every
// CVodeReInit and which forces a new symbolic analysis and factorisation (both allocate). The
// matrix pattern never changes during a run, so a factorisation that exists is kept and the next
// setup refactors numerically (SUNLinSolSetup_KLU still refactors with pivoting when the
// condition estimate is poor).
int klu_keep_initialize(SUNLinearSolver S) {
  auto* c = static_cast<SUNLinearSolverContent_KLU>(S->content);
  c->first_factorize = (c->symbolic == nullptr || c->numeric == nullptr) ? 1 : 0;
  c->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

}  // namespace

void CvodeSolver::ContextDeleter::operator()(SUNContext ctx) const {
  SUNContext_Free(&ctx);
}
void CvodeSolver::VectorDeleter::operator()(N_Vector v) const {
  N_VDestroy(v);
}
void CvodeSolver::MatrixDeleter::operator()(SUNMatrix m) const {
  SUNMatDestroy(m);
}
void CvodeSolver::LinearSolverDeleter::operator()(SUNLinearSolver ls) const {
  SUNLinSolFree(ls);
}
void CvodeSolver::CvodeDeleter::operator()(void* mem) const {
  CVodeFree(&mem);
}

CvodeSolver::CvodeSolver(Method method, const SolverSettings& settings)
    : method_(method), settings_(settings) {
  const std::string who = "solver '" + name() + "': ";
  // `!(x > 0)` also rejects NaN.
  if (!(settings.rtol > 0.0)) {
    throw std::invalid_argument(who + "relative tolerance rtol must be > 0, got " +
                                format_time(settings.rtol));
  }
  if (!(settings.atol > 0.0)) {
    throw std::invalid_argument(who + "absolute tolerance atol must be > 0, got " +
                                format_time(settings.atol));
  }
  if (!(settings.max_step >= 0.0)) {
    throw std::invalid_argument(who + "max_step must be >= 0 (0 = unlimited), got " +
                                format_time(settings.max_step));
  }
  if (settings.max_num_steps <= 0) {
    throw std::invalid_argument(who + "max_num_steps must be > 0, got " +
                                std::to_string(settings.max_num_steps));
  }
  if (settings.restart == "always") {
    restart_ = Restart::kAlways;
  } else if (settings.restart == "reuse") {
    restart_ = Restart::kReuse;
  } else if (settings.restart == "auto") {
    restart_ = Restart::kAuto;
  } else {
    throw std::invalid_argument(who + "unknown restart policy '" + settings.restart +
                                "' (known: always, reuse, auto)");
  }
  const auto& lin = linear_solver_names();
  if (std::find(lin.begin(), lin.end(), settings.linear_solver) == lin.end()) {
    throw std::invalid_argument(who + "unknown linear solver '" + settings.linear_solver +
                                "' (known: auto, dense, klu, band)");
  }
}

CvodeSolver::~CvodeSolver() = default;

std::string CvodeSolver::name() const {
  return method_ == Method::kBdf ? "cvode-bdf" : "cvode-adams";
}

void CvodeSolver::check(int flag, const char* call, FlagKind kind) const {
  if (flag >= 0)
    return;
  double t = t_;
  if (ready_)
    CVodeGetCurrentTime(mem_.get(), &t);  // the time CVODE reached
  const std::unique_ptr<char, FreeDeleter> raw(
      kind == FlagKind::kCvode ? CVodeGetReturnFlagName(flag) : CVodeGetLinReturnFlagName(flag));
  std::string flag_name = raw ? raw.get() : "UNKNOWN_FLAG";
  std::string message = std::string(call) + " failed at t = " + format_time(t) +
                        " s: " + flag_name + " (" + std::to_string(flag) + ")";
  throw SolverError(std::move(flag_name), flag, t, message);
}

// The vectors CVODE hands to the callbacks are y_ and its clones, all serial: their data is read
// from the content directly (NV_DATA_S) instead of through the N_Vector's operation table, two
// calls fewer on every right-hand side.
int CvodeSolver::rhs_trampoline(double t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* self = static_cast<CvodeSolver*>(user_data);
  try {
    return self->system_->rhs(t, NV_DATA_S(y), NV_DATA_S(ydot));
  } catch (...) {
    if (!self->pending_)
      self->pending_ = std::current_exception();
    return kCallbackFatal;
  }
}

int CvodeSolver::root_trampoline(double t, N_Vector y, double* gout, void* user_data) {
  auto* self = static_cast<CvodeSolver*>(user_data);
  try {
    return self->system_->roots(t, NV_DATA_S(y), gout);
  } catch (...) {
    if (!self->pending_)
      self->pending_ = std::current_exception();
    return kCallbackFatal;
  }
}

int CvodeSolver::jac_trampoline(double t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user_data,
                                N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  auto* self = static_cast<CvodeSolver*>(user_data);
  if (self->reuse_next_) {
    // The first request after a reinitialization (restart = reuse or auto): the last Jacobian,
    // if recent enough. CVODE asks again when Newton fails with it, and then gets a fresh one.
    self->reuse_next_ = false;
    if (self->saved_valid_ && self->total_steps() - self->jac_step_ <= kMaxJacAgeSteps &&
        SUNMatCopy(self->saved_jac_.get(), jac) == SUNMAT_SUCCESS) {
      ++self->jac_reuses_live_;
      return 0;
    }
  }
  const int flag = self->lin_ == LinearSolver::kDense ? self->dense_jacobian(t, y, fy, jac)
                                                      : self->coloured_jacobian(t, y, fy, jac);
  if (flag != 0)
    return flag;
  if (self->saved_jac_) {
    self->saved_valid_ = SUNMatCopy(jac, self->saved_jac_.get()) == SUNMAT_SUCCESS;
    self->jac_step_ = self->total_steps();
  }
  return 0;
}

int CvodeSolver::dense_jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix jac) {
  // Operation for operation cvLsDenseDQJac of SUNDIALS 6.4.1 (without its constraint handling,
  // as no constraints are set), on work vectors allocated in initialize(). Nothing here throws:
  // rhs runs in rhs_trampoline, which stores an exception and returns kCallbackFatal.
  void* mem = mem_.get();
  N_Vector ewt = jac_ewt_.get();
  double h = 0.0;
  // Cannot fail with a valid CVODE memory. CVodeGetCurrentStep is the step being attempted
  // (CVODE sets it whenever it changes h), i.e. cv_h, which cvLsDenseDQJac uses.
  if (CVodeGetErrWeights(mem, ewt) != CV_SUCCESS || CVodeGetCurrentStep(mem, &h) != CV_SUCCESS)
    return kCallbackFatal;

  const sunindextype n = SM_COLUMNS_D(jac);
  const double fnorm = N_VWrmsNorm(fy, ewt);
  const double min_inc =
      fnorm != 0.0 ? kMinIncMult * std::abs(h) * kUround * static_cast<double>(n) * fnorm : 1.0;

  N_Vector y_pert = jac_y_.get();
  N_Vector f_pert = jac_f_.get();
  N_VScale(1.0, y, y_pert);  // copy: CVODE's y is left untouched
  double* yp = N_VGetArrayPointer(y_pert);
  const double* w = N_VGetArrayPointer(ewt);
  const double* f0 = N_VGetArrayPointer(fy);
  const double* f1 = N_VGetArrayPointer(f_pert);
  for (sunindextype j = 0; j < n; ++j) {
    const double yj = yp[j];
    const double a = kSqrtUround * std::abs(yj);
    const double b = min_inc / w[j];
    const double inc = a > b ? a : b;  // SUNMAX, also for NaN
    yp[j] += inc;
    ++jac_rhs_evals_;
    const int flag = rhs_trampoline(t, y_pert, f_pert, this);
    if (flag != kCallbackOk)
      return flag;
    yp[j] = yj;
    // cvLsDenseDQJac's N_VLinearSum(1/inc, f1, -1/inc, f0, column) computes 1/inc * (f1 - f0).
    const double inc_inv = 1.0 / inc;
    double* col = SM_COLUMN_D(jac, j);
    for (sunindextype i = 0; i < n; ++i) col[i] = inc_inv * (f1[i] - f0[i]);
  }
  return 0;
}

int CvodeSolver::coloured_jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix jac) {
  // The increments of dense_jacobian; one rhs call per colour.
  void* mem = mem_.get();
  N_Vector ewt = jac_ewt_.get();
  double h = 0.0;
  if (CVodeGetErrWeights(mem, ewt) != CV_SUCCESS || CVodeGetCurrentStep(mem, &h) != CV_SUCCESS)
    return kCallbackFatal;
  const auto n = static_cast<sunindextype>(system_->num_states);
  const double fnorm = N_VWrmsNorm(fy, ewt);
  const double min_inc =
      fnorm != 0.0 ? kMinIncMult * std::abs(h) * kUround * static_cast<double>(n) * fnorm : 1.0;
  N_Vector y_pert = jac_y_.get();
  N_Vector f_pert = jac_f_.get();
  N_VScale(1.0, y, y_pert);
  double* yp = N_VGetArrayPointer(y_pert);
  const double* y0 = N_VGetArrayPointer(y);
  const double* w = N_VGetArrayPointer(ewt);
  const double* f0 = N_VGetArrayPointer(fy);
  const double* f1 = N_VGetArrayPointer(f_pert);
  for (sunindextype j = 0; j < n; ++j) {
    const double a = kSqrtUround * std::abs(y0[j]);
    const double b = min_inc / w[j];
    inc_[j] = a > b ? a : b;
  }
  const bool sparse = lin_ == LinearSolver::kKlu;
  if (sparse) {
    // CVODE zeroes the whole matrix, pattern included, before asking for a Jacobian.
    std::copy(pat_colptr_.begin(), pat_colptr_.end(), SM_INDEXPTRS_S(jac));
    std::copy(pat_rows_.begin(), pat_rows_.end(), SM_INDEXVALS_S(jac));
  }
  double* data = sparse ? SM_DATA_S(jac) : nullptr;
  for (int c = 0; c < num_colours_; ++c) {
    for (int k = colour_ptr_[c]; k < colour_ptr_[c + 1]; ++k) {
      const int j = colour_cols_[k];
      yp[j] += inc_[j];
    }
    ++jac_rhs_evals_;
    const int flag = rhs_trampoline(t, y_pert, f_pert, this);
    if (flag != kCallbackOk)
      return flag;
    for (int k = colour_ptr_[c]; k < colour_ptr_[c + 1]; ++k) {
      const int j = colour_cols_[k];
      yp[j] = y0[j];
      const double inc_inv = 1.0 / inc_[j];
      if (sparse) {
        for (sunindextype p = pat_colptr_[j]; p < pat_colptr_[j + 1]; ++p)
          data[p] = inc_inv * (f1[pat_rows_[p]] - f0[pat_rows_[p]]);
      } else {
        double* col = SM_COLUMN_B(jac, j);
        for (sunindextype p = pat_colptr_[j]; p < pat_colptr_[j + 1]; ++p) {
          const sunindextype i = pat_rows_[p];
          SM_COLUMN_ELEMENT_B(col, i, j) = inc_inv * (f1[i] - f0[i]);
        }
      }
    }
  }
  return 0;
}

void CvodeSolver::setup_pattern() {
  const int n = system_->num_states;
  const auto& cp = system_->jac_colptr;
  const auto& rows = system_->jac_rows;
  const std::string who = "solver '" + name() + "': ";
  const bool has_pattern = !cp.empty();
  if (has_pattern) {
    if (cp.size() != static_cast<std::size_t>(n) + 1 || cp.front() != 0 ||
        cp.back() != static_cast<int>(rows.size())) {
      throw std::invalid_argument(who + "Jacobian pattern: jac_colptr must have num_states + 1 = " +
                                  std::to_string(n + 1) + " entries from 0 to jac_rows.size()");
    }
    for (int j = 0; j < n; ++j) {
      if (cp[j + 1] < cp[j])
        throw std::invalid_argument(who + "Jacobian pattern: jac_colptr decreases");
    }
    for (int i : rows) {
      if (i < 0 || i >= n) {
        throw std::invalid_argument(who + "Jacobian pattern: row " + std::to_string(i) +
                                    " outside 0.." + std::to_string(n - 1));
      }
    }
  }
  const std::string& want = settings_.linear_solver;
  if ((want == "klu" || want == "band") && !has_pattern) {
    throw std::invalid_argument(who + "linear solver '" + want +
                                "' needs the Jacobian's sparsity pattern (OdeSystem::jac_colptr)");
  }
  lin_ = LinearSolver::kDense;
  num_colours_ = n;
  pat_colptr_.clear();
  pat_rows_.clear();
  colour_ptr_.clear();
  colour_cols_.clear();
  if (want == "dense" || !has_pattern || (want == "auto" && n < kSparseCrossover))
    return;

  // Matrix pattern: the system's, plus the diagonal, rows sorted and unique per column.
  pat_colptr_.assign(static_cast<std::size_t>(n) + 1, 0);
  pat_rows_.reserve(rows.size() + static_cast<std::size_t>(n));
  mu_ = 0;
  ml_ = 0;
  for (int j = 0; j < n; ++j) {
    const std::size_t begin = pat_rows_.size();
    pat_rows_.push_back(j);
    for (int p = cp[j]; p < cp[j + 1]; ++p) pat_rows_.push_back(rows[p]);
    std::sort(pat_rows_.begin() + static_cast<std::ptrdiff_t>(begin), pat_rows_.end());
    pat_rows_.erase(std::unique(pat_rows_.begin() + static_cast<std::ptrdiff_t>(begin),
                                pat_rows_.end()),
                    pat_rows_.end());
    pat_colptr_[j + 1] = static_cast<sunindextype>(pat_rows_.size());
    mu_ = std::max(mu_, static_cast<sunindextype>(j) - pat_rows_[begin]);
    ml_ = std::max(ml_, pat_rows_.back() - static_cast<sunindextype>(j));
  }
  const double nnz = static_cast<double>(pat_rows_.size());
  if (want == "klu") {
    lin_ = LinearSolver::kKlu;
  } else if (want == "band") {
    lin_ = LinearSolver::kBand;
  } else {
    lin_ = static_cast<double>(mu_ + ml_ + 1) * n <= kBandFill * nnz ? LinearSolver::kBand
                                                                    : LinearSolver::kKlu;
  }

  // Greedy distance-2 colouring of the column intersection graph: columns j and k conflict
  // when some row holds both. Rows -> columns (the transpose) first.
  std::vector<int> row_ptr(static_cast<std::size_t>(n) + 1, 0), row_cols(pat_rows_.size());
  for (sunindextype i : pat_rows_) ++row_ptr[i + 1];
  for (int i = 0; i < n; ++i) row_ptr[i + 1] += row_ptr[i];
  {
    std::vector<int> fill(row_ptr.begin(), row_ptr.end() - 1);
    for (int j = 0; j < n; ++j)
      for (sunindextype p = pat_colptr_[j]; p < pat_colptr_[j + 1]; ++p)
        row_cols[fill[pat_rows_[p]]++] = j;
  }
  std::vector<int> colour(n, -1), forbidden(n, -1);
  num_colours_ = 0;
  for (int j = 0; j < n; ++j) {
    for (sunindextype p = pat_colptr_[j]; p < pat_colptr_[j + 1]; ++p) {
      const sunindextype i = pat_rows_[p];
      for (int q = row_ptr[i]; q < row_ptr[i + 1]; ++q)
        if (colour[row_cols[q]] >= 0)
          forbidden[colour[row_cols[q]]] = j;
    }
    int c = 0;
    while (forbidden[c] == j) ++c;
    colour[j] = c;
    num_colours_ = std::max(num_colours_, c + 1);
  }
  colour_ptr_.assign(static_cast<std::size_t>(num_colours_) + 1, 0);
  for (int j = 0; j < n; ++j) ++colour_ptr_[colour[j] + 1];
  for (int c = 0; c < num_colours_; ++c) colour_ptr_[c + 1] += colour_ptr_[c];
  colour_cols_.resize(static_cast<std::size_t>(n));
  std::vector<int> fill(colour_ptr_.begin(), colour_ptr_.end() - 1);
  for (int j = 0; j < n; ++j) colour_cols_[fill[colour[j]]++] = j;
}

std::vector<double> CvodeSolver::jacobian(double t, std::span<const double> x) {
  if (!ready_ || !live_)
    throw std::logic_error("solver '" + name() + "': jacobian() before the first step");
  const auto n = static_cast<std::size_t>(system_->num_states);
  if (x.size() != n)
    throw std::invalid_argument("solver '" + name() + "': jacobian: x has the wrong size");
  const VectorPtr y(N_VClone(y_.get())), fy(N_VClone(y_.get()));
  const MatrixPtr m(SUNMatClone(jac_.get()));
  std::copy(x.begin(), x.end(), N_VGetArrayPointer(y.get()));
  const long rhs_before = jac_rhs_evals_;
  int flag = rhs_trampoline(t, y.get(), fy.get(), this);
  SUNMatZero(m.get());
  if (flag == kCallbackOk) {
    flag = lin_ == LinearSolver::kDense ? dense_jacobian(t, y.get(), fy.get(), m.get())
                                        : coloured_jacobian(t, y.get(), fy.get(), m.get());
  }
  jac_rhs_evals_ = rhs_before;
  rethrow_pending();
  if (flag != kCallbackOk)
    throw std::runtime_error("solver '" + name() + "': jacobian: rhs failed");
  std::vector<double> out(n * n, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    if (lin_ == LinearSolver::kDense) {
      for (std::size_t i = 0; i < n; ++i) out[j * n + i] = SM_ELEMENT_D(m.get(), i, j);
    } else if (lin_ == LinearSolver::kBand) {
      for (sunindextype p = pat_colptr_[j]; p < pat_colptr_[j + 1]; ++p)
        out[j * n + pat_rows_[p]] = SM_ELEMENT_B(m.get(), pat_rows_[p], j);
    } else {
      for (sunindextype p = SM_INDEXPTRS_S(m.get())[j]; p < SM_INDEXPTRS_S(m.get())[j + 1]; ++p)
        out[j * n + SM_INDEXVALS_S(m.get())[p]] = SM_DATA_S(m.get())[p];
    }
  }
  return out;
}

long CvodeSolver::total_steps() const {
  long nst = 0;
  if (live_)
    CVodeGetNumSteps(mem_.get(), &nst);
  return base_.steps + nst;
}

void CvodeSolver::rethrow_pending() {
  if (pending_)
    std::rethrow_exception(std::exchange(pending_, nullptr));
}

void CvodeSolver::initialize(const OdeSystem& system, double t0, std::span<const double> x0) {
  check_system(name(), system, x0, /*needs_a_state=*/true);

  // Tear down a previous run, dependants before the context.
  ready_ = false;
  mem_.reset();
  ls_.reset();
  saved_jac_.reset();
  jac_.reset();
  cont_f_.reset();
  cont_y_.reset();
  jac_ewt_.reset();
  jac_f_.reset();
  jac_y_.reset();
  ewt_.reset();
  ele_.reset();
  dky_.reset();
  y_.reset();
  ctx_.reset();

  system_ = &system;
  t_ = t0;
  live_ = false;
  base_ = SolverStats{};
  pending_ = nullptr;
  jac_rhs_evals_ = 0;
  jac_reuses_live_ = 0;
  saved_valid_ = false;
  reuse_next_ = false;
  cont_pending_ = false;
  next_h0_ = 0.0;
  learn_h0_ = false;
  roots_fired_.assign(static_cast<std::size_t>(system.num_roots), 0);
  const sunindextype n = system.num_states;

  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx) == 0 ? CV_SUCCESS : CV_MEM_FAIL, "SUNContext_Create");
  ctx_.reset(ctx);

  y_.reset(N_VNew_Serial(n, ctx_.get()));
  check(y_ ? CV_SUCCESS : CV_MEM_FAIL, "N_VNew_Serial");
  std::copy(x0.begin(), x0.end(), N_VGetArrayPointer(y_.get()));
  dky_.reset(N_VClone(y_.get()));
  check(dky_ ? CV_SUCCESS : CV_MEM_FAIL, "N_VClone");
  y_data_ = N_VGetArrayPointer(y_.get());
  dky_data_ = N_VGetArrayPointer(dky_.get());
  ele_.reset(N_VClone(y_.get()));
  check(ele_ ? CV_SUCCESS : CV_MEM_FAIL, "N_VClone");
  ewt_.reset(N_VClone(y_.get()));
  check(ewt_ ? CV_SUCCESS : CV_MEM_FAIL, "N_VClone");
  for (VectorPtr* v : {&jac_y_, &jac_f_, &jac_ewt_, &cont_y_, &cont_f_}) {
    v->reset(N_VClone(y_.get()));
    check(*v ? CV_SUCCESS : CV_MEM_FAIL, "N_VClone");
  }

  // CVodeCreate attaches a Newton nonlinear solver by default, for BDF and Adams alike.
  mem_.reset(CVodeCreate(method_ == Method::kBdf ? CV_BDF : CV_ADAMS, ctx_.get()));
  check(mem_ ? CV_SUCCESS : CV_MEM_FAIL, "CVodeCreate");
  void* mem = mem_.get();
  check(CVodeSetErrHandlerFn(mem, ignore_cvode_error, nullptr), "CVodeSetErrHandlerFn");
  check(CVodeInit(mem, rhs_trampoline, t0, y_.get()), "CVodeInit");
  check(CVodeSetUserData(mem, this), "CVodeSetUserData");
  check(CVodeSStolerances(mem, settings_.rtol, settings_.atol), "CVodeSStolerances");

  setup_pattern();
  inc_.assign(static_cast<std::size_t>(n), 0.0);
  switch (lin_) {
    case LinearSolver::kDense:
      jac_.reset(SUNDenseMatrix(n, n, ctx_.get()));
      check(jac_ ? CV_SUCCESS : CV_MEM_FAIL, "SUNDenseMatrix");
      ls_.reset(SUNLinSol_Dense(y_.get(), jac_.get(), ctx_.get()));
      check(ls_ ? CV_SUCCESS : CV_MEM_FAIL, "SUNLinSol_Dense");
      break;
    case LinearSolver::kBand:
      jac_.reset(SUNBandMatrix(n, mu_, ml_, ctx_.get()));  // storage mu + ml for the LU fill
      check(jac_ ? CV_SUCCESS : CV_MEM_FAIL, "SUNBandMatrix");
      ls_.reset(SUNLinSol_Band(y_.get(), jac_.get(), ctx_.get()));
      check(ls_ ? CV_SUCCESS : CV_MEM_FAIL, "SUNLinSol_Band");
      break;
    case LinearSolver::kKlu: {
      const KluLibrary& klu = klu_library();
      if (!klu.klu)
        throw std::runtime_error(klu.error);
      jac_.reset(klu.sparse_matrix(n, n, static_cast<sunindextype>(pat_rows_.size()), CSC_MAT,
                                   ctx_.get()));
      check(jac_ ? CV_SUCCESS : CV_MEM_FAIL, "SUNSparseMatrix");
      ls_.reset(klu.klu(y_.get(), jac_.get(), ctx_.get()));
      check(ls_ ? CV_SUCCESS : CV_MEM_FAIL, "SUNLinSol_KLU");
      ls_->ops->initialize = klu_keep_initialize;
      break;
    }
  }
  if (restart_ != Restart::kAlways) {
    saved_jac_.reset(SUNMatClone(jac_.get()));
    check(saved_jac_ ? CV_SUCCESS : CV_MEM_FAIL, "SUNMatClone");
  }
  check(CVodeSetLinearSolver(mem, ls_.get(), jac_.get()), "CVodeSetLinearSolver",
        FlagKind::kLinearSolver);
  // Our finite-difference Jacobian instead of CVODE's, which allocates on every evaluation.
  check(CVodeSetJacFn(mem, jac_trampoline), "CVodeSetJacFn", FlagKind::kLinearSolver);

  if (settings_.max_step > 0.0)
    check(CVodeSetMaxStep(mem, settings_.max_step), "CVodeSetMaxStep");
  // In one-step mode this limit applies per CVode() call, i.e. it never bites; the limit over
  // the whole run (settings_.max_num_steps) is enforced in step().
  check(CVodeSetMaxNumSteps(mem, settings_.max_num_steps), "CVodeSetMaxNumSteps");
  if (system.num_roots > 0) {
    check(CVodeRootInit(mem, system.num_roots, root_trampoline), "CVodeRootInit");
  }
  ready_ = true;
}

void CvodeSolver::reinitialize(double t, std::span<const double> x) {
  reinit_from(t, x, false);
}

void CvodeSolver::reinit_from(double t, std::span<const double> x, bool soft) {
  if (!ready_)
    throw std::logic_error("solver '" + name() + "': reinitialize() before initialize()");
  if (x.size() != static_cast<std::size_t>(system_->num_states)) {
    throw std::invalid_argument("solver '" + name() + "': reinitialize: x has size " +
                                std::to_string(x.size()) + ", expected " +
                                std::to_string(system_->num_states));
  }
  std::copy(x.begin(), x.end(), N_VGetArrayPointer(y_.get()));
  reinit_at(t, soft);
}

void CvodeSolver::reinit_at(double t, bool soft) {
  // CVodeReInit resets CVODE's counters: keep what they counted so far.
  base_ = stats();
  live_ = false;
  jac_rhs_evals_ = 0;
  jac_reuses_live_ = 0;
  check(CVodeReInit(mem_.get(), t, y_.get()), "CVodeReInit");  // root functions stay attached
  t_ = t;
  pending_ = nullptr;
  std::fill(roots_fired_.begin(), roots_fired_.end(), 0);
  ++base_.reinits;
  cont_pending_ = false;
  reuse_next_ = restart_ != Restart::kAlways && saved_valid_;
  if (restart_ != Restart::kAlways) {
    // After a state reset, a memory change or a zero crossing CVODE estimates the step (and
    // nothing is learnt from it); after a change of held inputs only, the learnt one.
    check(CVodeSetInitStep(mem_.get(), soft ? next_h0_ : 0.0), "CVodeSetInitStep");
    learn_h0_ = soft;
  }
}

void CvodeSolver::input_changed(double t, std::span<const double> x) {
  if (restart_ != Restart::kAuto || !ready_ || !live_ || t != t_ ||
      x.size() != static_cast<std::size_t>(system_->num_states)) {
    reinit_from(t, x, true);
    return;
  }
  void* mem = mem_.get();
  // f before the change: the derivative of CVODE's interpolant at t; f after it: rhs(t, x).
  check(CVodeGetDky(mem, t, 1, dky_.get()), "CVodeGetDky");
  std::copy(x.begin(), x.end(), N_VGetArrayPointer(cont_y_.get()));
  ++base_.rhs_evals;
  const int flag = rhs_trampoline(t, cont_y_.get(), cont_f_.get(), this);
  double h = 0.0;
  check(CVodeGetCurrentStep(mem, &h), "CVodeGetCurrentStep");
  check(CVodeGetErrWeights(mem, ewt_.get()), "CVodeGetErrWeights");
  if (flag != kCallbackOk) {
    pending_ = nullptr;  // the restarted step meets the same failure and reports it
    reinit_from(t, x, true);
    return;
  }
  N_VLinearSum(1.0, cont_f_.get(), -1.0, dky_.get(), cont_f_.get());
  const double d = std::abs(h) * N_VWrmsNorm(cont_f_.get(), ewt_.get());
  if (!(d <= kContinueThreshold)) {
    reinit_from(t, x, true);
    return;
  }
  cont_pending_ = true;
  cont_t_ = t;
  ++base_.continued;
}

StepResult CvodeSolver::step(double t_stop) {
  if (!ready_)
    throw std::logic_error("solver '" + name() + "': step() before initialize()");
  if (!(t_stop > t_)) {
    throw std::invalid_argument("solver '" + name() + "': step: stop time " + format_time(t_stop) +
                                " s is not after the current time " + format_time(t_) + " s");
  }
  if (live_) {
    long nst = 0;
    check(CVodeGetNumSteps(mem_.get(), &nst), "CVodeGetNumSteps");
    if (base_.steps + nst >= settings_.max_num_steps) {
      throw SolverError("CV_TOO_MUCH_WORK", CV_TOO_MUCH_WORK, t_,
                        "CVode failed at t = " + format_time(t_) + " s: CV_TOO_MUCH_WORK (" +
                            std::to_string(CV_TOO_MUCH_WORK) + "): max_num_steps = " +
                            std::to_string(settings_.max_num_steps) + " steps taken");
    }
  }
  std::fill(roots_fired_.begin(), roots_fired_.end(), 0);
  check(CVodeSetStopTime(mem_.get(), t_stop), "CVodeSetStopTime");
  // Smallest step: a few ulps of t. Below it t + h no longer advances t meaningfully, and in
  // one-step mode CVODE would keep taking such steps (mxstep counts per call) instead of failing;
  // with hmin set, a step that cannot succeed above it fails with CV_ERR_FAILURE or
  // CV_CONV_FAILURE, e.g. when f turns NaN just after t.
  check(CVodeSetMinStep(mem_.get(), kMinStepUlps * kEpsilon * std::abs(t_)), "CVodeSetMinStep");

  live_ = true;
  double t_reached = t_;
  long netf0 = 0, ncfn0 = 0;
  const bool checking = cont_pending_;
  if (checking) {
    check(CVodeGetNumErrTestFails(mem_.get(), &netf0), "CVodeGetNumErrTestFails");
    check(CVodeGetNumNonlinSolvConvFails(mem_.get(), &ncfn0), "CVodeGetNumNonlinSolvConvFails");
  }
  int flag = CVode(mem_.get(), t_stop, y_.get(), &t_reached, CV_ONE_STEP);
  if (checking && !pending_) {
    // The first step after a continuation (restart = auto): if it struggled, redo it after a
    // reinitialization at the discontinuity.
    cont_pending_ = false;
    long netf1 = netf0, ncfn1 = ncfn0;
    CVodeGetNumErrTestFails(mem_.get(), &netf1);
    CVodeGetNumNonlinSolvConvFails(mem_.get(), &ncfn1);
    if (flag < 0 || flag == CV_ROOT_RETURN || netf1 > netf0 || ncfn1 > ncfn0) {
      ++base_.fallbacks;
      std::copy(N_VGetArrayPointer(cont_y_.get()),
                N_VGetArrayPointer(cont_y_.get()) + system_->num_states,
                N_VGetArrayPointer(y_.get()));
      reinit_at(cont_t_, true);
      check(CVodeSetStopTime(mem_.get(), t_stop), "CVodeSetStopTime");
      check(CVodeSetMinStep(mem_.get(), kMinStepUlps * kEpsilon * std::abs(t_)),
            "CVodeSetMinStep");
      live_ = true;
      t_reached = t_;
      flag = CVode(mem_.get(), t_stop, y_.get(), &t_reached, CV_ONE_STEP);
    }
  }
  cont_pending_ = false;
  rethrow_pending();  // a callback's exception explains the failure better than the flag
  check(flag, "CVode");
  if (learn_h0_) {
    // The first step after a reinitialization: the step CVODE plans next (still at order 1,
    // the one it took unless an error test failed) starts the next reinitialization. Not when
    // the step was cut short by the stop time, whose length says nothing about the dynamics.
    learn_h0_ = false;
    if (flag != CV_TSTOP_RETURN) {
      double h_next = 0.0;
      check(CVodeGetCurrentStep(mem_.get(), &h_next), "CVodeGetCurrentStep");
      next_h0_ = std::isfinite(h_next) && h_next > 0.0 ? h_next : 0.0;
    }
  }

  StepResult result;
  if (flag == CV_TSTOP_RETURN) {
    t_reached = t_stop;  // CVODE interpolated y to t_stop; report it exactly
  } else if (flag == CV_ROOT_RETURN) {
    check(CVodeGetRootInfo(mem_.get(), roots_fired_.data()), "CVodeGetRootInfo");
    result.root_found = true;
  }
  t_ = t_reached;
  result.t = t_;
  result.reached_stop = t_ == t_stop;
  return result;
}

std::span<const double> CvodeSolver::state() const {
  if (!y_)
    return {};
  return {y_data_, static_cast<std::size_t>(system_->num_states)};
}

void CvodeSolver::interpolate(double t, std::span<double> x) {
  // The path of every output row, kept small; anything else goes to interpolate_rest.
  if (ready_ && t != t_ && x.size() == static_cast<std::size_t>(system_->num_states)) {
    const int flag = CVodeGetDky(mem_.get(), t, 0, dky_.get());
    if (flag == CV_SUCCESS) {
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = dky_data_[i];
      return;
    }
  }
  interpolate_rest(t, x);
}

void CvodeSolver::interpolate_rest(double t, std::span<double> x) {
  if (!ready_)
    throw std::logic_error("solver '" + name() + "': interpolate() before initialize()");
  const auto n = static_cast<std::size_t>(system_->num_states);
  if (x.size() != n) {
    throw std::invalid_argument("solver '" + name() + "': interpolate: x has size " +
                                std::to_string(x.size()) + ", expected " + std::to_string(n));
  }
  const double* src = y_data_;
  if (t != t_) {
    const int flag = CVodeGetDky(mem_.get(), t, 0, dky_.get());
    if (flag == CV_BAD_T) {
      double h_last = 0.0;
      CVodeGetLastStep(mem_.get(), &h_last);
      throw SolverError("CV_BAD_T", flag, t_,
                        "CVodeGetDky failed: t = " + format_time(t) +
                            " s is outside the last step [" + format_time(t_ - h_last) + ", " +
                            format_time(t_) + "] s: CV_BAD_T (" + std::to_string(flag) + ")");
    }
    check(flag, "CVodeGetDky");
    src = dky_data_;
  }
  std::copy(src, src + n, x.begin());
}

void CvodeSolver::local_error_weights(std::span<double> err) const {
  std::fill(err.begin(), err.end(), 0.0);
  if (!ready_ || !live_)
    return;
  check(CVodeGetEstLocalErrors(mem_.get(), ele_.get()), "CVodeGetEstLocalErrors");
  check(CVodeGetErrWeights(mem_.get(), ewt_.get()), "CVodeGetErrWeights");
  const double* e = N_VGetArrayPointer(ele_.get());
  const double* w = N_VGetArrayPointer(ewt_.get());
  const std::size_t n = std::min(err.size(), static_cast<std::size_t>(system_->num_states));
  for (std::size_t i = 0; i < n; ++i) err[i] = std::abs(e[i] * w[i]);
}

SolverStats CvodeSolver::stats() const {
  SolverStats s = base_;
  if (!ready_ || !live_)
    return s;
  void* mem = mem_.get();
  long v = 0;
  check(CVodeGetNumSteps(mem, &v), "CVodeGetNumSteps");
  s.steps += v;
  // rhs_evals = rhs calls by the integrator (CVodeGetNumRhsEvals, which excludes the Jacobian's)
  // + rhs calls made by jac_trampoline (CVodeGetNumLinRhsEvals counts only CVODE's own
  // finite-difference Jacobian, unused here, and stays 0).
  check(CVodeGetNumRhsEvals(mem, &v), "CVodeGetNumRhsEvals");
  s.rhs_evals += v + jac_rhs_evals_;
  check(CVodeGetNumJacEvals(mem, &v), "CVodeGetNumJacEvals", FlagKind::kLinearSolver);
  s.jac_evals += v - jac_reuses_live_;  // CVODE counts the requests answered from the kept one
  s.jac_reuses += jac_reuses_live_;
  check(CVodeGetNumErrTestFails(mem, &v), "CVodeGetNumErrTestFails");
  s.error_test_failures += v;
  check(CVodeGetNumNonlinSolvIters(mem, &v), "CVodeGetNumNonlinSolvIters");
  s.nonlinear_iterations += v;
  check(CVodeGetNumNonlinSolvConvFails(mem, &v), "CVodeGetNumNonlinSolvConvFails");
  s.nonlinear_conv_failures += v;
  check(CVodeGetNumGEvals(mem, &v), "CVodeGetNumGEvals");
  s.root_evals += v;
  check(CVodeGetLastOrder(mem, &s.last_order), "CVodeGetLastOrder");
  check(CVodeGetLastStep(mem, &s.last_step), "CVodeGetLastStep");
  return s;
}

}  // namespace solvers
