#include "simulation/ode_integrator.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <type_traits>
#include <utility>

#include "simulation/serial_kernels.hpp"

namespace ofc::simulation {

// The RHS hands SUNDIALS' arrays straight to a double-based callback.
static_assert(std::is_same_v<sunrealtype, double>, "ofc needs SUNDIALS built in double precision");

namespace {

template <auto Free>
struct Deleter {
  template <class T>
  void operator()(T* p) const noexcept {
    Free(p);
  }
};
template <class Handle, auto Free>
using Owned = std::unique_ptr<std::remove_pointer_t<Handle>, Deleter<Free>>;

void free_context(SUNContext ctx) noexcept { SUNContext_Free(&ctx); }
void free_vector(N_Vector v) noexcept { N_VDestroy(v); }
void free_matrix(SUNMatrix m) noexcept { SUNMatDestroy(m); }
void free_linear_solver(SUNLinearSolver s) noexcept { SUNLinSolFree(s); }
void free_nonlinear_solver(SUNNonlinearSolver s) noexcept { SUNNonlinSolFree(s); }

// CVODE and ERKStep memories are both void*, freed by different functions.
struct MemDeleter {
  void (*free)(void**) = nullptr;
  void operator()(void* mem) const noexcept { free(&mem); }
};

template <class T>
T created(T handle, const char* what) {
  if (handle == nullptr) throw std::runtime_error(std::string("OdeIntegrator: ") + what + " failed");
  return handle;
}

void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("OdeIntegrator: ") + call + " returned " + std::to_string(flag));
}

bool erk_order_has_default_table(int q) { return q == 2 || q == 3 || q == 4 || q == 5 || q == 6 || q == 8; }

void validate(int size, RhsFn f, const IntegratorOptions& o) {
  auto fail = [](const char* what) { throw std::invalid_argument(std::string("OdeIntegrator: ") + what); };
  if (size <= 0) fail("size must be positive");
  if (f == nullptr) fail("the RHS function is null");
  if (!(o.rtol > 0.0) || !(o.atol > 0.0) || !std::isfinite(o.rtol) || !std::isfinite(o.atol))
    fail("rtol and atol must be positive and finite");
  if (o.max_steps <= 0) fail("max_steps must be positive");  // SUNDIALS reads 0 as 500, < 0 as unlimited
  if (!(o.max_step >= 0.0)) fail("max_step must be >= 0");
  if (o.method == Method::arkode_erk && o.erk_table.empty() && !erk_order_has_default_table(o.erk_order))
    fail("erk_order must be 2, 3, 4, 5, 6 or 8 (orders with a default ARKODE ERK table)");
  const auto& names = erk_table_names();
  if (o.method == Method::arkode_erk && !o.erk_table.empty() && std::find(names.begin(), names.end(), o.erk_table) == names.end())
    fail(("unknown ERK table \"" + o.erk_table + "\"").c_str());
  // ERKStep steps adaptively, which needs an embedding; this table has none (arkInitialSetup
  // would fail with ARK_ILL_INPUT).
  if (o.method == Method::arkode_erk && o.erk_table == "ARKODE_KNOTH_WOLKE_3_3")
    fail("ERK table ARKODE_KNOTH_WOLKE_3_3 has no embedded error estimate (adaptive steps need one)");
}

// SUNDIALS 6.4 mallocs the returned name; the caller frees it.
std::string flag_name(bool erk, int flag) {
  char* raw = erk ? ERKStepGetReturnFlagName(flag) : CVodeGetReturnFlagName(flag);
  std::string name = raw != nullptr ? raw : "(unknown)";
  std::free(raw);
  return name;
}

std::string format_time(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

}  // namespace

const std::vector<std::string>& erk_table_names() {
  // ARKODE_MIN_ERK_NUM .. ARKODE_MAX_ERK_NUM of SUNDIALS 6.4 (arkode_butcher_erk.h).
  static const std::vector<std::string> names{
      "ARKODE_HEUN_EULER_2_1_2",     "ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_ARK324L2SA_ERK_4_2_3", "ARKODE_ZONNEVELD_5_3_4",
      "ARKODE_ARK436L2SA_ERK_6_3_4", "ARKODE_SAYFY_ABURUB_6_3_4",     "ARKODE_CASH_KARP_6_4_5",      "ARKODE_FEHLBERG_6_4_5",
      "ARKODE_DORMAND_PRINCE_7_4_5", "ARKODE_ARK548L2SA_ERK_8_4_5",   "ARKODE_VERNER_8_5_6",         "ARKODE_FEHLBERG_13_7_8",
      "ARKODE_KNOTH_WOLKE_3_3",      "ARKODE_ARK437L2SA_ERK_7_3_4",   "ARKODE_ARK548L2SAb_ERK_8_4_5"};
  return names;
}

