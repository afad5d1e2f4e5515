#include "controllers/controller.hpp"

namespace ofc::controllers {

void error_between(const systems::Configuration& a, const systems::Configuration& b, const systems::Layout& L, ErrorTerms& out) {
  out.e.resize(L.p());
  out.e.head(L.n) = b.x - a.x;
  for (int i = 0; i < L.l; ++i) {
    out.Q_err[i] = a.Q[i].inverse() * b.Q[i];  // (14), (15), (19)
    out.e.segment<3>(L.n + 3 * i) = out.Q_err[i].eps;
  }
}

void desired_velocity(const trajectory::DesiredState& d, const systems::Configuration& X, const systems::Layout& L, Vec& v_d,
                      Vec& a_d) {
  v_d.resize(L.p());
  a_d.resize(L.p());
  v_d.head(L.n) = d.x_dot;
  a_d.head(L.n) = d.x_ddot;
  for (int i = 0; i < L.l; ++i) {
    const Matrix3d R = X.Q[i].rotation_matrix();
    v_d.segment<3>(L.n + 3 * i) = R.transpose() * d.omega_0[i];      // (6)
    a_d.segment<3>(L.n + 3 * i) = R.transpose() * d.omega_dot_0[i];  // (8): S(w_d) R^T w_d^0 = 0
  }
}

}  // namespace ofc::controllers
