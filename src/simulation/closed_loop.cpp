#include "simulation/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "controllers/controller.hpp"
#include "controllers/lyapunov.hpp"

namespace ofc::simulation {

namespace {

std::string at_time(const std::string& what, double t) {
  std::ostringstream os;
  os.precision(6);
  os << what << " at t=" << t;
  return os.str();
}

/// Exact measurement: the plant's coordinates with its quaternions re-normalised (normalise
/// touches only the quaternion blocks, which lie in the coordinate part).
void exact_measurement(const systems::MechanicalSystem& plant, const double* s, double* y) {
  for (int j = 0; j < plant.coordinate_count(); ++j) y[j] = s[j];
  plant.normalise(y);
}

/// One control sample at t from the measurement y and the plant state s (true velocity for the
/// `true` estimate): u_k, the controller state for t + T, and the actuator command c.
void control_sample(ClosedLoop& loop, double t, double T, const double* y, const double* s, const double* xc, Vec& v, Vec& u,
                    double* xc_next, double* c) {
  loop.plant->velocity(s, v);
  loop.controller->sample(t, T, y, v, xc, u, xc_next);
  loop.plant->actuator_command(y, u, c);
}

/// Thrown inside a run (from the loop or the RHS) when its budget ran out; caught by Runner::run.
struct BudgetExceeded {
  std::string what;
  double t;
};

/// Everything the logger and the RHS share for one run. Allocated once.
class Runner {
 public:
  Runner(ClosedLoop& loop, const LoopOptions& opt)
      : loop_(loop), opt_(opt), plant_(*loop.plant), L_(plant_.layout()), ns_(plant_.state_size()), na_(plant_.actuator_count()),
        nx_(loop.controller->state_size()), of_(loop.controller->observer()), point_(plant_.make_point()), metrics_(L_.n > 0) {
    result_.columns = csv_columns(plant_, of_ != nullptr, opt.actuator.has_value());
    row_.reserve(result_.columns.size());  // the one allocation of the logger
  }

  RunResult run() {
    start_ = std::chrono::steady_clock::now();
    try {
      if (opt_.actuator && !(opt_.T > 0.0)) {
        result_.outcome = Outcome::invalid_input;
        result_.status = "invalid input: an actuator needs sampled data (sampling.period > 0)";
      } else if (opt_.T > 0.0) {
        run_sampled();
      } else {
        run_continuous();
      }
    } catch (const IntegrationError& e) {
      result_.outcome = Outcome::integrator_failure;
      result_.status = at_time(std::string("integrator failure (") + e.what() + ")", e.t());
    } catch (const BudgetExceeded& b) {
      result_.outcome = Outcome::budget_exceeded;
      result_.status = at_time(b.what, b.t);
    }
    result_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    result_.metrics = metrics_.result();
    return std::move(result_);
  }

 private:
  // -- sampled data ---------------------------------------------------------------------------
  static void sampled_rhs(double t, const double* s, double* s_dot, void* self) {
    auto* r = static_cast<Runner*>(self);
    if (r->opt_.max_seconds > 0.0 && (++r->rhs_calls_ & 63) == 0) r->check_clock(t);
    r->plant_.rhs(t, s, r->held_, s_dot);  // held over the sample (zero-order hold): c_, or the applied command
  }

  /// The actuator's delay as m whole samples and a remainder r in [0, T), and the ring of
  /// m + 2 applied commands.
  void split_delay() {
    simulation::split_delay(opt_.T, opt_.actuator->delay, delay_samples_, delay_rest_);
    inflight_.assign(static_cast<std::size_t>(delay_samples_ + 2) * na_, 0.0);
  }

  /// The applied command of sample j (zero for j < 0: before t_0 + d the plant receives 0).
  const double* applied_of(long j) const {
    static constexpr double zero[kMaxP] = {};
    if (j < 0) return zero;
    return inflight_.data() + static_cast<std::size_t>(j % (delay_samples_ + 2)) * na_;
  }

