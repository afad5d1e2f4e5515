// The output-feedback law (22) and observer (24): re-derived in the paper's rigid-body form
// (35)-(36) with Eigen's quaternions, and checked against the facts the stability proof uses.
#include "controllers/output_feedback.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "controllers/lyapunov.hpp"
#include "scenario/assembly.hpp"
#include "simulation/ode_integrator.hpp"
#include "support/random.hpp"
#include "support/scenarios.hpp"
#include "systems/rigid_bodies.hpp"

namespace ofc::controllers {
namespace {

Gains scalar_gains(int p, double kp, double kv, double ld, double lp, double lv, double le) {
  auto c = [p](double v) { return Vec(Vec::Constant(p, v)); };
  return {c(kp), c(kv), c(ld), c(lp), c(lv), c(le)};
}

TEST(OutputFeedback, MatchesThePapersRigidBodyForm35And36) {
  // (35): u = M a_r + C(w_o) w_r + k_v (w_r - w_o) + k_p eps~_d,
  // (36): zdot = M a_r - (l_p + 1/2 l_v lambda_e eta~_e) eps~_e + k_p eps~_d + C(w_o) w_r + C^T(w_r) w_o,
  // with C(w) = -S(M w). Here de_de/dt comes from central differences of Q_e(t)^-1 Q_d(t), Q_e
  // moving with the base rate R w_e: an independent route to (A5). h = 1e-6 gives a truncation
  // error ~1e-12 relative to O(1) rates; the comparison allows 1e-9 of |u|.
  const Matrix3d M = Vector3d(1.4, 0.882, 1.19).asDiagonal();
  const systems::RigidBodies model({{M, 1.0}}, false);
  const trajectory::DesiredMotion motion(2.0, Vec(), Vec(), {{Quaternion::identity(), Vector3d(1, 1, 1).normalized(), 0.5}});
  const double kp = 1600, kv = 35, ld = 0.7, lp = 2400, lv = 120, le = 0.3;
  OutputFeedback of(model, motion, scalar_gains(3, kp, kv, ld, lp, lv, le));
  test::Random rnd(11);
  for (int k = 0; k < 20; ++k) {
    const double t = rnd.uniform(0.1, 1.9);
    trajectory::DesiredState d;
    motion.evaluate(t, d);
    const Eigen::Quaterniond Qd = to_eigen(d.X_d.Q[0]);
    const Eigen::Quaterniond Q = Qd * Eigen::Quaterniond(Eigen::AngleAxisd(0.2, rnd.vector3().normalized()));
    const Eigen::Quaterniond Qe = Q * Eigen::Quaterniond(Eigen::AngleAxisd(0.1, rnd.vector3().normalized()));
    const Vector3d z = rnd.vector3(2.0);
    double y[4] = {Q.w(), Q.x(), Q.y(), Q.z()};
    double xc[7] = {z(0), z(1), z(2), Qe.w(), Qe.x(), Qe.y(), Qe.z()}, xc_dot[7];
    Vec u;
    of.derivative(t, y, Vec(), xc, u, xc_dot);

    const Matrix3d R = Q.toRotationMatrix();
    const Eigen::Quaterniond Qt_d = Q.conjugate() * Qd, Qt_e = Q.conjugate() * Qe, Qt_de = Qe.conjugate() * Qd;
    const Vector3d eps_d = Qt_d.vec(), eps_e = Qt_e.vec(), eps_de = Qt_de.vec();
    const Vector3d w_e = M.inverse() * (z - lv * eps_e) - le * eps_e;
    const Vector3d w_e0 = R * w_e;
    const double h = 1e-6;
    auto eps_de_at = [&](double dt) {
      trajectory::DesiredState dd;
      motion.evaluate(t + dt, dd);
      const Eigen::Quaterniond Qe_t = Eigen::Quaterniond(Eigen::AngleAxisd(w_e0.norm() * dt, w_e0.normalized())) * Qe;
      return Vector3d((Qe_t.conjugate() * to_eigen(dd.X_d.Q[0])).vec());
    };
    const Vector3d eps_de_dot = (eps_de_at(h) - eps_de_at(-h)) / (2 * h);
    const Vector3d w_d = R.transpose() * d.omega_0[0];
    const Vector3d w_r = w_d + ld * eps_de, w_o = w_e + le * eps_e;
    const Vector3d a_r = R.transpose() * d.omega_dot_0[0] + ld * eps_de_dot;
    auto C = [&](const Vector3d& w) { return Matrix3d(-skew(M * w)); };
    const Vector3d u_ref = M * a_r + C(w_o) * w_r + kv * (w_r - w_o) + kp * eps_d;  // (35)
    const Vector3d z_dot_ref =
        M * a_r - (lp + 0.5 * lv * le * Qt_e.w()) * eps_e + kp * eps_d + C(w_o) * w_r + C(w_r).transpose() * w_o;  // (36)
    EXPECT_LT((u - u_ref).norm(), 1e-9 * u_ref.norm()) << "t=" << t;
    EXPECT_LT((Eigen::Map<Vector3d>(xc_dot) - z_dot_ref).norm(), 1e-9 * z_dot_ref.norm());
    // Qdot_e = 1/2 {0, R w_e} * Q_e.
    const Eigen::Quaterniond Qe_dot(Eigen::Quaterniond(0, w_e0.x(), w_e0.y(), w_e0.z()) * Qe);
    EXPECT_LT(
        (Eigen::Map<Eigen::Vector4d>(xc_dot + 3) - 0.5 * Eigen::Vector4d(Qe_dot.w(), Qe_dot.x(), Qe_dot.y(), Qe_dot.z())).norm(),
        1e-14);
  }
}

/// The closed loop of plant + controller as one ODE, for tests that look inside it.
struct Composite {
  const systems::MechanicalSystem* plant;
  OutputFeedback* of;
  static void rhs(double t, const double* w, double* w_dot, void* self) {
    auto* c = static_cast<Composite*>(self);
    double y[4] = {w[0], w[1], w[2], w[3]};
    c->plant->normalise(y);
    Vec u, v;
    c->plant->velocity(w, v);
    c->of->derivative(t, y, v, w + 7, u, w_dot + 7);
    c->plant->rhs(t, w, u.data(), w_dot);
  }
};

TEST(OutputFeedback, EstimationErrorQuaternionObeysA5WithRelativeRate) {
  // With Qdot_e = 1/2 {0, R w_e} * Q_e, Q~_e = Q^-1 * Q_e obeys (A4)-(A5) with w~_e = w_e - w
  // (docs/model.md §2.1), which the proof needs. Checked along the closed-loop solution by a second-order
  // one-sided difference, h = 1e-4: truncation ~h^2 |Q'''| ~ 1e-7 on O(1e-1) rates.
  const Matrix3d I = Vector3d(1.0, 0.63, 0.85).asDiagonal();
  const systems::RigidBodies plant({{I, 1.0}}, false);
  const trajectory::DesiredMotion motion(2.0, Vec(), Vec(), {{Quaternion::identity(), Vector3d(1, 1, 1).normalized(), 0.5}});
  OutputFeedback of(plant, motion, scalar_gains(3, 16, 5, 1, 24, 12, 1));
  Composite comp{&plant, &of};
  simulation::IntegratorOptions opt;
  opt.rtol = 1e-12;
  opt.atol = 1e-14;
  simulation::OdeIntegrator integ(14, &Composite::rhs, &comp, opt);
  test::Random rnd(12);
  for (int k = 0; k < 5; ++k) {
    const Quaternion Q = rnd.quaternion(), Q_e = (Q * Quaternion::from_angle_axis(0.3, rnd.vector3())).normalized();
    const Vector3d w = rnd.vector3(), z = rnd.vector3();
    double w0[14] = {Q.eta, Q.eps(0), Q.eps(1), Q.eps(2), w(0),       w(1),       w(2),
                     z(0),  z(1),     z(2),     Q_e.eta,  Q_e.eps(0), Q_e.eps(1), Q_e.eps(2)};
    const double t0 = 0.5, h = 1e-4;
    auto Qt_e = [](const double* x) {
      return Quaternion::from_vector(Eigen::Vector4d(x[0], x[1], x[2], x[3])).inverse() *
             Quaternion::from_vector(Eigen::Vector4d(x[10], x[11], x[12], x[13]));
    };
    double w1[14], w2[14];
    integ.reset(t0, w0);
    integ.advance_to(t0 + h, w1);
    integ.advance_to(t0 + 2 * h, w2);
    const Eigen::Vector4d fd = (-3 * Qt_e(w0).to_vector() + 4 * Qt_e(w1).to_vector() - Qt_e(w2).to_vector()) / (2 * h);
    double y[4] = {w0[0], w0[1], w0[2], w0[3]}, xc_dot[7];
    Vec u;
    of.derivative(t0, y, Vec(), w0 + 7, u, xc_dot);
    const Vector3d w_tilde_e = of.terms().v_e - w;
    const Eigen::Vector4d a5 = propagation(Qt_e(w0), w_tilde_e).to_vector();
    EXPECT_LT((fd - a5).norm(), 1e-6) << "fd " << fd.transpose() << " (A5) " << a5.transpose();
    EXPECT_GT(a5.norm(), 1e-2);  // a non-trivial rate: the check has teeth
  }
}

/// Slowest decay rate of the linearisation about the rest motion, per principal axis of inertia m:
/// with eps ~ theta/2, eps_dot = w~/2 and eta ~ 1, e_de ~ e_d - e_e, (31)-(32) become
///   2 e_d' = s_d - lambda_d (e_d - e_e),        2 e_e' = s_e - lambda_e e_e,
///   m s_d' = -k_v s_d - k_p e_d + k_v s_e,      m s_e' = -(l_v/2 - k_v) s_e - l_p e_e - k_v s_d.
double linear_decay_rate(double m, double kp, double kv, double ld, double lp, double lv, double le) {
  Eigen::Matrix4d A;
  A << -ld / 2, ld / 2, 0.5, 0, 0, -le / 2, 0, 0.5, -kp / m, 0, -kv / m, kv / m, 0, -lp / m, -kv / m, -(lv / 2 - kv) / m;
  return -Eigen::EigenSolver<Eigen::Matrix4d>(A).eigenvalues().real().maxCoeff();
}

TEST(OutputFeedback, ContinuousTimeExactModelConvergesExponentiallyWithVDecreasing) {
  // Theorem 1: with the exact model, exact measurements and gains satisfying (B11)-(B14) (the
  // paper's gains do for rho < 0.745, see ofc check), V (B1) decreases along the solution and
  // e_d, e_e -> 0 exponentially. We start off the desired motion and off the true velocity. After
  // the motion ends at 2 s the desired motion rests and the linearisation applies: the fitted
  // rate of ||[e_d; e_e]|| over [2, 3] s (above the round-off floor, reached near 3.5 s) must
  // match the slowest linear rate to 20% (the fit averages an oscillating decay: the slow pair
  // is complex with a period of ~0.4 s, 2.5 periods in the window).
  auto j = test::spacecraft_scenario();
  j.erase("controller_model");
  j.erase("sensor");
  j["sampling"]["period"] = 0.0;
  j["initial"]["velocity"] = {0.02, -0.01, 0.015};
  j["simulation"] = {{"t_final", 6.0}, {"rtol", 1e-10}, {"atol", 1e-12}, {"log_period", 0.01}};
  const auto r = scenario::simulate(test::scenario_from(j));
  ASSERT_TRUE(r.ok()) << r.status;
  const std::size_t w = r.columns.size(), rows = r.row_count();
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(r.columns.begin(), r.columns.end(), name) - r.columns.begin());
  };
  const std::size_t iV = col("V"), ied = col("ed_1"), iee = col("ee_1");
  int increases = 0;
  for (std::size_t k = 1; k < rows; ++k)
    if (r.data[k * w + iV] > r.data[(k - 1) * w + iV] * (1 + 1e-9) + 1e-18) ++increases;
  EXPECT_EQ(increases, 0) << "V (B1) must not increase along the continuous-time solution";
  EXPECT_LT(r.data[(rows - 1) * w + iV], 1e-15 * r.data[iV]);
  // Least-squares fit of log||e|| = a - lambda t.
  double st = 0, sy = 0, stt = 0, sty = 0, n = 0;
  for (std::size_t k = 0; k < rows; ++k) {
    const double t = r.data[k * w];
    if (t < 2.0 - 1e-9 || t > 3.0 + 1e-9) continue;
    double e2 = 0;
    for (int m = 0; m < 3; ++m) e2 += std::pow(r.data[k * w + ied + m], 2) + std::pow(r.data[k * w + iee + m], 2);
    const double y = 0.5 * std::log(e2);
    st += t, sy += y, stt += t * t, sty += t * y, n += 1;
  }
  const double fitted = -(n * sty - st * sy) / (n * stt - st * st);
  double predicted = 1e300;
  for (double m : {1.0, 0.63, 0.85}) predicted = std::min(predicted, linear_decay_rate(m, 1600, 35, 0.01, 2400, 120, 0.01));
  EXPECT_NEAR(fitted, predicted, 0.2 * predicted) << "fitted " << fitted << " 1/s, linear analysis " << predicted << " 1/s";
}

}  // namespace
}  // namespace ofc::controllers