IntegrationError::IntegrationError(int flag, std::string name, double t, std::string solver_message)
    : std::runtime_error("OdeIntegrator: " + name + " (" + std::to_string(flag) + ") at t = " + format_time(t) +
                         (solver_message.empty() ? "" : ": " + solver_message)),
      flag_(flag), flag_name_(std::move(name)), t_(t), solver_message_(std::move(solver_message)) {}

struct OdeIntegrator::Impl {
  Impl(int size, RhsFn f, void* user, const IntegratorOptions& opt);
  bool erk() const { return opt.method == Method::arkode_erk; }
  void setup_cvode();
  void setup_erk();
  void read_counters();
  int restart_estimated(double t_stop, double* t_ret);

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self);
  static void on_error(int code, const char* module, const char* function, char* msg, void* self);

  int n;
  RhsFn f;
  void* user;
  IntegratorOptions opt;
  // Declaration order is destruction order reversed: the integrator memory goes first, the
  // context (which every other object references) last.
  Owned<SUNContext, free_context> ctx;
  Owned<N_Vector, free_vector> y;
  Owned<SUNMatrix, free_matrix> A;
  Owned<SUNLinearSolver, free_linear_solver> ls;
  Owned<SUNNonlinearSolver, free_nonlinear_solver> nls;
  std::unique_ptr<void, MemDeleter> mem;
  // CVODE only: y'' at the end of the last interval (restart_step), and the state a reset with
  // a given first step started from (the fall-back of advance_to). Allocated once.
  Owned<N_Vector, free_vector> ydd, y0;

  double t = 0.0;
  bool ready = false;
  long done_steps = 0, done_rhs = 0;  // finished segments (before the last reset)
  long seg_steps = 0, seg_rhs = 0;    // the current segment, as SUNDIALS reports it
  long reinits = 0, failures = 0;
  bool interpolant = false;  // CVODE: the last advance_to ended at t with a valid Nordsieck array
  double h0_given = 0.0;     // CVODE: the first step passed to the last reset (0: estimated)
  std::exception_ptr pending;
  std::array<char, 512> message{};  // fixed buffer: the error handler must not allocate or throw
};

OdeIntegrator::Impl::Impl(int size, RhsFn f_, void* user_, const IntegratorOptions& opt_)
    : n(size), f(f_), user(user_), opt(opt_) {
  validate(size, f_, opt_);
  SUNContext raw = nullptr;
  check(SUNContext_Create(nullptr, &raw), "SUNContext_Create");
  ctx.reset(raw);
  y.reset(created(N_VNew_Serial(n, ctx.get()), "N_VNew_Serial"));
  // Fused vector kernels: one pass over y for the linear combinations of an RK stage instead of
  // one call per term (the state is small, so the per-call overhead dominates).
  N_VEnableFusedOps_Serial(y.get(), SUNTRUE);
  // The hot vector operations compiled with ofc (Debian's SUNDIALS is built unoptimised; same
  // bits, simulation/serial_kernels.hpp). The integrators' clones of y inherit them.
  detail::install_serial_kernels(y.get());
  N_VConst(0.0, y.get());
  if (erk()) setup_erk();
  else
    setup_cvode();
}

