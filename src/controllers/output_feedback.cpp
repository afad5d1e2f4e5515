#include "controllers/output_feedback.hpp"

#include <Eigen/Cholesky>

#include "math/blocks.hpp"

namespace ofc::controllers {

OutputFeedback::OutputFeedback(const systems::MechanicalSystem& model, const trajectory::DesiredMotion& motion, Gains gains,
                               Vec v_e0, std::optional<systems::Configuration> X_e0)
    : model_(model), motion_(motion), gains_(std::move(gains)), v_e0_(std::move(v_e0)), X_e0_(std::move(X_e0)),
      L_(model.layout()), point_(model.make_point()) {
  if (v_e0_.size() == 0) v_e0_.setZero(L_.p());
}

void OutputFeedback::estimated_configuration(const double* xc, systems::Configuration& X_e) const {
  const int p = L_.p();
  X_e.x = Eigen::Map<const Vec>(xc + p, L_.n);
  for (int i = 0; i < L_.l; ++i) X_e.Q[i] = Quaternion::from_vector(Eigen::Map<const Eigen::Vector4d>(xc + p + L_.n + 4 * i));
}

void OutputFeedback::init(double t0, const double* y0, double* xc) {
  // x_e(0), Q_e(0): the first measurement, in the hemisphere of Q_d(0); then e_e(0) = 0 and (24)
  // gives z(0) = M (v_e(0) + Lambda_e e_e) + L_v e_e = M v_e(0).
  motion_.evaluate(t0, d_);
  model_.configuration(y0, X_);
  const int p = L_.p();
  Eigen::Map<Vec>(xc + p, L_.n) = X_.x;
  for (int i = 0; i < L_.l; ++i)
    Eigen::Map<Eigen::Vector4d>(xc + p + L_.n + 4 * i) = X_.Q[i].in_hemisphere_of(d_.X_d.Q[i]).to_vector();
  model_.evaluate(y0, *point_);
  if (!X_e0_) {
    Eigen::Map<Vec>(xc, p) = point_->M * v_e0_;
    return;
  }
  // A given estimate (as stored: its hemisphere is part of e_e(0)); z(0) from (24):
  // z = M (v_e + Lambda_e e_e) + L_v e_e.
  Eigen::Map<Vec>(xc + p, L_.n) = X_e0_->x;
  for (int i = 0; i < L_.l; ++i) Eigen::Map<Eigen::Vector4d>(xc + p + L_.n + 4 * i) = X_e0_->Q[i].to_vector();
  for (int i = 0; i < L_.l; ++i) X_.Q[i] = X_.Q[i].in_hemisphere_of(d_.X_d.Q[i]);
  error_between(X_, *X_e0_, L_, terms_.e_e);
  const Vec& e_e = terms_.e_e.e;
  Eigen::Map<Vec>(xc, p) = point_->M * (v_e0_ + gains_.Lambda_e.cwiseProduct(e_e)) + gains_.Lv.cwiseProduct(e_e);
}

void OutputFeedback::compute(double t, const double* y, const double* xc, Vec& u, double* xc_dot) {
  const int n = L_.n, l = L_.l, p = L_.p();
  const Gains& G = gains_;
  motion_.evaluate(t, d_);
  model_.configuration(y, X_);
  for (int i = 0; i < l; ++i) X_.Q[i] = X_.Q[i].in_hemisphere_of(d_.X_d.Q[i]);
  estimated_configuration(xc, X_e_);

  error_between(X_, d_.X_d, L_, terms_.e_d);     // e_d  (11), (12), (14)
  error_between(X_, X_e_, L_, terms_.e_e);       // e_e  (13), (15)
  error_between(X_e_, d_.X_d, L_, terms_.e_de);  // e_de (18), (19)
  const Vec& e_d = terms_.e_d.e;
  const Vec& e_e = terms_.e_e.e;
  const Vec& e_de = terms_.e_de.e;

  model_.evaluate(y, *point_);
  const Mat& M = point_->M;
  const Eigen::LDLT<Mat> M_ldlt(M);
  const Eigen::Map<const Vec> z(xc, p);
  terms_.v_e = M_ldlt.solve(z - G.Lv.cwiseProduct(e_e)) - G.Lambda_e.cwiseProduct(e_e);  // (24)
  const Vec& v_e = terms_.v_e;

  Vec v_d, a_d;
  desired_velocity(d_, X_, L_, v_d, a_d);
  terms_.v_r = v_d + G.Lambda_d.cwiseProduct(e_de);  // (20)
  terms_.v_o = v_e + G.Lambda_e.cwiseProduct(e_e);   // (21)
  const Vec& v_r = terms_.v_r;
  const Vec& v_o = terms_.v_o;

  // de_de/dt from v_e, the measured attitude and the desired motion: for Q~_de = Q_e^-1 * Q_d the
  // relative rate in the estimate's frame is R_e^T (w_d^0 - R w_e), by (A4)-(A5).
  Vec e_de_dot(p);
  e_de_dot.head(n) = d_.x_dot - v_e.head(n);
  for (int i = 0; i < l; ++i) {
    const int o = n + 3 * i;
    const Vector3d w_e_0 = X_.Q[i].rotation_matrix() * v_e.segment<3>(o);
    const Vector3d w_rel = X_e_.Q[i].rotation_matrix().transpose() * (d_.omega_0[i] - w_e_0);
    e_de_dot.segment<3>(o) = propagation(terms_.e_de.Q_err[i], w_rel).eps;  // (A5)
    if (xc_dot) {
      const Quaternion Q_e_dot = derivative_base_rate(X_e_.Q[i], w_e_0);  // Qdot_e = 1/2 {0, R w_e} * Q_e
      Eigen::Map<Eigen::Vector4d>(xc_dot + p + n + 4 * i) = Q_e_dot.to_vector();
    }
  }
  const Vec a_r = a_d + G.Lambda_d.cwiseProduct(e_de_dot);                                   // (23)
  const Vec A_Lambda_e_e_e = apply_A(terms_.e_e.Q_err, n, l, G.Lambda_e.cwiseProduct(e_e));  // (25)

  Mat C_o, C_r;
  model_.C(*point_, v_o, C_o);
  const Vec M_a_r = M * a_r;
  const Vec C_o_v_r = C_o * v_r;
  Vec f;
  model_.compensation(*point_, v_e, f);  // friction the model knows, at the estimate (docs/reference/scenario.md)
  u = M_a_r + C_o_v_r + G.Kv.cwiseProduct(v_r - v_o) + G.Kp.cwiseProduct(e_d) + point_->g + f;  // (22)

  if (xc_dot) {
    model_.C(*point_, v_r, C_r);
    Eigen::Map<Vec>(xc_dot, p) = M_a_r - G.Lp.cwiseProduct(e_e) - G.Lv.cwiseProduct(A_Lambda_e_e_e) + G.Kp.cwiseProduct(e_d) +
                                 C_o_v_r + C_r.transpose() * v_o;  // (24)
    Eigen::Map<Vec>(xc_dot + p, n) = v_e.head(n);                  // xdot_e
  }
}

void OutputFeedback::sample(double t, double T, const double* y, const Vec& /*v_true*/, const double* xc, Vec& u,
                            double* xc_next) {
  const int size = state_size();
  double xc_dot[kMaxP + kMaxP + 4 * kMaxL];
  compute(t, y, xc, u, xc_dot);
  for (int j = 0; j < size; ++j) xc_next[j] = xc[j] + T * xc_dot[j];  // forward Euler (docs/model.md §3)
  // Re-normalise Q_e after each update: otherwise its norm drifts and V (B1) stops at a floor.
  for (int i = 0; i < L_.l; ++i) Eigen::Map<Eigen::Vector4d>(xc_next + L_.p() + L_.n + 4 * i).normalize();
}

void OutputFeedback::derivative(double t, const double* y, const Vec& /*v_true*/, const double* xc, Vec& u, double* xc_dot) {
  compute(t, y, xc, u, xc_dot);
}

}  // namespace ofc::controllers
