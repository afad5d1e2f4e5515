#pragma once
/// The full one-sample map F of a sampled-data loop at rest after the end of its motion, the object
/// `ofc certify` certifies (docs/reference/certify.md; beyond the paper):
///   w_k+1 = F(w_k, m_k),
/// w = [s; xc; commands in flight] (the plant state, the controller state, and with an actuator
/// delay d the commands computed before t_k that still act on [t_k, t_k+1), oldest first, section
/// "actuator" of docs/model.md), m the measurement error added to the plant's coordinates before
/// the controller reads them (re-normalised as `simulate` re-normalises a measured quaternion).
/// One step is the very code `simulate` runs (simulation::sample_step_measured, or
/// delayed_sample_step_measured with a delay): the controller, the forward-Euler observer, the
/// plant integrated by SUNDIALS with the command held. Left out, and said so by `certify`: the
/// actuator's limit and rate limit (a clamped loop is not this map), and the quantiser's
/// discontinuity (its error is part of m, |m_i| <= q_i / 2).
///
/// States are handled in the chart of stability/chart.hpp about a base point: Euclidean
/// coordinates except 3 per unit quaternion (plant attitudes, the observer's Q_e), so that the
/// norm direction of a quaternion is not a coordinate.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "scenario/assembly.hpp"
#include "stability/chart.hpp"

namespace ofc::controllers {
class OutputFeedback;
}

namespace ofc::stability {

class OneSampleMap {
 public:
  /// For `setup` (sampled data, T > 0); the integrator's tolerances tightened to at most
  /// rtol, atol so that central differences of the map are accurate. The output-feedback
  /// observer is replaced by one that starts exact (v_e = 0), as stability::linearise does.
  OneSampleMap(scenario::Setup& setup, double rtol = 1e-12, double atol = 1e-14);
  ~OneSampleMap();
  OneSampleMap(const OneSampleMap&) = delete;
  OneSampleMap& operator=(const OneSampleMap&) = delete;

  int size() const { return nw_; }                ///< entries of w
  int dimension() const { return chart_.dim(); }  ///< chart coordinates of w
  int measurements() const { return nc_; }        ///< entries of m (the sensor's channels)
  int plant_dimension() const {
    return plant_dim_;
  }  ///< chart coordinates of the plant and controller part (without commands in flight)
  int commands_in_flight() const { return static_cast<int>(inflight_); }
  double rest_time() const { return t_; }  ///< [s] the motion rests from here on (its duration)
  double period() const { return T_; }
  bool has_observer() const { return of_ != nullptr; }
  const detail::Chart& chart() const { return chart_; }

  /// The nominal rest point: the end pose in the controller's view (tracked from the initial
  /// configuration), at rest, the controller initialised there, commands in flight equal to the
  /// command it computes there. Not a fixed point when there is model error.
  std::vector<double> nominal_rest() const;

  /// next = F(w, m) (m: `measurements()` values, nullptr = 0), and the command computed in the sample.
  void step(const std::vector<double>& w, const double* m, std::vector<double>& next, double* command = nullptr);

  /// The logged errors at w: x~_d (n), eps~_d of each body (3 l), e_e (p, output feedback only),
  /// against the desired state at rest, as `simulate` logs them.
  Eigen::VectorXd errors(const std::vector<double>& w) const;
  int position_errors() const;  ///< n
  int attitude_errors() const;  ///< 3 l
  int estimate_errors() const;  ///< p or 0

  /// zeta (33) at w: [sigma_d; e_d; sigma_e; e_e] with the output-feedback controller (4p), and
  /// [sigma_d; e_d] (2p) with the passivity baseline (no observer: no sigma_e, e_e).
  Eigen::VectorXd zeta(const std::vector<double>& w);

 private:
  scenario::Setup& setup_;
  const systems::MechanicalSystem& plant_;
  std::unique_ptr<controllers::OutputFeedback> exact_observer_;
  controllers::Controller* controller_ = nullptr;
  const controllers::OutputFeedback* of_ = nullptr;
  simulation::ClosedLoop loop_;
  simulation::IntegratorOptions integ_;
  int ns_ = 0, nc_ = 0, na_ = 0, nx_ = 0, nw_ = 0, plant_dim_ = 0;
  long inflight_ = 0;
  double t_ = 0, T_ = 0, delay_ = 0;
  detail::Chart chart_;
  std::vector<double> y_end_;
  trajectory::DesiredState desired_;
  std::unique_ptr<systems::ModelPoint> point_;
};

}  // namespace ofc::stability
