#include "stability/one_sample_map.hpp"

#include <algorithm>
#include <stdexcept>

#include "controllers/lyapunov.hpp"
#include "controllers/output_feedback.hpp"
#include "stability/bounds.hpp"
#include "stability/linearisation.hpp"

namespace ofc::stability {

namespace {

/// The quaternion blocks of w: the plant's attitudes, then the observer's Q_e (output feedback).
std::vector<int> quaternion_offsets(const scenario::Setup& setup) {
  std::vector<int> q = setup.plant->quaternion_blocks();
  if (setup.controller->has_observer())  // the output-feedback law: its Q_e blocks too
    for (int i = 0; i < setup.plant->layout().l; ++i)
      q.push_back(setup.plant->state_size() + setup.plant->layout().p() + setup.plant->layout().n + 4 * i);
  return q;
}

int augmented_size(const scenario::Setup& setup) {
  const long nb = setup.options.actuator ? simulation::commands_in_flight(setup.options.T, setup.options.actuator->delay) : 0;
  return setup.plant->state_size() + setup.controller->state_size() + static_cast<int>(nb) * setup.plant->actuator_count();
}

}  // namespace

OneSampleMap::OneSampleMap(scenario::Setup& setup, double rtol, double atol)
    : setup_(setup), plant_(*setup.plant), chart_(augmented_size(setup), quaternion_offsets(setup)) {
  if (!(setup.options.T > 0.0)) throw std::invalid_argument("the one-sample map needs sampled data (sampling.period > 0)");
  ns_ = plant_.state_size(), nc_ = plant_.coordinate_count(), na_ = plant_.actuator_count();
  T_ = setup.options.T;
  t_ = setup.motion->duration();
  delay_ = setup.options.actuator ? setup.options.actuator->delay : 0.0;
  inflight_ = simulation::commands_in_flight(T_, delay_);
  controller_ = setup.controller.get();
  if (controller_->has_observer()) {  // output feedback: a copy whose observer the map can set exactly
    exact_observer_ = std::make_unique<controllers::OutputFeedback>(*setup.model, *setup.motion, setup.gains);
    controller_ = exact_observer_.get();
    of_ = exact_observer_.get();
  }
  nx_ = controller_->state_size();
  nw_ = ns_ + nx_ + static_cast<int>(inflight_) * na_;
  plant_dim_ = chart_.dim() - static_cast<int>(inflight_) * na_;
  loop_ = simulation::ClosedLoop{&plant_, setup.motion.get(), controller_, nullptr, StateVec()};
  integ_ = setup.options.integrator;
  integ_.rtol = std::min(integ_.rtol, rtol);
  integ_.atol = std::min(integ_.atol, atol);
  double y0[kMaxState];
  for (int j = 0; j < nc_; ++j) y0[j] = setup.s0(j);
  plant_.normalise(y0);
  y_end_ = coordinates_along_motion(*setup.model, *setup.motion, y0, 51).back();
  setup.motion->evaluate(t_, desired_);
  point_ = plant_.make_point();
}

OneSampleMap::~OneSampleMap() = default;

std::vector<double> OneSampleMap::nominal_rest() const {
  std::vector<double> w(nw_, 0.0);
  std::copy(y_end_.begin(), y_end_.end(), w.begin());
  controller_->init(t_, w.data(), w.data() + ns_);
  if (inflight_ > 0) {
    double c[kMaxP];
    auto loop = loop_;
    simulation::sample_command(loop, t_, T_, w.data(), w.data() + ns_, c);
    for (long b = 0; b < inflight_; ++b) std::copy(c, c + na_, w.begin() + ns_ + nx_ + b * na_);
  }
  return w;
}

void OneSampleMap::step(const std::vector<double>& w, const double* m, std::vector<double>& next, double* command) {
  next = w;
  double y[kMaxState], c[kMaxP];
  for (int j = 0; j < nc_; ++j) y[j] = w[j] + (m ? m[j] : 0.0);
  if (inflight_ > 0 || delay_ > 0.0)
    simulation::delayed_sample_step_measured(loop_, t_, T_, delay_, integ_, y, next.data(), next.data() + ns_,
                                             next.data() + ns_ + nx_, c);
  else
    simulation::sample_step_measured(loop_, t_, T_, integ_, y, next.data(), next.data() + ns_, c);
  if (command) std::copy(c, c + na_, command);
}

Eigen::VectorXd OneSampleMap::errors(const std::vector<double>& w) const {
  return logged_errors(plant_, of_, ns_, desired_.X_d, w.data());
}

int OneSampleMap::position_errors() const { return plant_.layout().n; }
int OneSampleMap::attitude_errors() const { return 3 * plant_.layout().l; }
int OneSampleMap::estimate_errors() const { return of_ ? plant_.layout().p() : 0; }

Eigen::VectorXd OneSampleMap::zeta(const std::vector<double>& w) {
  const systems::Layout L = plant_.layout();
  double c[kMaxP];
  simulation::sample_command(loop_, t_, T_, w.data(), w.data() + ns_, c);  // fills the observer's terms (v_e)
  systems::Configuration X, X_e;
  plant_.configuration(w.data(), X);
  for (int i = 0; i < L.l; ++i) X.Q[i] = X.Q[i].in_hemisphere_of(desired_.X_d.Q[i]);
  Vec v;
  plant_.velocity(w.data(), v);
  plant_.evaluate_inertia(w.data(), *point_);
  Vec v_e = v;
  if (of_) {
    of_->estimated_configuration(w.data() + ns_, X_e);
    v_e = of_->terms().v_e;
  } else {
    X_e = X;
  }
  controllers::Gains gains = setup_.gains;  // the passivity baseline has no Lambda_e: sigma_e is not used then
  if (gains.Lambda_e.size() != L.p()) gains.Lambda_e = Vec::Zero(L.p());
  const controllers::LyapunovInputs in{&L, &gains, &desired_, &X, &v, &X_e, &v_e, &point_->M};
  const controllers::Zeta z = controllers::closed_loop_state(in);
  return of_ ? Eigen::VectorXd(z) : Eigen::VectorXd(z.head(2 * L.p()));
}

}  // namespace ofc::stability
