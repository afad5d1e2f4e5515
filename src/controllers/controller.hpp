#pragma once
/// What the closed loop sees of a controller, and the pieces both controllers share.
///
/// A controller is a per-run object (it owns its workspace; the system it uses is shared and
/// const). Its evolving state xc is a plain array owned by the loop: advanced once per sample
/// by `sample` (sampled data) or integrated with the plant from `derivative` (continuous time).
#include "systems/mechanical_system.hpp"
#include "trajectory/desired_motion.hpp"

namespace ofc::controllers {

/// Diagonals of the block-diagonal gain matrices, each of size p (docs/reference/scenario.md: a number times I, or
/// per-block values). K_p, K_v, Lambda_d for the control law; L_p, L_v, Lambda_e for the observer.
struct Gains {
  Vec Kp, Kv, Lambda_d;
  Vec Lp, Lv, Lambda_e;
};

/// Tracking/estimation errors in the stacked form (11): position part first, then eps of each body.
/// Also keeps the full error quaternions, whose scalar parts the observer and V need.
struct ErrorTerms {
  Vec e;                                  ///< size m = n + 3l
  std::array<Quaternion, kMaxL> Q_err{};  ///< the error quaternions
};

/// e = [x_b - x_a; eps of Q_a^-1 * Q_b] (12)-(15), (18)-(19).
void error_between(const systems::Configuration& a, const systems::Configuration& b, const systems::Layout& L, ErrorTerms& out);

/// v_d = [xdot_d; R^T w_d^0] (6)-(7) and a_d = [xddot_d; R^T wdot_d^0] (8) at the attitude X.
void desired_velocity(const trajectory::DesiredState& d, const systems::Configuration& X, const systems::Layout& L, Vec& v_d,
                      Vec& a_d);

/// What a controller with a velocity observer (24) lets the loop and the analyses read of it.
class Observer {
 public:
  /// Offset in xc of Q_e of body i.
  virtual int q_e_offset(int i) const = 0;
  /// Estimated configuration {x_e, Q_e} stored in xc.
  virtual void estimated_configuration(const double* xc, systems::Configuration& X_e) const = 0;
  /// v_e (24) of the last evaluation (sample or derivative).
  virtual const Vec& estimated_velocity() const = 0;
  virtual const Gains& gains() const = 0;

 protected:
  ~Observer() = default;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual int state_size() const = 0;
  /// Initial controller state from the first measurement y0 at t0.
  virtual void init(double t0, const double* y0, double* xc) = 0;
  /// Sampled data: u_k at t_k from y_k, and the state for t_k+1 = t_k + T.
  virtual void sample(double t, double T, const double* y, const Vec& v_true, const double* xc, Vec& u, double* xc_next) = 0;
  /// Continuous time: u(t) and xc_dot.
  virtual void derivative(double t, const double* y, const Vec& v_true, const double* xc, Vec& u, double* xc_dot) = 0;
  /// Whether derivative() exists: false for a law that is only defined on samples (a difference
  /// quotient over T), which the continuous-time linearisation of `check` and `loop` cannot take.
  virtual bool has_continuous_form() const { return true; }
  /// The observer whose state xc carries (the output-feedback controller), or nullptr.
  virtual const Observer* observer() const { return nullptr; }
  bool has_observer() const { return observer() != nullptr; }
};

}  // namespace ofc::controllers
