#include "trajectory/desired_motion.hpp"

#include <algorithm>
#include <cmath>

namespace ofc::trajectory {

TimeLaw quintic(double t, double duration) {
  if (duration <= 0.0 || t >= duration) return {1.0, 0.0, 0.0};
  if (t <= 0.0) return {0.0, 0.0, 0.0};
  const double tau = t / duration, tau2 = tau * tau, tau3 = tau2 * tau;
  return {tau3 * (10.0 - 15.0 * tau + 6.0 * tau2), 30.0 * tau2 * (1.0 - 2.0 * tau + tau2) / duration,
          60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau2) / (duration * duration)};
}

DesiredMotion::DesiredMotion(double duration, Vec position_start, Vec displacement, std::vector<AttitudeMotion> attitude)
    : duration_(duration), position_start_(std::move(position_start)), displacement_(std::move(displacement)),
      attitude_(std::move(attitude)) {
  for (auto& a : attitude_) a.axis.normalize();
}

void DesiredMotion::evaluate(double t, DesiredState& d) const {
  const TimeLaw law = quintic(t, duration_);
  d.X_d.x = position_start_ + law.s * displacement_;
  d.x_dot = law.s_dot * displacement_;
  d.x_ddot = law.s_ddot * displacement_;
  for (int i = 0; i < l(); ++i) {
    const AttitudeMotion& a = attitude_[i];
    d.X_d.Q[i] = Quaternion::from_angle_axis(law.s * a.angle, a.axis) * a.start;  // R_d = Rot(axis, theta) R_start
    d.omega_0[i] = a.angle * law.s_dot * a.axis;
    d.omega_dot_0[i] = a.angle * law.s_ddot * a.axis;
  }
}

double DesiredMotion::max_speed() const {
  // Every part follows the same s(t), so ||v_d|| = sdot * sqrt(|dx|^2 + sum angle_i^2), largest
  // at the quintic's mid-point where sdot = 15 / (8 duration). (R^T keeps |w| unchanged.)
  double sq = displacement_.squaredNorm();
  for (const auto& a : attitude_) sq += a.angle * a.angle;
  return duration_ > 0.0 ? 15.0 / (8.0 * duration_) * std::sqrt(sq) : 0.0;
}

}  // namespace ofc::trajectory
