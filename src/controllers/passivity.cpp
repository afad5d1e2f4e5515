#include "controllers/passivity.hpp"

#include "math/blocks.hpp"

namespace ofc::controllers {

Passivity::Passivity(const systems::MechanicalSystem& model, const trajectory::DesiredMotion& motion, Gains gains,
                     VelocitySource source, double filter_tau)
    : model_(model), motion_(motion), gains_(std::move(gains)), estimator_(model, source, filter_tau), L_(model.layout()),
      point_(model.make_point()) {}

const double* Passivity::prepare(double t, const double* y) {
  motion_.evaluate(t, d_);
  // The estimator works on coordinates whose quaternions sit in the hemisphere of Q_d, which
  // moves continuously: a sign flip between samples would make the filter see a jump of 2.
  const int nc = model_.coordinate_count();
  for (int j = 0; j < nc; ++j) y_aligned_[j] = y[j];
  model_.align_coordinates(y_aligned_, d_.X_d);
  model_.configuration(y_aligned_, X_);
  for (int i = 0; i < L_.l; ++i) X_.Q[i] = X_.Q[i].in_hemisphere_of(d_.X_d.Q[i]);
  return y_aligned_;
}

void Passivity::init(double t0, const double* y0, double* xc) { estimator_.init(prepare(t0, y0), xc); }

void Passivity::control_law(Vec& u) {
  const int n = L_.n, l = L_.l, p = L_.p();
  const Gains& G = gains_;
  ErrorTerms e_d;
  error_between(X_, d_.X_d, L_, e_d);  // (11)
  Vec v_d, a_d;
  desired_velocity(d_, X_, L_, v_d, a_d);
  const Vec v_r = v_d + G.Lambda_d.cwiseProduct(e_d.e);

  // de_d/dt at v^: for Q~_d = Q^-1 * Q_d the relative rate in the body frame is w_d - w^ (A5).
  const Vec v_tilde = v_d - v_hat_;
  Vec e_d_dot(p);
  e_d_dot.head(n) = v_tilde.head(n);
  for (int i = 0; i < l; ++i)
    e_d_dot.segment<3>(n + 3 * i) = propagation(e_d.Q_err[i], v_tilde.segment<3>(n + 3 * i)).eps;  // (A5)
  const Vec v_r_dot = a_d + apply_S_O(v_tilde, n, l, v_d) + G.Lambda_d.cwiseProduct(e_d_dot);      // (9)

  model_.evaluate(y_aligned_, *point_);
  Mat C;
  model_.C(*point_, v_hat_, C);
  Vec f;
  model_.compensation(*point_, v_hat_, f);  // friction the model knows, at v^ (docs/reference/scenario.md)
  u = point_->M * v_r_dot + C * v_r + G.Kv.cwiseProduct(v_r - v_hat_) + G.Kp.cwiseProduct(e_d.e) + point_->g + f;  // (37)/(42)
}

void Passivity::sample(double t, double T, const double* y, const Vec& v_true, const double* xc, Vec& u, double* xc_next) {
  estimator_.sample(T, prepare(t, y), v_true, xc, v_hat_, xc_next);
  control_law(u);
}

void Passivity::derivative(double t, const double* y, const Vec& v_true, const double* xc, Vec& u, double* xc_dot) {
  estimator_.derivative(prepare(t, y), v_true, xc, v_hat_, xc_dot);
  control_law(u);
}

}  // namespace ofc::controllers