  /// Gain, clamp, then rate limit the command c_ of sample k into the ring of commands in flight;
  /// returns whether any channel was changed.
  bool actuate(long k) {
    const Actuator& a = *opt_.actuator;
    const double* prev = applied_of(k - 1);
    double* out = inflight_.data() + static_cast<std::size_t>(k % (delay_samples_ + 2)) * na_;
    bool clamped = false;
    for (int j = 0; j < na_; ++j) {
      const double scaled = a.gain.empty() ? c_[j] : a.gain[j] * c_[j];  // the gain, before the clamp
      double x = std::clamp(scaled, -a.limit[j], a.limit[j]);
      const double step = a.rate_limit[j] * opt_.T;  // +inf: no rate limit
      x = std::clamp(x, prev[j] - step, prev[j] + step);
      if (x != scaled) clamped = true;
      out[j] = x;
    }
    return clamped;
  }

  void run_sampled() {
    const double T = opt_.T;
    const long K = static_cast<long>(std::floor(opt_.t_final / T * (1.0 + 1e-9)));
    if (keeps_rows()) result_.data.reserve(static_cast<std::size_t>(K / opt_.log_every + 1) * result_.columns.size());
    OdeIntegrator integrator(ns_, &Runner::sampled_rhs, this, opt_.integrator);
    double s[kMaxState], xc[2 * kMaxState], xc_next[2 * kMaxState], y[kMaxState];
    for (int j = 0; j < ns_; ++j) s[j] = loop_.s0(j);
    plant_.normalise(s);
    measure(s, y);
    loop_.controller->init(0.0, y, xc);
    Vec u;
    double h_next = 0.0;
    if (opt_.actuator) split_delay();
    // Restart with a first step from the interval just finished (capped at T), not SUNDIALS'
    // estimate from scratch, which costs RHS calls at every jump: ERK takes the step it would
    // have taken next (the RHS is smooth within a sample); CVODE Adams, which restarts at order
    // 1, its order-1 estimate from the last interval's y'' (OdeIntegrator::restart_step).
    // CVODE BDF keeps its own estimate (not measured; docs/studies/performance_limits.md section 7b).
    const bool reuse = opt_.reuse_step && opt_.integrator.method != Method::cvode_bdf;
    for (long k = 0;; ++k) {
      const double t = static_cast<double>(k) * T;
      sample_ = k;
      if (k > 0) measure(s, y);
      control_sample(loop_, t, T, y, s, xc, v_, u, xc_next, c_);
      if (loop_.trace) loop_.trace->sample(t, y, plant_.coordinate_count(), c_, na_);
      ++result_.samples;
      if (!check(t, s, y, u)) return;
      metrics_.add_command(c_, na_);
      // With an actuator: over [t_k, t_k + r) the plant receives the applied command of sample
      // k - m - 1, from t_k + r that of sample k - m (d = m T + r); r = 0: k - m throughout.
      const double* after = c_;
      if (opt_.actuator) {
        const bool clamped = actuate(k);
        after = applied_of(k - delay_samples_);
        ua_ = delay_rest_ > 0.0 ? applied_of(k - delay_samples_ - 1) : after;
        // chatter_applied runs over c_0, c_1, .. in the order they act, not over what acts at t_k
        // (the zeros before t_0 + d are no command): a pure delay leaves it equal to `chatter`.
        metrics_.add_applied(applied_of(k), na_, clamped);
      }
      if (k % opt_.log_every == 0) log_row(t, s, xc, u);
      if (k == K) break;
      if (opt_.max_seconds > 0.0) check_clock(t);
      if (opt_.actuator && delay_rest_ > 0.0) {
        // The applied command changes at t_k + r: stop there and re-initialise.
        held_ = ua_;
        integrator.reset(t, s, reuse ? std::min(h_next, delay_rest_) : 0.0);
        advance(integrator, t, t + delay_rest_, s);
        plant_.normalise(s);
        held_ = after;
        integrator.reset(t + delay_rest_, s, reuse ? std::min(integrator.restart_step(), T - delay_rest_) : 0.0);
        advance(integrator, t + delay_rest_, static_cast<double>(k + 1) * T, s);
      } else {
        held_ = after;
        integrator.reset(t, s, reuse ? std::min(h_next, T) : 0.0);
        advance(integrator, t, static_cast<double>(k + 1) * T, s);
      }
      plant_.normalise(s);
      h_next = integrator.restart_step();
      for (int j = 0; j < nx_; ++j) xc[j] = xc_next[j];
    }
    result_.stats = integrator.stats();
  }

