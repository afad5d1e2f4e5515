// The free rigid body (34) and its stacked version: conservation laws of the torque-free
// motion, and Properties 1-3 of the model (5).
#include "systems/rigid_bodies.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "simulation/ode_integrator.hpp"
#include "support/random.hpp"

namespace ofc::systems {
namespace {

struct FreeMotion {
  const RigidBodies* sys;
  static void rhs(double t, const double* s, double* s_dot, void* self) {
    const auto* f = static_cast<FreeMotion*>(self);
    const double zero[kMaxP] = {};
    f->sys->rhs(t, s, zero, s_dot);
  }
};

Matrix3d asymmetric_inertia() {
  Matrix3d I;
  I << 1.0, 0.1, -0.05, 0.1, 0.63, 0.02, -0.05, 0.02, 0.85;
  return I;
}

TEST(RigidBodies, TorqueFreeMotionConservesEnergyAndBaseAngularMomentum) {
  // u = 0: T = 1/2 w' I w and h^0 = R I w are first integrals. The run tumbles (w not along a
  // principal axis). The integrator keeps each step's local error below rtol |s| + atol; over
  // ~1e4 steps at rtol 1e-11 the drift stays below ~1e-7 relative, the bound asserted.
  for (auto method : {simulation::Method::cvode_adams, simulation::Method::arkode_erk}) {
    const RigidBodies body({{asymmetric_inertia(), 1.0}}, false);
    FreeMotion fm{&body};
    simulation::IntegratorOptions opt;
    opt.method = method;
    opt.rtol = 1e-11;
    opt.atol = 1e-13;
    simulation::OdeIntegrator integ(body.state_size(), &FreeMotion::rhs, &fm, opt);
    const Quaternion Q0 = Quaternion::from_angle_axis(0.7, Vector3d(1, -2, 0.5));
    const Vector3d w0(0.3, -1.2, 0.8);
    double s[7] = {Q0.eta, Q0.eps(0), Q0.eps(1), Q0.eps(2), w0(0), w0(1), w0(2)};
    auto energy = [&](const double* x) {
      const Vector3d w(x[4], x[5], x[6]);
      return 0.5 * w.dot(asymmetric_inertia() * w);
    };
    auto momentum = [&](const double* x) {
      const Quaternion Q = Quaternion::from_vector(Eigen::Vector4d(x[0], x[1], x[2], x[3]));
      return Vector3d(Q.rotation_matrix() * asymmetric_inertia() * Vector3d(x[4], x[5], x[6]));
    };
    const double T0 = energy(s);
    const Vector3d h0 = momentum(s);
    integ.reset(0.0, s);
    integ.advance_to(20.0, s);
    EXPECT_NEAR(energy(s), T0, 1e-7 * T0);
    EXPECT_LT((momentum(s) - h0).norm(), 1e-7 * h0.norm());
    EXPECT_NEAR(Eigen::Vector4d(s[0], s[1], s[2], s[3]).norm(), 1.0, 1e-7);
    // The body did move: the test would notice a frozen integrator.
    EXPECT_GT((Vector3d(s[4], s[5], s[6]) - w0).norm(), 0.1);
  }
}

TEST(RigidBodies, TranslationIsNewtonsLaw) {
  const RigidBodies bodies({{Matrix3d::Identity(), 2.0}, {asymmetric_inertia(), 5.0}}, true);
  ASSERT_EQ(bodies.layout().n, 6);
  ASSERT_EQ(bodies.layout().l, 2);
  test::Random rnd(7);
  double s[kMaxState], s_dot[kMaxState], c[kMaxP];
  for (int j = 0; j < bodies.state_size(); ++j) s[j] = rnd.uniform();
  bodies.normalise(s);
  for (int j = 0; j < bodies.actuator_count(); ++j) c[j] = rnd.uniform();
  bodies.rhs(0.0, s, c, s_dot);
  const int nc = bodies.coordinate_count();
  for (int j = 0; j < 3; ++j) {
    EXPECT_DOUBLE_EQ(s_dot[j], s[nc + j]);                // xdot
    EXPECT_DOUBLE_EQ(s_dot[nc + j], c[j] / 2.0);          // f / m, body 1
    EXPECT_DOUBLE_EQ(s_dot[nc + 3 + j], c[3 + j] / 5.0);  // body 2
  }
}

TEST(RigidBodies, PropertiesOneToThree) {
  // Property 1: M SPD with extreme eigenvalues those of the inertias and masses. Property 2:
  // M is constant, so Mdot - 2C = -2C must be skew. Property 3: C(X, a) is linear in a and
  // ||C(X, b) c|| <= C_M ||b|| ||c|| with C_M = M_M for C(w) = -S(M w).
  const RigidBodies bodies({{asymmetric_inertia(), 3.0}, {Matrix3d(Vector3d(2, 1, 0.5).asDiagonal()), 0.4}}, true);
  const auto point = bodies.make_point();
  test::Random rnd(8);
  double y[kMaxState];
  for (int j = 0; j < bodies.coordinate_count(); ++j) y[j] = rnd.uniform();
  bodies.normalise(y);
  bodies.evaluate(y, *point);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(point->M));
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  const double M_M = eig.eigenvalues().maxCoeff();
  for (int k = 0; k < 20; ++k) {
    Vec a(12), b(12), c(12);
    for (int j = 0; j < 12; ++j) a(j) = rnd.uniform(), b(j) = rnd.uniform(), c(j) = rnd.uniform();
    Mat Ca, Cb, Cab;
    bodies.C(*point, a, Ca);
    bodies.C(*point, b, Cb);
    bodies.C(*point, Vec(2.0 * a - 3.0 * b), Cab);
    EXPECT_LT((Ca + Ca.transpose()).norm(), 1e-15);                       // -2C skew
    EXPECT_LT((Cab - (2.0 * Ca - 3.0 * Cb)).norm(), 1e-14);               // linearity
    EXPECT_LE((Cb * c).norm(), M_M * b.norm() * c.norm() * (1 + 1e-12));  // bound
  }
}

}  // namespace
}  // namespace ofc::systems
