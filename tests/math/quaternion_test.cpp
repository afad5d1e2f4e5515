// Our quaternion conventions (scalar first, Hamilton product (A3), Q maps body -> base) against
// Eigen's independent implementation, and the propagation rules (A4)-(A5), (38) against finite
// differences.
#include "math/quaternion.hpp"

#include <gtest/gtest.h>

#include "support/random.hpp"

namespace ofc {
namespace {

constexpr double kRoundOff = 1e-14;  // a few ulps of O(1) products

TEST(Quaternion, ProductMatchesEigenHamiltonProduct) {
  test::Random rnd(1);
  for (int k = 0; k < 100; ++k) {
    const Quaternion a = rnd.quaternion(), b = rnd.quaternion();
    const Quaternion ours = a * b;
    const Quaternion eigen = from_eigen(to_eigen(a) * to_eigen(b));
    EXPECT_NEAR(ours.eta, eigen.eta, kRoundOff);
    EXPECT_LT((ours.eps - eigen.eps).norm(), kRoundOff);
  }
}

TEST(Quaternion, PaperA3FormOfInverseProduct) {
  // (A3): Q_a^-1 * Q_b = {eta_a eta_b + eps_a' eps_b, eta_a eps_b - eta_b eps_a - S(eps_a) eps_b}.
  test::Random rnd(2);
  for (int k = 0; k < 100; ++k) {
    const Quaternion a = rnd.quaternion(), b = rnd.quaternion();
    const Quaternion q = a.inverse() * b;
    EXPECT_NEAR(q.eta, a.eta * b.eta + a.eps.dot(b.eps), kRoundOff);
    EXPECT_LT((q.eps - (a.eta * b.eps - b.eta * a.eps - skew(a.eps) * b.eps)).norm(), kRoundOff);
  }
}

TEST(Quaternion, RotationMatrixMatchesEigenAndComposes) {
  test::Random rnd(3);
  for (int k = 0; k < 100; ++k) {
    const Quaternion a = rnd.quaternion(), b = rnd.quaternion();
    EXPECT_LT((a.rotation_matrix() - to_eigen(a).toRotationMatrix()).norm(), 1e-14);
    // docs/model.md §1: R(Q_a^-1 * Q_b) = R_a^T R_b.
    EXPECT_LT(((a.inverse() * b).rotation_matrix() - a.rotation_matrix().transpose() * b.rotation_matrix()).norm(), 1e-14);
    // From a matrix back to the same rotation (up to sign).
    const Quaternion c = Quaternion::from_rotation_matrix(a.rotation_matrix()).in_hemisphere_of(a);
    EXPECT_LT((c.to_vector() - a.to_vector()).norm(), 1e-14);
  }
}

TEST(Quaternion, AngleAxisMapsBodyToBase) {
  // A rotation by +90 deg about z maps the body x axis onto the base y axis.
  const Quaternion q = Quaternion::from_angle_axis(M_PI / 2, Vector3d(0, 0, 2));
  EXPECT_LT((q.rotation_matrix() * Vector3d::UnitX() - Vector3d::UnitY()).norm(), 1e-15);
  const Eigen::AngleAxisd aa(M_PI / 2, Vector3d::UnitZ());
  EXPECT_LT((q.to_vector() - from_eigen(Eigen::Quaterniond(aa)).to_vector()).norm(), 1e-15);
}

TEST(Quaternion, HemisphereOfReference) {
  const Quaternion ref = Quaternion::from_angle_axis(3.0, Vector3d::UnitX());
  const Quaternion q = -Quaternion::from_angle_axis(3.1, Vector3d::UnitX());
  EXPECT_GE(q.in_hemisphere_of(ref).dot(ref), 0.0);
  EXPECT_LT(q.dot(ref), 0.0);
}

TEST(Quaternion, PropagationA4A5MatchesFiniteDifferences) {
  // Q_a, Q_b with body rates w_a, w_b: Q~ = Q_a^-1 * Q_b changes with the relative rate
  // R_a^T (w_b^0 - w_a^0) by (A4)-(A5). Central differences with h = 1e-5 have truncation
  // error ~ h^2 |Q'''| ~ 1e-10 and round-off ~ 1e-16 / h ~ 1e-11.
  test::Random rnd(4);
  const double h = 1e-5;
  for (int k = 0; k < 50; ++k) {
    const Quaternion Qa = rnd.quaternion(), Qb = rnd.quaternion();
    const Vector3d wa = rnd.vector3(2.0), wb = rnd.vector3(2.0);
    auto at = [&](double t) {  // exact: constant body rates
      const Quaternion a = Qa * Quaternion::from_angle_axis(wa.norm() * t, wa);
      const Quaternion b = Qb * Quaternion::from_angle_axis(wb.norm() * t, wb);
      return (a.inverse() * b).to_vector();
    };
    const Eigen::Vector4d fd = (at(h) - at(-h)) / (2 * h);
    const Quaternion Qt = Qa.inverse() * Qb;
    const Vector3d w_rel = Qa.rotation_matrix().transpose() * (Qb.rotation_matrix() * wb - Qa.rotation_matrix() * wa);
    EXPECT_LT((propagation(Qt, w_rel).to_vector() - fd).norm(), 1e-9);
  }
}

TEST(Quaternion, BodyAndBaseRatesAndInverse38) {
  test::Random rnd(5);
  for (int k = 0; k < 50; ++k) {
    const Quaternion Q = rnd.quaternion();
    const Vector3d w = rnd.vector3(3.0);
    const Quaternion body = derivative_body_rate(Q, w);
    const Quaternion base = derivative_base_rate(Q, Q.rotation_matrix() * w);
    EXPECT_LT((body.to_vector() - base.to_vector()).norm(), 1e-14);
    EXPECT_LT((body_rate_from_derivative(Q, body) - w).norm(), 1e-14);  // (38) inverts the propagation
    // Qdot is orthogonal to Q: the unit norm is preserved.
    EXPECT_NEAR(body.dot(Q), 0.0, 1e-15);
  }
}

}  // namespace
}  // namespace ofc
