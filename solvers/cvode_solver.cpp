#include "solvers/cvode_solver.h"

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
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace solvers {
namespace {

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

int CvodeSolver::rhs_trampoline(double t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* self = static_cast<CvodeSolver*>(user_data);
  try {
    return self->system_->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  } catch (...) {
    if (!self->pending_)
      self->pending_ = std::current_exception();
    return kCallbackFatal;
  }
}

int CvodeSolver::root_trampoline(double t, N_Vector y, double* gout, void* user_data) {
  auto* self = static_cast<CvodeSolver*>(user_data);
  try {
    return self->system_->roots(t, N_VGetArrayPointer(y), gout);
  } catch (...) {
    if (!self->pending_)
      self->pending_ = std::current_exception();
    return kCallbackFatal;
  }
}

int CvodeSolver::jac_trampoline(double t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user_data,
                                N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  // Operation for operation cvLsDenseDQJac of SUNDIALS 6.4.1 (without its constraint handling,
  // as no constraints are set), on work vectors allocated in initialize(). Nothing here throws:
  // rhs runs in rhs_trampoline, which stores an exception and returns kCallbackFatal.
  auto* self = static_cast<CvodeSolver*>(user_data);
  void* mem = self->mem_.get();
  N_Vector ewt = self->jac_ewt_.get();
  double h = 0.0;
  // Cannot fail with a valid CVODE memory. CVodeGetCurrentStep is the step being attempted
  // (CVODE sets it whenever it changes h), i.e. cv_h, which cvLsDenseDQJac uses.
  if (CVodeGetErrWeights(mem, ewt) != CV_SUCCESS || CVodeGetCurrentStep(mem, &h) != CV_SUCCESS)
    return kCallbackFatal;

  const sunindextype n = SM_COLUMNS_D(jac);
  const double fnorm = N_VWrmsNorm(fy, ewt);
  const double min_inc =
      fnorm != 0.0 ? kMinIncMult * std::abs(h) * kUround * static_cast<double>(n) * fnorm : 1.0;

  N_Vector y_pert = self->jac_y_.get();
  N_Vector f_pert = self->jac_f_.get();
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
    ++self->jac_rhs_evals_;
    const int flag = rhs_trampoline(t, y_pert, f_pert, self);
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

void CvodeSolver::rethrow_pending() {
  if (pending_)
    std::rethrow_exception(std::exchange(pending_, nullptr));
}

void CvodeSolver::initialize(const OdeSystem& system, double t0, std::span<const double> x0) {
  const std::string who = "solver '" + name() + "': ";
  if (system.num_states <= 0) {
    throw std::invalid_argument(
        who + "needs at least one state, got num_states = " + std::to_string(system.num_states));
  }
  if (system.num_roots < 0) {
    throw std::invalid_argument(who + "num_roots must be >= 0, got " +
                                std::to_string(system.num_roots));
  }
  if (!system.rhs)
    throw std::invalid_argument(who + "OdeSystem::rhs is empty");
  if (system.num_roots > 0 && !system.roots) {
    throw std::invalid_argument(
        who + "OdeSystem::roots is empty but num_roots = " + std::to_string(system.num_roots));
  }
  if (x0.size() != static_cast<std::size_t>(system.num_states)) {
    throw std::invalid_argument(who + "x0 has size " + std::to_string(x0.size()) +
                                ", expected num_states = " + std::to_string(system.num_states));
  }

  // Tear down a previous run, dependants before the context.
  ready_ = false;
  mem_.reset();
  ls_.reset();
  jac_.reset();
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
  ele_.reset(N_VClone(y_.get()));
  check(ele_ ? CV_SUCCESS : CV_MEM_FAIL, "N_VClone");
  ewt_.reset(N_VClone(y_.get()));
  check(ewt_ ? CV_SUCCESS : CV_MEM_FAIL, "N_VClone");
  for (VectorPtr* v : {&jac_y_, &jac_f_, &jac_ewt_}) {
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

  jac_.reset(SUNDenseMatrix(n, n, ctx_.get()));
  check(jac_ ? CV_SUCCESS : CV_MEM_FAIL, "SUNDenseMatrix");
  ls_.reset(SUNLinSol_Dense(y_.get(), jac_.get(), ctx_.get()));
  check(ls_ ? CV_SUCCESS : CV_MEM_FAIL, "SUNLinSol_Dense");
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
  if (!ready_)
    throw std::logic_error("solver '" + name() + "': reinitialize() before initialize()");
  if (x.size() != static_cast<std::size_t>(system_->num_states)) {
    throw std::invalid_argument("solver '" + name() + "': reinitialize: x has size " +
                                std::to_string(x.size()) + ", expected " +
                                std::to_string(system_->num_states));
  }
  // CVodeReInit resets CVODE's counters: keep what they counted so far.
  base_ = stats();
  live_ = false;
  jac_rhs_evals_ = 0;
  std::copy(x.begin(), x.end(), N_VGetArrayPointer(y_.get()));
  check(CVodeReInit(mem_.get(), t, y_.get()), "CVodeReInit");  // root functions stay attached
  t_ = t;
  pending_ = nullptr;
  std::fill(roots_fired_.begin(), roots_fired_.end(), 0);
  ++base_.reinits;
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
  const int flag = CVode(mem_.get(), t_stop, y_.get(), &t_reached, CV_ONE_STEP);
  rethrow_pending();  // a callback's exception explains the failure better than the flag
  check(flag, "CVode");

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
  return {N_VGetArrayPointer(y_.get()), static_cast<std::size_t>(system_->num_states)};
}

void CvodeSolver::interpolate(double t, std::span<double> x) {
  if (!ready_)
    throw std::logic_error("solver '" + name() + "': interpolate() before initialize()");
  const auto n = static_cast<std::size_t>(system_->num_states);
  if (x.size() != n) {
    throw std::invalid_argument("solver '" + name() + "': interpolate: x has size " +
                                std::to_string(x.size()) + ", expected " + std::to_string(n));
  }
  const double* src = N_VGetArrayPointer(y_.get());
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
    src = N_VGetArrayPointer(dky_.get());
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
  s.jac_evals += v;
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
