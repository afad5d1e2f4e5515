#include "controllers/lyapunov.hpp"

namespace ofc::controllers {

namespace {
struct Sigmas {
  ErrorTerms e_d, e_e, e_de;
  Vec sigma_d, sigma_e;
};

Sigmas sigmas(const LyapunovInputs& in) {
  const systems::Layout& L = *in.L;
  Sigmas s;
  error_between(*in.X, in.desired->X_d, L, s.e_d);
  error_between(*in.X, *in.X_e, L, s.e_e);
  error_between(*in.X_e, in.desired->X_d, L, s.e_de);
  Vec v_d, a_d;
  desired_velocity(*in.desired, *in.X, L, v_d, a_d);
  s.sigma_d = v_d + in.gains->Lambda_d.cwiseProduct(s.e_de.e) - *in.v;     // (28)
  s.sigma_e = *in.v_e + in.gains->Lambda_e.cwiseProduct(s.e_e.e) - *in.v;  // (29)
  return s;
}
}  // namespace

double lyapunov_V(const LyapunovInputs& in) {
  const systems::Layout& L = *in.L;
  const Sigmas s = sigmas(in);
  const Gains& G = *in.gains;
  double V = 0.5 * s.sigma_d.dot(*in.M * s.sigma_d) + 0.5 * s.sigma_e.dot(*in.M * s.sigma_e);  // (B1)
  for (int j = 0; j < L.n; ++j) V += 0.5 * G.Kp(j) * s.e_d.e(j) * s.e_d.e(j) + 0.5 * G.Lp(j) * s.e_e.e(j) * s.e_e.e(j);
  for (int i = 0; i < L.l; ++i) {
    const int o = L.n + 3 * i;  // k_pOi, l_pOi: the block's (equal) diagonal entries
    const Quaternion& qd = s.e_d.Q_err[i];
    const Quaternion& qe = s.e_e.Q_err[i];
    V += G.Kp(o) * ((1.0 - qd.eta) * (1.0 - qd.eta) + qd.eps.squaredNorm());
    V += G.Lp(o) * ((1.0 - qe.eta) * (1.0 - qe.eta) + qe.eps.squaredNorm());
  }
  return V;
}

Zeta closed_loop_state(const LyapunovInputs& in) {
  const Sigmas s = sigmas(in);
  const int p = in.L->p();
  Zeta zeta(4 * p);
  zeta << s.sigma_d, s.e_d.e, s.sigma_e, s.e_e.e;  // (33)
  return zeta;
}

}  // namespace ofc::controllers