  // -- continuous time ------------------------------------------------------------------------
  static void continuous_rhs(double t, const double* w, double* w_dot, void* self) {
    auto* r = static_cast<Runner*>(self);
    if (r->opt_.max_seconds > 0.0 && (++r->rhs_calls_ & 63) == 0) r->check_clock(t);
    continuous_closed_loop_rhs(r->loop_, t, w, w_dot);
  }

  void run_continuous() {
    const double dt = opt_.log_period;
    const long J = static_cast<long>(std::floor(opt_.t_final / dt * (1.0 + 1e-9)));
    if (keeps_rows()) result_.data.reserve(static_cast<std::size_t>(J + 1) * result_.columns.size());
    const int nw = ns_ + nx_;
    OdeIntegrator integrator(nw, &Runner::continuous_rhs, this, opt_.integrator);
    double w[3 * kMaxState], y[kMaxState], xc_dot[2 * kMaxState];
    for (int j = 0; j < ns_; ++j) w[j] = loop_.s0(j);
    plant_.normalise(w);
    exact_measurement(plant_, w, y);
    loop_.controller->init(0.0, y, w + ns_);
    integrator.reset(0.0, w);
    Vec u;
    for (long j = 0; j <= J; ++j) {
      const double t = static_cast<double>(j) * dt;
      if (j > 0) {
        if (opt_.max_seconds > 0.0) check_clock(t - dt);
        advance(integrator, t - dt, t, w);
      }
      exact_measurement(plant_, w, y);
      plant_.velocity(w, v_);
      loop_.controller->derivative(t, y, v_, w + ns_, u, xc_dot);
      plant_.actuator_command(y, u, c_);
      ++result_.samples;
      if (!check(t, w, y, u)) break;
      metrics_.add_command(c_, na_);
      log_row(t, w, w + ns_, u);
    }
    result_.stats = integrator.stats();
  }

  // -- shared ---------------------------------------------------------------------------------
  bool keeps_rows() const { return !loop_.sink && opt_.keep_rows; }

  // The budget. Steps: SUNDIALS' own limit per advance_to is set to what is left of the run's,
  // so a runaway sample stops at the budget, not at the 500 000 steps of IntegratorOptions.
  /// advance_to(t1) from t0 within the step budget.
  void advance(OdeIntegrator& integrator, double t0, double t1, double* y) {
    if (opt_.max_steps <= 0) return integrator.advance_to(t1, y);
    const long left = opt_.max_steps - integrator.stats().steps;
    if (left <= 0) throw budget_exhausted(integrator, t0);
    integrator.set_max_steps(std::min(opt_.integrator.max_steps, left));
    try {
      integrator.advance_to(t1, y);
    } catch (const IntegrationError& e) {
      // CV_TOO_MUCH_WORK and ARK_TOO_MUCH_WORK are both -1: the limit just set was reached.
      if (e.flag() == -1 && integrator.stats().steps >= opt_.max_steps) throw budget_exhausted(integrator, e.t());
      throw;
    }
  }
  BudgetExceeded budget_exhausted(const OdeIntegrator& integrator, double t) {
    result_.stats = integrator.stats();
    return {"budget exceeded (simulation.max_steps " + std::to_string(opt_.max_steps) + ")", t};
  }
  void check_clock(double t) const {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() <= opt_.max_seconds) return;
    std::ostringstream os;
    os << "budget exceeded (simulation.max_seconds " << opt_.max_seconds << ")";
    throw BudgetExceeded{os.str(), t};
  }