void OdeIntegrator::Impl::setup_cvode() {
  const bool bdf = opt.method == Method::cvode_bdf;
  mem = std::unique_ptr<void, MemDeleter>(created(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx.get()), "CVodeCreate"),
                                          MemDeleter{&CVodeFree});
  void* m = mem.get();
  // The handler goes in first so that nothing, not even CVodeInit, prints to stderr.
  check(CVodeSetErrHandlerFn(m, &Impl::on_error, this), "CVodeSetErrHandlerFn");
  check(CVodeInit(m, &Impl::rhs, 0.0, y.get()), "CVodeInit");
  check(CVodeSetUserData(m, this), "CVodeSetUserData");
  check(CVodeSStolerances(m, opt.rtol, opt.atol), "CVodeSStolerances");
  check(CVodeSetMaxNumSteps(m, opt.max_steps), "CVodeSetMaxNumSteps");
  check(CVodeSetMaxStep(m, opt.max_step), "CVodeSetMaxStep");
  if (bdf) {
    // Our own Newton solver (not CVODE's implicit default) so that this object owns all of them.
    nls.reset(created(SUNNonlinSol_Newton(y.get(), ctx.get()), "SUNNonlinSol_Newton"));
    A.reset(created(SUNDenseMatrix(n, n, ctx.get()), "SUNDenseMatrix"));
    ls.reset(created(SUNLinSol_Dense(y.get(), A.get(), ctx.get()), "SUNLinSol_Dense"));
    check(CVodeSetNonlinearSolver(m, nls.get()), "CVodeSetNonlinearSolver");
    check(CVodeSetLinearSolver(m, ls.get(), A.get()), "CVodeSetLinearSolver");  // no Jacobian fn: DQ
  } else {
    // Adams is for non-stiff problems, where a fixed-point iteration converges without a Jacobian.
    nls.reset(created(SUNNonlinSol_FixedPoint(y.get(), 0, ctx.get()), "SUNNonlinSol_FixedPoint"));
    check(CVodeSetNonlinearSolver(m, nls.get()), "CVodeSetNonlinearSolver");
    // The corrector's convergence test accepts an iterate whose correction is within the local
    // error test's own bound (coefficient 1) rather than a tenth of it (SUNDIALS' 0.1). A
    // sampled run restarts at order 1 every sample, where the first correction is already near
    // that bound, so with 0.1 nearly every step paid a second iteration (an RHS call and its
    // vector work). Measured on the spacecraft's 3 s run (docs/studies/performance_limits.md
    // section 7b): with restart_step, 12.79 -> 9.46 RHS calls per sample, -9% instructions, and
    // its error against a tight reference unchanged (the error test, not the corrector's
    // convergence test, is what bounds it).
    check(CVodeSetNonlinConvCoef(m, 1.0), "CVodeSetNonlinConvCoef");
  }
  ydd.reset(created(N_VClone(y.get()), "N_VClone"));
  y0.reset(created(N_VClone(y.get()), "N_VClone"));
}

void OdeIntegrator::Impl::setup_erk() {
  mem = std::unique_ptr<void, MemDeleter>(created(ERKStepCreate(&Impl::rhs, 0.0, y.get(), ctx.get()), "ERKStepCreate"),
                                          MemDeleter{&ERKStepFree});
  void* m = mem.get();
  check(ERKStepSetErrHandlerFn(m, &Impl::on_error, this), "ERKStepSetErrHandlerFn");
  check(ERKStepSetUserData(m, this), "ERKStepSetUserData");
  if (opt.erk_table.empty()) {
    check(ERKStepSetOrder(m, opt.erk_order), "ERKStepSetOrder");
  } else {
    // The table number is the name's position in ARKODE_ERKTableID (validated above).
    const auto& names = erk_table_names();
    const auto id = static_cast<int>(std::find(names.begin(), names.end(), opt.erk_table) - names.begin());
    check(ERKStepSetTableNum(m, static_cast<ARKODE_ERKTableID>(ARKODE_MIN_ERK_NUM + id)), "ERKStepSetTableNum");
  }
  check(ERKStepSStolerances(m, opt.rtol, opt.atol), "ERKStepSStolerances");
  check(ERKStepSetMaxNumSteps(m, opt.max_steps), "ERKStepSetMaxNumSteps");
  check(ERKStepSetMaxStep(m, opt.max_step), "ERKStepSetMaxStep");
}

// Only called after CVode/ERKStepEvolve ran: CVODE resets the linear solver's counters in its
// first call after CVodeReInit, not in CVodeReInit itself.
void OdeIntegrator::Impl::read_counters() {
  long nst = 0, nfe = 0, nfe_ls = 0;
  if (erk()) {
    ERKStepGetNumSteps(mem.get(), &nst);
    ERKStepGetNumRhsEvals(mem.get(), &nfe);
  } else {
    CVodeGetNumSteps(mem.get(), &nst);
    CVodeGetNumRhsEvals(mem.get(), &nfe);
    if (opt.method == Method::cvode_bdf) CVodeGetNumLinRhsEvals(mem.get(), &nfe_ls);
  }
  seg_steps = nst;
  seg_rhs = nfe + nfe_ls;
}

