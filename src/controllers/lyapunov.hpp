#pragma once
/// The Lyapunov function (B1) of Theorem 1, from the true plant state:
///   V = 1/2 sigma_d' M sigma_d + 1/2 sigma_e' M sigma_e + 1/2 x~_d' K_pX x~_d
///       + sum_i k_pOi [(1 - eta~_di)^2 + |eps~_di|^2] + 1/2 x~_e' L_pX x~_e
///       + sum_i l_pOi [(1 - eta~_ei)^2 + |eps~_ei|^2],
/// sigma_d = v_r - v (28), sigma_e = v_o - v (29), with M the plant's inertia at the true state,
/// v the true velocity, v_e the observer's estimate and v_d from the true attitude.
#include "controllers/controller.hpp"

namespace ofc::controllers {

struct LyapunovInputs {
  const systems::Layout* L;
  const Gains* gains;
  const trajectory::DesiredState* desired;
  const systems::Configuration* X;    ///< true configuration (quaternions in the hemisphere of Q_d)
  const Vec* v;                       ///< true velocity
  const systems::Configuration* X_e;  ///< observer's x_e, Q_e
  const Vec* v_e;                     ///< observer's velocity estimate
  const Mat* M;                       ///< plant inertia at the true state
};

double lyapunov_V(const LyapunovInputs& in);

/// zeta has 4p entries: more than Vec holds (kMaxP) as soon as p > kMaxP / 4.
using Zeta = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4 * kMaxP, 1>;

/// The closed-loop state zeta = [sigma_d; e_d; sigma_e; e_e] (33) at the same point.
Zeta closed_loop_state(const LyapunovInputs& in);

}  // namespace ofc::controllers
