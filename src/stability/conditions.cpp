#include "stability/conditions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controllers/controller.hpp"
#include "controllers/lyapunov.hpp"

namespace ofc::stability {

// Worked example, the paper's spacecraft (docs/reference/scenario.md), by hand: Lambda_d = Lambda_e = 0.01 I,
// K_p = 1600 I, K_v = 35 I, L_p = 2400 I, L_v = 120 I, so k_pm = k_pM = 16, l_pm = 24; the
// controller's inertia diag{1.4, 0.882, 1.19} gives M_M = C_M = 1.4; v_dM = 15/(8 * 2) * pi/6 =
// 0.49087 rad/s, beta = 0.68722. (B13) reads 24 > 16 / sqrt(1 - rho^2), i.e. rho < sqrt(5)/3 =
// 0.745356. There (s = 2/3) the other three hold with room: (B11) 16 > 0.0103,
// (B12) 35 > 1.4 * 1.9965 + 0.6941 = 3.489, (B14) 120 > 3 * (35 + 2.795) = 113.39; (B14) alone
// would allow rho up to about 0.775. So rho_max = sqrt(5)/3 with (B13) binding.

GainEigenvalues gain_eigenvalues(const controllers::Gains& G) {
  // Every gain matrix is diagonal (docs/reference/scenario.md), so the eigenvalues of a product are the products of
  // the diagonals.
  GainEigenvalues e;
  const Vec LdKp = G.Lambda_d.cwiseProduct(G.Kp), LeLp = G.Lambda_e.cwiseProduct(G.Lp);
  e.lambda_dM = G.Lambda_d.maxCoeff();
  e.k_pm = LdKp.minCoeff();
  e.k_pM = LdKp.maxCoeff();
  e.k_vm = G.Kv.minCoeff();
  e.k_vM = G.Kv.maxCoeff();
  e.l_pm = LeLp.minCoeff();
  e.l_vm = G.Lv.minCoeff();
  e.kp_m = G.Kp.minCoeff();
  e.kp_M = G.Kp.maxCoeff();
  e.lp_m = G.Lp.minCoeff();
  e.lp_M = G.Lp.maxCoeff();
  return e;
}

Conditions evaluate_conditions(const ModelBounds& b, const GainEigenvalues& g, double rho) {
  Conditions c;
  c.rho = rho;
  const double s = std::sqrt(1.0 - rho * rho);
  const double alpha = (1.0 + 2.0 * g.lambda_dM) * rho + b.v_dM;
  const double beta = b.M_M * b.v_dM;
  c.B[0] = {g.k_pm, beta * g.lambda_dM / s};                                        // (B11)
  c.B[1] = {g.k_vm, b.C_M * (alpha + rho) + beta * (1.0 + g.lambda_dM)};            // (B12)
  c.B[2] = {g.l_pm, std::max(g.k_pM * g.k_pM / (g.k_pm * s), beta * g.lambda_dM)};  // (B13)
  c.B[3] = {g.l_vm, 2.0 / s * (g.k_vM + b.C_M * (alpha + rho))};                    // (B14)
  return c;
}

RhoMax largest_rho(const ModelBounds& b, const GainEigenvalues& g, double tolerance) {
  RhoMax r;
  constexpr double kTop = 1.0 - 1e-12;  // as close to 1 as sqrt(1 - rho^2) stays well conditioned
  for (int i = 0; i < 4; ++i) {
    auto holds = [&](double rho) { return evaluate_conditions(b, g, rho).B[i].holds(); };
    if (!holds(0.0)) {
      r.rho_i[i] = 0.0;  // fails in the limit rho -> 0+, hence for every rho
      continue;
    }
    if (holds(kTop)) {
      r.rho_i[i] = 1.0;
      continue;
    }
    double lo = 0.0, hi = kTop;  // holds at lo, fails at hi; the margin is monotone in rho
    while (hi - lo > tolerance) {
      const double mid = 0.5 * (lo + hi);
      (holds(mid) ? lo : hi) = mid;
    }
    r.rho_i[i] = lo;
  }
  r.binding = static_cast<int>(std::min_element(r.rho_i.begin(), r.rho_i.end()) - r.rho_i.begin());
  r.rho = std::min(r.rho_i[r.binding], kTop);
  r.exists = r.rho > 0.0;
  return r;
}

Region region_of_attraction(const ModelBounds& b, const GainEigenvalues& g, double rho) {
  Region reg;
  reg.c_m = 0.5 * std::min({b.M_m, g.kp_m, g.lp_m});  // (B15)
  reg.c_M = 0.5 * std::max({b.M_M, 4.0 * g.kp_M, 4.0 * g.lp_M});
  reg.radius = rho * std::sqrt(reg.c_m / reg.c_M);  // (B16)
  return reg;
}

double initial_norm(scenario::Setup& setup) { return initial_zeta(setup).norm(); }

controllers::Zeta initial_zeta(scenario::Setup& setup) {
  controllers::Controller* c = setup.controller.get();
  const controllers::Observer* of = c->observer();
  if (!of) throw std::invalid_argument("initial_zeta: the output-feedback controller is required");
  const systems::MechanicalSystem& plant = *setup.plant;
  const systems::Layout L = plant.layout();
  double y0[kMaxState], xc[2 * kMaxState], xc_dot[2 * kMaxState];
  for (int j = 0; j < plant.coordinate_count(); ++j) y0[j] = setup.s0(j);
  plant.normalise(y0);
  // The observer's state at t = 0 (docs/model.md §2.1), and v_e(0) from (24).
  c->init(0.0, y0, xc);
  Vec v, u;
  plant.velocity(setup.s0.data(), v);
  c->derivative(0.0, y0, v, xc, u, xc_dot);
  trajectory::DesiredState d;
  setup.motion->evaluate(0.0, d);
  systems::Configuration X, X_e;
  plant.configuration(y0, X);
  for (int i = 0; i < L.l; ++i) X.Q[i] = X.Q[i].in_hemisphere_of(d.X_d.Q[i]);
  of->estimated_configuration(xc, X_e);
  auto point = setup.model->make_point();
  setup.model->evaluate(y0, *point);
  const controllers::LyapunovInputs in{&L, &setup.gains, &d, &X, &v, &X_e, &of->estimated_velocity(), &point->M};
  return controllers::closed_loop_state(in);  // (33)
}

std::string condition_name(int i) { return "(B1" + std::to_string(i + 1) + ")"; }

}  // namespace ofc::stability