// advance_to's fall-back: the interval from (t, y0) again, as after a reset with h0 = 0.
int OdeIntegrator::Impl::restart_estimated(double t_stop, double* t_ret) {
  read_counters();  // the failed attempt's work is counted too
  done_steps += seg_steps;
  done_rhs += seg_rhs;
  seg_steps = seg_rhs = 0;
  message[0] = '\0';
  h0_given = 0.0;
  N_VScale(1.0, y0.get(), y.get());
  void* m = mem.get();
  int flag = CVodeReInit(m, t, y.get());
  if (flag >= 0) flag = CVodeSetInitStep(m, 0.0);
  if (flag >= 0) flag = CVodeSetStopTime(m, t_stop);
  if (flag >= 0) flag = CVode(m, t_stop, y.get(), t_ret, CV_NORMAL);
  return flag;
}

int OdeIntegrator::Impl::rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self) {
  auto* impl = static_cast<Impl*>(self);
  // After a throw, f is not called again and every further call fails: CVODE 6.4 with the
  // fixed-point solver treats a negative return as a convergence failure and retries with a
  // smaller step, which (if f still worked below the throwing t) would creep towards that t for
  // max_steps steps. With every retry failing it gives up after its convergence-failure limit.
  if (impl->pending) return -1;
  try {
    impl->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), impl->user);
    return 0;
  } catch (...) {
    // An exception must not unwind through C frames: park it, make SUNDIALS stop (a negative
    // return is unrecoverable), and rethrow from advance_to.
    impl->pending = std::current_exception();
    return -1;
  }
}

void OdeIntegrator::Impl::on_error(int code, const char*, const char* function, char* msg, void* self) {
  if (code >= 0) return;  // warnings (e.g. "t + h = t") are silenced, not reported
  auto& buf = static_cast<Impl*>(self)->message;
  std::snprintf(buf.data(), buf.size(), "%s: %s", function != nullptr ? function : "?", msg != nullptr ? msg : "");
}

OdeIntegrator::OdeIntegrator(int size, RhsFn f, void* user, const IntegratorOptions& opt)
    : impl_(std::make_unique<Impl>(size, f, user, opt)) {}
OdeIntegrator::~OdeIntegrator() = default;
OdeIntegrator::OdeIntegrator(OdeIntegrator&&) noexcept = default;
OdeIntegrator& OdeIntegrator::operator=(OdeIntegrator&&) noexcept = default;

void OdeIntegrator::reset(double t0, const double* y0, double h0) {
  Impl& s = *impl_;
  std::copy_n(y0, s.n, N_VGetArrayPointer(s.y.get()));
  if (!s.erk()) {
    // CVodeReInit zeroes CVODE's counters: bank the finished segment. ERKStepReset keeps
    // ERKStep's counters running, so for ERK the segment simply is the cumulative count.
    s.done_steps += s.seg_steps;
    s.done_rhs += s.seg_rhs;
    s.seg_steps = s.seg_rhs = 0;
  }
  s.pending = nullptr;
  s.message[0] = '\0';
  s.interpolant = false;
  s.h0_given = s.erk() ? 0.0 : h0;
  if (!s.erk() && h0 > 0.0) N_VScale(1.0, s.y.get(), s.y0.get());  // for advance_to's fall-back
  // ERKStepReset, not ERKStepReInit: the latter re-creates and re-checks the Butcher table and
  // re-runs the whole first-time setup at every sample. Reset only moves the state to (t0, y0);
  // the first RHS at (t0, y0) is still re-evaluated (the input jumped), but the step controller
  // keeps its error history (see the header).
  const int flag = s.erk() ? ERKStepReset(s.mem.get(), t0, s.y.get()) : CVodeReInit(s.mem.get(), t0, s.y.get());
  ++s.reinits;
  if (flag < 0) {
    s.ready = false;
    throw IntegrationError(flag, flag_name(s.erk(), flag), t0, s.message.data());
  }
  // A zero h0 lets SUNDIALS estimate the first step (a few extra RHS calls); a caller that
  // restarts every sample passes the step the solver would have taken next instead.
  if (s.erk()) ERKStepSetInitStep(s.mem.get(), h0);
  else
    CVodeSetInitStep(s.mem.get(), h0);
  s.t = t0;
  s.ready = true;
}

