#include "controllers/velocity_estimator.hpp"

#include <stdexcept>

namespace ofc::controllers {

VelocityEstimator::VelocityEstimator(const systems::MechanicalSystem& model, VelocitySource source, double filter_tau)
    : model_(model), source_(source), tau_(filter_tau), nc_(model.coordinate_count()) {}

int VelocityEstimator::state_size() const {
  switch (source_) {
    case VelocitySource::true_velocity:
      return 0;
    case VelocitySource::quaternion_filter:
      return 2 * nc_;  // [y_k-1; y'_k-1] (continuous: xi only, padded)
    case VelocitySource::difference:
      return nc_;  // y_k-1
  }
  return 0;
}

void VelocityEstimator::init(const double* y0, double* xs) const {
  if (source_ == VelocitySource::true_velocity) return;
  for (int j = 0; j < nc_; ++j) xs[j] = y0[j];  // y_-1 = y_0 (continuous: xi(0) = y_0)
  if (source_ == VelocitySource::quaternion_filter)
    for (int j = 0; j < nc_; ++j) xs[nc_ + j] = 0.0;  // y'_-1 = 0
}

void VelocityEstimator::sample(double T, const double* y, const Vec& v_true, const double* xs, Vec& v_hat,
                               double* xs_next) const {
  double y_dot[kMaxState];
  switch (source_) {
    case VelocitySource::true_velocity:
      v_hat = v_true;
      return;
    case VelocitySource::quaternion_filter:
      for (int j = 0; j < nc_; ++j) {
        y_dot[j] = ((2.0 * tau_ - T) * xs[nc_ + j] + 2.0 * (y[j] - xs[j])) / (2.0 * tau_ + T);  // (39), bilinear
        xs_next[j] = y[j];
        xs_next[nc_ + j] = y_dot[j];
      }
      break;
    case VelocitySource::difference:
      for (int j = 0; j < nc_; ++j) {
        y_dot[j] = (y[j] - xs[j]) / T;
        xs_next[j] = y[j];
      }
      break;
  }
  model_.velocity_from_rate(y, y_dot, v_hat);
}

void VelocityEstimator::derivative(const double* y, const Vec& v_true, const double* xs, Vec& v_hat, double* xs_dot) const {
  double y_dot[kMaxState];
  switch (source_) {
    case VelocitySource::true_velocity:
      v_hat = v_true;
      return;
    case VelocitySource::quaternion_filter:
      for (int j = 0; j < nc_; ++j) {
        y_dot[j] = (y[j] - xs[j]) / tau_;  // s / (1 + s tau): xi_dot = (y - xi) / tau, output xi_dot
        xs_dot[j] = y_dot[j];
        xs_dot[nc_ + j] = 0.0;
      }
      break;
    case VelocitySource::difference:
      throw std::logic_error("the difference velocity estimate needs a sampling period");
  }
  model_.velocity_from_rate(y, y_dot, v_hat);
}

}  // namespace ofc::controllers