  void measure(const double* s, double* y) {
    if (loop_.measurement_error) {  // the trace's row for this sample, after quantisation, before re-normalisation
      if (loop_.sensor) loop_.sensor->measure(s, y);
      else
        for (int j = 0; j < plant_.coordinate_count(); ++j) y[j] = s[j];
      if (const double* w = loop_.measurement_error->at(sample_, error_cursor_))
        for (int j = 0; j < plant_.coordinate_count(); ++j) y[j] += w[j];
      plant_.normalise(y);
      return;
    }
    if (!loop_.sensor) return exact_measurement(plant_, s, y);
    loop_.sensor->measure(s, y);
    plant_.normalise(y);  // the measured quaternion is re-normalised (docs/model.md §3)
  }

  bool check(double t, const double* s, const double* y, const Vec& u) {
    for (int j = 0; j < ns_; ++j)
      if (!std::isfinite(s[j]) || std::abs(s[j]) > opt_.divergence_limit) {
        result_.outcome = Outcome::diverged;
        result_.status = at_time("diverged (plant state beyond " + std::to_string(opt_.divergence_limit) + ")", t);
        return false;
      }
    if (!u.allFinite()) {
      result_.outcome = Outcome::diverged;
      result_.status = at_time("diverged (non-finite command)", t);
      return false;
    }
    if (opt_.min_singular_value > 0.0 && plant_.min_singular_value(y) < opt_.min_singular_value) {
      result_.outcome = Outcome::singularity;
      result_.status = at_time("singularity", t);
      return false;
    }
    return true;
  }

  void log_row(double t, const double* s, const double* xc, const Vec& u) {
    loop_.motion->evaluate(t, d_);
    plant_.configuration(s, X_);
    for (int i = 0; i < L_.l; ++i) X_.Q[i] = X_.Q[i].in_hemisphere_of(d_.X_d.Q[i]);
    controllers::ErrorTerms e_d, e_e;
    controllers::error_between(X_, d_.X_d, L_, e_d);
    ++result_.rows;
    if (!loop_.sink && !opt_.keep_rows) {
      // Metrics only (a sweep, a tuning, a margin run): the row itself, the observer error and
      // V are computed for nobody; the metrics need e_d alone.
      metrics_.add_tracking(e_d.e.head(L_.n).norm(), e_d.e.tail(3 * L_.l).norm());
      return;
    }
    row_.clear();
    auto& row = row_;
    row.push_back(t);
    for (int j = 0; j < L_.p(); ++j) row.push_back(e_d.e(j));
    if (of_) {
      of_->estimated_configuration(xc, X_e_);
      controllers::error_between(X_, X_e_, L_, e_e);
      for (int j = 0; j < L_.p(); ++j) row.push_back(e_e.e(j));
    }
    for (int j = 0; j < L_.p(); ++j) row.push_back(u(j));
    if (plant_.logs_actuator_command())
      for (int j = 0; j < na_; ++j) row.push_back(c_[j]);
    if (of_) {
      plant_.evaluate_inertia(s, *point_);  // V needs M only, not the terms of C
      const controllers::LyapunovInputs in{&L_, &of_->gains(), &d_, &X_, &v_, &X_e_, &of_->estimated_velocity(), &point_->M};
      row.push_back(controllers::lyapunov_V(in));
    }
    if (opt_.actuator)
      for (int j = 0; j < na_; ++j) row.push_back(ua_[j]);
    if (loop_.sink) loop_.sink->row(row.data(), row.size());
    else if (opt_.keep_rows)
      result_.data.insert(result_.data.end(), row.begin(), row.end());
    metrics_.add_tracking(e_d.e.head(L_.n).norm(), e_d.e.tail(3 * L_.l).norm());
  }

