#pragma once
/// The paper's output-feedback controller: control law (22) with the velocity observer (24).
///
///   u    = M a_r + C(X, v_o) v_r + K_v (v_r - v_o) + K_p e_d + g                       (22)
///   zdot = M a_r - (L_p + L_v A(eta~_e, eps~_e) Lambda_e) e_e + K_p e_d
///          + C(X, v_o) v_r + C^T(X, v_r) v_o,   v_e = M^-1 (z - L_v e_e) - Lambda_e e_e   (24)
/// with v_r = v_d + Lambda_d e_de (20), v_o = v_e + Lambda_e e_e (21), a_r = a_d + Lambda_d de_de/dt (23).
/// Departures from the printed paper (docs/model.md §2.1): K_p e_d in (22) (printed K_v e_d); Q_e is
/// propagated with the base-frame rate R w_e, Qdot_e = 1/2 {0, R w_e} * Q_e, so that
/// Q~_e = Q^-1 * Q_e obeys (A4)-(A5) with w~_e = w_e - w. Only measured positions and attitudes
/// enter: never the true velocity.
///
/// Controller state xc = [z (p); x_e (n); Q_e (4 l)].
#include <memory>
#include <optional>

#include "controllers/controller.hpp"

namespace ofc::controllers {

/// Intermediate quantities of one evaluation, kept for logging and for V (B1).
struct ObserverTerms {
  Vec v_e;       ///< estimated velocity (24)
  Vec v_r, v_o;  ///< (20), (21)
  ErrorTerms e_d, e_e, e_de;
};

class OutputFeedback final : public Controller, public Observer {
 public:
  /// `model` is the controller's model (it may differ from the plant); `v_e0` the initial
  /// velocity estimate (size p; empty: zero); `X_e0` the initial estimate {x_e(0), Q_e(0)}
  /// (absent: the first measurement, e_e(0) = 0).
  OutputFeedback(const systems::MechanicalSystem& model, const trajectory::DesiredMotion& motion, Gains gains, Vec v_e0 = Vec(),
                 std::optional<systems::Configuration> X_e0 = std::nullopt);

  int state_size() const override { return L_.p() + L_.n + 4 * L_.l; }
  void init(double t0, const double* y0, double* xc) override;
  void sample(double t, double T, const double* y, const Vec& v_true, const double* xc, Vec& u, double* xc_next) override;
  void derivative(double t, const double* y, const Vec& v_true, const double* xc, Vec& u, double* xc_dot) override;
  const Observer* observer() const override { return this; }

  /// The terms of the last evaluation.
  const ObserverTerms& terms() const { return terms_; }
  const Gains& gains() const override { return gains_; }
  const Vec& estimated_velocity() const override { return terms_.v_e; }
  /// Offset in xc of Q_e of body i (x_e starts at p, z at 0).
  int q_e_offset(int i) const override { return L_.p() + L_.n + 4 * i; }
  /// Estimated configuration {x_e, Q_e} stored in xc.
  void estimated_configuration(const double* xc, systems::Configuration& X_e) const override;

 private:
  void compute(double t, const double* y, const double* xc, Vec& u, double* xc_dot);

  const systems::MechanicalSystem& model_;
  const trajectory::DesiredMotion& motion_;
  Gains gains_;
  Vec v_e0_;
  std::optional<systems::Configuration> X_e0_;
  systems::Layout L_;
  // Workspace, allocated once per run.
  std::unique_ptr<systems::ModelPoint> point_;
  trajectory::DesiredState d_;
  systems::Configuration X_, X_e_;
  ObserverTerms terms_;
};

}  // namespace ofc::controllers
