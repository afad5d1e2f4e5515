#pragma once
/// The full-state passivity baseline (37)/(42) fed with a velocity estimate v^ (docs/model.md §2.2):
///
///   u = M vdot_r + C(X, v^) v_r + K_v (v_r - v^) + K_p e_d + g,   v_r = v_d + Lambda_d e_d,
///   vdot_r = a_d + S_O(v_d - v^) v_d + Lambda_d de_d/dt  (by (9); de_d/dt from (A4)-(A5) at v^).
/// With velocity `true` this is the ideal (unrealisable) full-state law.
#include <memory>

#include "controllers/controller.hpp"
#include "controllers/velocity_estimator.hpp"

namespace ofc::controllers {

class Passivity final : public Controller {
 public:
  Passivity(const systems::MechanicalSystem& model, const trajectory::DesiredMotion& motion, Gains gains, VelocitySource source,
            double filter_tau);

  int state_size() const override { return estimator_.state_size(); }
  void init(double t0, const double* y0, double* xc) override;
  void sample(double t, double T, const double* y, const Vec& v_true, const double* xc, Vec& u, double* xc_next) override;
  void derivative(double t, const double* y, const Vec& v_true, const double* xc, Vec& u, double* xc_dot) override;
  bool has_continuous_form() const override { return estimator_.source() != VelocitySource::difference; }

  /// v^ of the last evaluation.
  const Vec& v_hat() const { return v_hat_; }

 private:
  const double* prepare(double t, const double* y);  // desired motion, aligned y, configuration
  void control_law(Vec& u);

  const systems::MechanicalSystem& model_;
  const trajectory::DesiredMotion& motion_;
  Gains gains_;
  VelocityEstimator estimator_;
  systems::Layout L_;
  std::unique_ptr<systems::ModelPoint> point_;
  trajectory::DesiredState d_;
  systems::Configuration X_;
  double y_aligned_[kMaxState];
  Vec v_hat_;
};

}  // namespace ofc::controllers
