// The model bounds of Theorem 1: exact for free bodies, conservative samples for other systems.
#include "stability/bounds.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "scenario/assembly.hpp"
#include "support/random.hpp"
#include "support/scenarios.hpp"
#include "systems/rigid_bodies.hpp"

namespace ofc::stability {
namespace {

double C_norm(const systems::MechanicalSystem& model, const systems::ModelPoint& point, const Vec& a) {
  Mat C;
  model.C(point, a, C);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(Eigen::MatrixXd(C)).singularValues()(0);
}

TEST(StabilityBounds, PaperSpacecraftUsesTheControllersInertiaAndCMEqualsMM) {
  // docs/model.md §4: the controller's inertia diag{1.4, 0.882, 1.19}; v_dM = peak sdot * angle =
  // 15 / (8 * 2 s) * pi/6 (the quintic's mid-point).
  const scenario::Setup st = scenario::build_setup(test::scenario_from(test::spacecraft_scenario()));
  const ModelBounds b = model_bounds(*st.model, *st.motion, st.s0.data());
  EXPECT_DOUBLE_EQ(b.M_m, 0.882);
  EXPECT_DOUBLE_EQ(b.M_M, 1.4);
  EXPECT_DOUBLE_EQ(b.C_M, 1.4);
  EXPECT_NEAR(b.v_dM, 15.0 / 16.0 * M_PI / 6.0, 1e-15);
  EXPECT_NE(b.method.find("exact"), std::string::npos);
}

TEST(StabilityBounds, RigidBodyCMIsTheSmallestPropertyThreeConstant) {
  // For C(a) = -S(M a): ||C(a)|| = ||M a|| <= eig_max(M) ||a||, with equality on the top
  // eigenvector; checked for a full (rotated) inertia with eigenvalues {1, 2, 3}.
  test::Random rnd(3);
  const Matrix3d R = rnd.quaternion().rotation_matrix();
  const Matrix3d I = R * Vector3d(1.0, 2.0, 3.0).asDiagonal() * R.transpose();
  const systems::RigidBodies body({{0.5 * (I + I.transpose()), 1.0}}, false);
  const trajectory::DesiredMotion motion(1.0, Vec(), Vec(), {{Quaternion::identity(), Vector3d::UnitX(), 0.3}});
  double y0[4] = {1, 0, 0, 0};
  const ModelBounds b = model_bounds(body, motion, y0);
  EXPECT_NEAR(b.M_m, 1.0, 1e-12);
  EXPECT_NEAR(b.M_M, 3.0, 1e-12);
  EXPECT_NEAR(b.C_M, 3.0, 1e-12);
  auto point = body.make_point();
  body.evaluate(y0, *point);
  for (int k = 0; k < 200; ++k) {
    const Vec a = rnd.vector3();
    EXPECT_LE(C_norm(body, *point, a), b.C_M * a.norm() * (1 + 1e-12));
  }
  EXPECT_NEAR(C_norm(body, *point, Vec(R.col(2))), 3.0, 1e-12);  // attained: the bound is tight
  // The generic sampled bound is valid but looser: between C_M and sqrt(3) C_M.
  const double sampled = sampled_C_bound(body, *point);
  EXPECT_GE(sampled, b.C_M * (1 - 1e-12));
  EXPECT_LE(sampled, std::sqrt(3.0) * b.C_M * (1 + 1e-12));
}

TEST(StabilityBounds, SolveCoordinatesReachesAPoseOfSeveralTranslatingBodies) {
  // Gauss-Newton through velocity_from_rate: two translating bodies (n = 6, l = 2), from the
  // identity pose to random poses up to 150 degrees away; converged to the requested 1e-12.
  const systems::RigidBodies bodies({{Matrix3d::Identity(), 2.0}, {Matrix3d::Identity(), 3.0}}, true);
  test::Random rnd(4);
  for (int k = 0; k < 10; ++k) {
    systems::Configuration X_d;
    X_d.x = Vec(6);
    for (int j = 0; j < 6; ++j) X_d.x(j) = rnd.uniform(-2, 2);
    X_d.Q[0] = Quaternion::from_angle_axis(rnd.uniform(0, 2.6), rnd.vector3().normalized());
    X_d.Q[1] = Quaternion::from_angle_axis(rnd.uniform(0, 2.6), rnd.vector3().normalized());
    double y[14] = {0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    solve_coordinates(bodies, X_d, y);
    systems::Configuration X;
    bodies.configuration(y, X);
    EXPECT_LT((X.x - X_d.x).norm(), 1e-12);
    for (int i = 0; i < 2; ++i) EXPECT_LT((X.Q[i].in_hemisphere_of(X_d.Q[i]).inverse() * X_d.Q[i]).eps.norm(), 1e-12);
  }
}

TEST(StabilityBounds, ArmBoundsHoldAtEveryPoseOfTheCommandedMotion) {
  // The paper's arm, bounds from 401 poses, checked at 37 other poses of the motion: the poses
  // found by inverse kinematics lie on the commanded motion (1e-12); ||C(X, a)|| <= C_M ||a|| for
  // random a, which Cauchy-Schwarz guarantees at the sampled poses and which between them holds
  // here with room; the eigenvalues of M stay within [M_m, M_M] up to 1e-3 relative (between two
  // of the 401 samples the arm moves by at most v_dM * 20 s / 400 = 0.008 in the pose, and M is
  // smooth in it: the sampling resolves its extremes to well below that).
  const scenario::Scenario sc = io::load_scenario(OFC_SOURCE_DIR "/configs/manipulator_output_feedback.json");
  const scenario::Setup st = scenario::build_setup(sc);
  const ModelBounds b = model_bounds(*st.model, *st.motion, st.s0.data());
  EXPECT_EQ(b.poses, 401);
  EXPECT_GT(b.M_m, 0.0);
  EXPECT_NE(b.method.find("sampled"), std::string::npos);
  const auto ys = coordinates_along_motion(*st.model, *st.motion, st.s0.data(), 37);
  auto point = st.model->make_point();
  test::Random rnd(5);
  trajectory::DesiredState d;
  for (std::size_t k = 0; k < ys.size(); ++k) {
    st.motion->evaluate(st.motion->duration() * k / 36.0, d);
    systems::Configuration X;
    st.model->configuration(ys[k].data(), X);
    EXPECT_LT((X.x - d.X_d.x).norm(), 1e-12);
    EXPECT_LT((X.Q[0].in_hemisphere_of(d.X_d.Q[0]).inverse() * d.X_d.Q[0]).eps.norm(), 1e-12);
    st.model->evaluate(ys[k].data(), *point);
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(point->M)).eigenvalues();
    EXPECT_GE(eig.minCoeff(), b.M_m * (1 - 1e-3));
    EXPECT_LE(eig.maxCoeff(), b.M_M * (1 + 1e-3));
    for (int r = 0; r < 20; ++r) {
      Vec a(6);
      for (int j = 0; j < 6; ++j) a(j) = rnd.uniform();
      EXPECT_LE(C_norm(*st.model, *point, a), b.C_M * a.norm() * (1 + 1e-12));
    }
  }
}

}  // namespace
}  // namespace ofc::stability