  ClosedLoop& loop_;
  const LoopOptions& opt_;
  const systems::MechanicalSystem& plant_;
  systems::Layout L_;
  int ns_, na_, nx_;
  const controllers::Observer* of_;
  std::unique_ptr<systems::ModelPoint> point_;
  MetricsAccumulator metrics_;
  RunResult result_;
  std::vector<double> row_;
  trajectory::DesiredState d_;
  systems::Configuration X_, X_e_;
  Vec v_;
  double c_[kMaxP] = {};
  std::chrono::steady_clock::time_point start_;
  long rhs_calls_ = 0;
  const double* held_ = c_;  ///< what the plant receives over the current stretch
  // actuator (sampled data): the applied commands still in flight, a ring of m + 2 samples
  long delay_samples_ = 0;   ///< m = floor(d / T)
  double delay_rest_ = 0.0;  ///< r = d - m T
  std::vector<double> inflight_;
  const double* ua_ = c_;         ///< the applied command acting at the current sample instant
  long sample_ = 0;               ///< the control sample being measured (for the measurement error trace)
  std::size_t error_cursor_ = 0;  ///< where the trace's lookup stands
};

/// The plant with a held command, for sample_step.
struct HeldCommand {
  const systems::MechanicalSystem* plant;
  double c[kMaxP];
  static void rhs(double t, const double* s, double* s_dot, void* self) {
    auto* h = static_cast<HeldCommand*>(self);
    h->plant->rhs(t, s, h->c, s_dot);
  }
};

}  // namespace

void continuous_closed_loop_rhs(ClosedLoop& loop, double t, const double* w, double* w_dot) {
  const systems::MechanicalSystem& plant = *loop.plant;
  const int ns = plant.state_size();
  double y[kMaxState], c[kMaxP];
  exact_measurement(plant, w, y);
  Vec v, u;
  plant.velocity(w, v);
  loop.controller->derivative(t, y, v, w + ns, u, w_dot + ns);
  plant.actuator_command(y, u, c);
  plant.rhs(t, w, c, w_dot);
}

void sample_step(ClosedLoop& loop, double t, double T, const IntegratorOptions& options, double* s, double* xc) {
  double y[kMaxState], c[kMaxP];
  exact_measurement(*loop.plant, s, y);
  sample_step_measured(loop, t, T, options, y, s, xc, c);
}

void sample_step_measured(ClosedLoop& loop, double t, double T, const IntegratorOptions& options, const double* y_raw, double* s,
                          double* xc, double* c) {
  const systems::MechanicalSystem& plant = *loop.plant;
  const int ns = plant.state_size(), nx = loop.controller->state_size();
  double y[kMaxState], xc_next[2 * kMaxState];
  for (int j = 0; j < plant.coordinate_count(); ++j) y[j] = y_raw[j];
  plant.normalise(y);  // as run() re-normalises the measured quaternion
  Vec v, u;
  HeldCommand held{&plant, {}};
  control_sample(loop, t, T, y, s, xc, v, u, xc_next, held.c);
  for (int j = 0; j < plant.actuator_count(); ++j) c[j] = held.c[j];
  OdeIntegrator integrator(ns, &HeldCommand::rhs, &held, options);
  integrator.reset(t, s);
  integrator.advance_to(t + T, s);
  plant.normalise(s);
  for (int j = 0; j < nx; ++j) xc[j] = xc_next[j];
}

void split_delay(double T, double d, long& m, double& r) {
  double whole = std::floor(d / T);
  r = d - whole * T;
  if (r > T * (1.0 - 1e-9)) {
    whole += 1.0;
    r = 0.0;
  }
  if (r < T * 1e-9) r = 0.0;
  m = static_cast<long>(whole);
}

long commands_in_flight(double T, double d) {
  long m = 0;
  double r = 0.0;
  split_delay(T, d, m, r);
  return r > 0.0 ? m + 1 : m;
}

void sample_command(ClosedLoop& loop, double t, double T, const double* s, const double* xc, double* c) {
  double y[kMaxState], xc_next[2 * kMaxState];
  exact_measurement(*loop.plant, s, y);
  Vec v, u;
  control_sample(loop, t, T, y, s, xc, v, u, xc_next, c);
}