void OdeIntegrator::advance_to(double t_stop, double* y_out) {
  Impl& s = *impl_;
  if (!s.ready) throw std::logic_error("OdeIntegrator::advance_to: call reset() first (also after a failure)");
  if (!(t_stop >= s.t)) throw std::invalid_argument("OdeIntegrator::advance_to: t_stop is before time()");
  double* y = N_VGetArrayPointer(s.y.get());
  // SUNDIALS refuses a first step shorter than its roundoff threshold (CV_TOO_CLOSE); the state
  // does not change measurably over such an interval, so return it as is.
  const double eps = std::numeric_limits<double>::epsilon();
  if (t_stop - s.t <= 2.0 * eps * std::max(std::abs(s.t), std::abs(t_stop))) {
    std::copy_n(y, s.n, y_out);
    return;
  }
  s.message[0] = '\0';
  double t_ret = s.t;
  int flag = 0;
  void* m = s.mem.get();
  // The stop time is set on every call: both solvers disable it once it has been reached.
  if (s.erk()) {
    flag = ERKStepSetStopTime(m, t_stop);
    if (flag >= 0) flag = ERKStepEvolve(m, t_stop, s.y.get(), &t_ret, ARK_NORMAL);
  } else {
    flag = CVodeSetStopTime(m, t_stop);
    if (flag >= 0) flag = CVode(m, t_stop, s.y.get(), &t_ret, CV_NORMAL);
    if ((flag == CV_ERR_FAILURE || flag == CV_CONV_FAILURE) && s.h0_given > 0.0 && !s.pending) {
      // A given first step (e.g. restart_step's, from the previous interval) that CVODE could
      // not reduce to a working one: the input jump changed y'' by orders of magnitude. Start
      // the interval again from the same (t0, y0) with SUNDIALS' own estimate, so that a hint
      // never fails a run that the estimate would have integrated.
      flag = s.restart_estimated(t_stop, &t_ret);
    }
  }
  s.read_counters();
  if (s.pending) {
    s.ready = false;
    ++s.failures;
    std::rethrow_exception(std::exchange(s.pending, nullptr));
  }
  if (flag < 0) {
    s.ready = false;
    ++s.failures;
    s.t = t_ret;
    throw IntegrationError(flag, flag_name(s.erk(), flag), t_ret, s.message.data());
  }
  s.t = t_stop;
  s.interpolant = !s.erk();
  std::copy_n(y, s.n, y_out);
}

void OdeIntegrator::set_max_steps(long n) {
  if (n <= 0) throw std::invalid_argument("OdeIntegrator::set_max_steps: n must be positive");
  Impl& s = *impl_;
  check(s.erk() ? ERKStepSetMaxNumSteps(s.mem.get(), n) : CVodeSetMaxNumSteps(s.mem.get(), n), "SetMaxNumSteps");
}

IntegratorStats OdeIntegrator::stats() const {
  const Impl& s = *impl_;
  return {s.done_steps + s.seg_steps, s.done_rhs + s.seg_rhs, s.reinits, s.failures};
}

int OdeIntegrator::size() const { return impl_->n; }
double OdeIntegrator::time() const { return impl_->t; }

double OdeIntegrator::restart_step() const {
  const Impl& s = *impl_;
  if (s.erk()) return next_step();
  if (!s.interpolant) return 0.0;
  // CVODE restarts at order 1, whose local error is about h^2/2 |y''|. SUNDIALS' own estimate
  // (cvHin, two RHS calls at the new state) is h = 0.5 sqrt(2 / ||y''||) in the error weights'
  // RMS norm. Here y'' comes from the interpolating polynomial of the interval just finished
  // (CVodeGetDky, no RHS call), i.e. from before the input jump: the held input changes y''
  // little from one sample to the next, and the error test (unchanged) rejects a step that is
  // too large. The factor 0.3 rather than 0.5: as cheap (within 0.1%) as 0.25..0.5 and the most
  // accurate of them on the spacecraft's run (docs/studies/performance_limits.md section 7b).
  if (CVodeGetDky(s.mem.get(), s.t, 2, s.ydd.get()) != CV_SUCCESS) return 0.0;  // order 1: no y''
  const double* y = N_VGetArrayPointer(s.y.get());
  const double* ydd = N_VGetArrayPointer(s.ydd.get());
  double sum = 0.0;
  for (int i = 0; i < s.n; ++i) {
    const double w = ydd[i] / (s.opt.rtol * std::abs(y[i]) + s.opt.atol);  // CVODE's error weights
    sum += w * w;
  }
  const double norm = std::sqrt(sum / s.n);
  if (!(norm > 0.0) || !std::isfinite(norm)) return 0.0;
  return 0.3 * std::sqrt(2.0 / norm);
}

double OdeIntegrator::next_step() const {
  const Impl& s = *impl_;
  double h = 0.0;
  if (s.erk()) ERKStepGetCurrentStep(s.mem.get(), &h);
  else
    CVodeGetCurrentStep(s.mem.get(), &h);
  return h;
}

}  // namespace ofc::simulation
