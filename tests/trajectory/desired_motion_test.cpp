// The desired motion: quintic time law and rotation about a base-frame axis.
#include "trajectory/desired_motion.hpp"

#include <gtest/gtest.h>

namespace ofc::trajectory {
namespace {

TEST(Quintic, BoundaryConditionsAndDerivatives) {
  const double D = 2.0;
  const TimeLaw a = quintic(0.0, D), b = quintic(D, D), m = quintic(D / 2, D);
  EXPECT_EQ(a.s, 0.0);
  EXPECT_EQ(a.s_dot, 0.0);
  EXPECT_EQ(a.s_ddot, 0.0);
  EXPECT_NEAR(b.s, 1.0, 1e-15);
  EXPECT_NEAR(b.s_dot, 0.0, 1e-15);
  EXPECT_NEAR(b.s_ddot, 0.0, 1e-15);
  EXPECT_NEAR(m.s, 0.5, 1e-15);
  EXPECT_NEAR(m.s_dot, 15.0 / (8.0 * D), 1e-14);  // peak speed of the quintic
  // Derivatives against central differences (h = 1e-5: truncation ~h^2 s''' ~ 1e-9).
  const double h = 1e-5;
  for (double t = 0.1; t < D; t += 0.173) {
    EXPECT_NEAR(quintic(t, D).s_dot, (quintic(t + h, D).s - quintic(t - h, D).s) / (2 * h), 1e-8);
    EXPECT_NEAR(quintic(t, D).s_ddot, (quintic(t + h, D).s_dot - quintic(t - h, D).s_dot) / (2 * h), 1e-8);
  }
}

TEST(DesiredMotion, RotationAboutBaseAxisAndItsRates) {
  const Quaternion start = Quaternion::from_angle_axis(0.4, Vector3d(0, 1, 0));
  const Vector3d axis = Vector3d(1, 1, 1).normalized();
  Vec x0(3), dx(3);
  x0 << 1, 2, 3;
  dx << 0.2, 0.2, -0.8;
  const DesiredMotion motion(2.0, x0, dx, {{start, Vector3d(2, 2, 2), M_PI / 6}});
  DesiredState d, dp, dm;
  motion.evaluate(2.5, d);  // at rest at the end
  EXPECT_LT((d.X_d.x - (x0 + dx)).norm(), 1e-15);
  const Matrix3d R_end = Eigen::AngleAxisd(M_PI / 6, axis).toRotationMatrix() * start.rotation_matrix();
  EXPECT_LT((d.X_d.Q[0].rotation_matrix() - R_end).norm(), 1e-14);
  EXPECT_EQ(d.omega_0[0].norm(), 0.0);
  // Rdot_d = S(w_d^0) R_d, checked by central differences at mid-motion.
  const double t = 0.8, h = 1e-6;
  motion.evaluate(t, d);
  motion.evaluate(t + h, dp);
  motion.evaluate(t - h, dm);
  const Matrix3d R_dot = (dp.X_d.Q[0].rotation_matrix() - dm.X_d.Q[0].rotation_matrix()) / (2 * h);
  EXPECT_LT((R_dot - skew(d.omega_0[0]) * d.X_d.Q[0].rotation_matrix()).norm(), 1e-8);
  EXPECT_LT(((dp.omega_0[0] - dm.omega_0[0]) / (2 * h) - d.omega_dot_0[0]).norm(), 1e-7);
  EXPECT_LT(((dp.X_d.x - dm.X_d.x) / (2 * h) - d.x_dot).norm(), 1e-8);
  EXPECT_NEAR(motion.max_speed(), 15.0 / 16.0 * std::sqrt(dx.squaredNorm() + M_PI * M_PI / 36), 1e-14);
}

}  // namespace
}  // namespace ofc::trajectory