void delayed_sample_step(ClosedLoop& loop, double t, double T, double d, const IntegratorOptions& options, double* s, double* xc,
                         double* inflight, const double* applied, double* command, const double* gain) {
  double y[kMaxState], c[kMaxP];
  exact_measurement(*loop.plant, s, y);
  delayed_sample_step_measured(loop, t, T, d, options, y, s, xc, inflight, c, applied, gain);
  if (command) std::copy(c, c + loop.plant->actuator_count(), command);
}

void delayed_sample_step_measured(ClosedLoop& loop, double t, double T, double d, const IntegratorOptions& options,
                                  const double* y_raw, double* s, double* xc, double* inflight, double* c, const double* applied,
                                  const double* gain) {
  const systems::MechanicalSystem& plant = *loop.plant;
  const int ns = plant.state_size(), nx = loop.controller->state_size(), na = plant.actuator_count();
  long m = 0;
  double r = 0.0;
  split_delay(T, d, m, r);
  const long nb = r > 0.0 ? m + 1 : m;
  double y[kMaxState], xc_next[2 * kMaxState];
  for (int j = 0; j < plant.coordinate_count(); ++j) y[j] = y_raw[j];
  plant.normalise(y);  // as run() re-normalises the measured quaternion
  Vec v, u;
  std::vector<double> seq(static_cast<std::size_t>((nb + 1) * na));  // in flight, then this sample's command
  std::copy(inflight, inflight + nb * na, seq.begin());
  control_sample(loop, t, T, y, s, xc, v, u, xc_next, seq.data() + nb * na);
  std::copy(seq.data() + nb * na, seq.data() + (nb + 1) * na, c);
  if (gain)
    for (int j = 0; j < na; ++j) seq[static_cast<std::size_t>(nb * na + j)] *= gain[j];
  if (applied) std::copy(applied, applied + na, seq.begin() + nb * na);
  HeldCommand held{&plant, {}};
  OdeIntegrator integrator(ns, &HeldCommand::rhs, &held, options);
  double t0 = t;
  const double* next = seq.data();
  if (r > 0.0) {
    std::copy(next, next + na, held.c);
    integrator.reset(t, s);
    integrator.advance_to(t + r, s);
    plant.normalise(s);
    t0 = t + r;
    next += na;
  }
  std::copy(next, next + na, held.c);
  integrator.reset(t0, s);
  integrator.advance_to(t + T, s);
  plant.normalise(s);
  std::copy(seq.begin() + na, seq.end(), inflight);
  for (int j = 0; j < nx; ++j) xc[j] = xc_next[j];
}

std::vector<std::string> csv_columns(const systems::MechanicalSystem& plant, bool has_observer, bool has_actuator) {
  const int p = plant.layout().p();
  std::vector<std::string> cols{"t"};
  for (int j = 1; j <= p; ++j) cols.push_back("ed_" + std::to_string(j));
  if (has_observer)
    for (int j = 1; j <= p; ++j) cols.push_back("ee_" + std::to_string(j));
  for (int j = 1; j <= p; ++j) cols.push_back("u_" + std::to_string(j));
  if (plant.logs_actuator_command())
    for (int j = 1; j <= plant.actuator_count(); ++j) cols.push_back("tau_" + std::to_string(j));
  if (has_observer) cols.push_back("V");
  if (has_actuator) {
    const std::string prefix = plant.logs_actuator_command() ? "taua_" : "ua_";
    for (int j = 1; j <= plant.actuator_count(); ++j) cols.push_back(prefix + std::to_string(j));
  }
  return cols;
}

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::ok:
      return "ok";
    case Outcome::diverged:
      return "diverged";
    case Outcome::integrator_failure:
      return "integrator failure";
    case Outcome::singularity:
      return "singularity";
    case Outcome::budget_exceeded:
      return "budget exceeded";
    case Outcome::invalid_input:
      return "invalid input";
  }
  return "?";
}

RunResult run(ClosedLoop& loop, const LoopOptions& options) { return Runner(loop, options).run(); }

}  // namespace ofc::simulation
