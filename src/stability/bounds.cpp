#include "stability/bounds.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ofc::stability {

namespace {

/// r = [x_d - x; 2 eps of Q^-1 * Q_d]: to first order the velocity v that, applied for unit time,
/// moves X onto X_d (the attitude part is the body-frame rotation vector, as v's w_i are).
Eigen::VectorXd pose_error(const systems::MechanicalSystem& model, const systems::Configuration& X_d, const double* y) {
  const systems::Layout L = model.layout();
  systems::Configuration X;
  model.configuration(y, X);
  Eigen::VectorXd r(L.p());
  r.head(L.n) = X_d.x - X.x;
  for (int i = 0; i < L.l; ++i) {
    const Quaternion q = X.Q[i].in_hemisphere_of(X_d.Q[i]).inverse() * X_d.Q[i];
    r.segment<3>(L.n + 3 * i) = 2.0 * q.eps;
  }
  return r;
}

/// J(y) with v = J ydot, column k = model.velocity_from_rate(y, e_k).
Eigen::MatrixXd rate_jacobian(const systems::MechanicalSystem& model, const double* y) {
  const int nc = model.coordinate_count(), p = model.layout().p();
  Eigen::MatrixXd J(p, nc);
  double e[kMaxState] = {};
  Vec v;
  for (int k = 0; k < nc; ++k) {
    e[k] = 1.0;
    model.velocity_from_rate(y, e, v);
    J.col(k) = v;
    e[k] = 0.0;
  }
  return J;
}

}  // namespace

void solve_coordinates(const systems::MechanicalSystem& model, const systems::Configuration& X_d, double* y, double tolerance) {
  const int nc = model.coordinate_count();
  model.normalise(y);
  Eigen::VectorXd r = pose_error(model, X_d, y);
  for (int iter = 0; iter < 100 && r.norm() > tolerance; ++iter) {
    const Eigen::VectorXd dy = rate_jacobian(model, y).completeOrthogonalDecomposition().solve(r);
    // Backtracking: halve the step until the pose error decreases (far from the solution the
    // linear model overshoots; near it the full step is taken and convergence is quadratic).
    double trial[kMaxState];
    double step = 1.0;
    Eigen::VectorXd r_trial;
    for (int halvings = 0; halvings < 30; ++halvings, step *= 0.5) {
      for (int j = 0; j < nc; ++j) trial[j] = y[j] + step * dy(j);
      model.normalise(trial);
      r_trial = pose_error(model, X_d, trial);
      if (r_trial.norm() < r.norm()) break;
    }
    if (!(r_trial.norm() < r.norm())) break;  // no progress: stationary point of the pose error
    std::copy(trial, trial + nc, y);
    r = r_trial;
  }
  if (!(r.norm() <= tolerance)) {
    std::ostringstream os;
    os << "inverse kinematics: the pose error stays at " << r.norm() << " (unreachable or singular pose)";
    throw std::runtime_error(os.str());
  }
}

std::vector<std::vector<double>> coordinates_along_motion(const systems::MechanicalSystem& model,
                                                          const trajectory::DesiredMotion& motion, const double* y0, int count) {
  const int nc = model.coordinate_count();
  std::vector<std::vector<double>> ys;
  std::vector<double> y(y0, y0 + nc);
  trajectory::DesiredState d;
  for (int k = 0; k < count; ++k) {
    const double t = count > 1 ? motion.duration() * k / (count - 1) : motion.duration();
    motion.evaluate(t, d);
    try {
      solve_coordinates(model, d.X_d, y.data());
    } catch (const std::runtime_error& e) {
      std::ostringstream os;
      os << e.what() << " at t=" << t << " on the commanded motion";
      throw std::runtime_error(os.str());
    }
    ys.push_back(y);
  }
  return ys;
}

double sampled_C_bound(const systems::MechanicalSystem& model, const systems::ModelPoint& point) {
  const int p = model.layout().p();
  double sum = 0.0;
  Mat C;
  for (int k = 0; k < p; ++k) {
    const Vec e = Vec::Unit(p, k);
    model.C(point, e, C);
    sum += std::pow(Eigen::JacobiSVD<Eigen::MatrixXd>(Eigen::MatrixXd(C)).singularValues()(0), 2);
  }
  return std::sqrt(sum);  // ||sum_k a_k C_k|| <= sum_k |a_k| ||C_k|| <= ||a|| sqrt(sum_k ||C_k||^2)
}

ModelBounds model_bounds(const systems::MechanicalSystem& model, const trajectory::DesiredMotion& motion, const double* y0,
                         int poses) {
  ModelBounds b;
  b.v_dM = motion.max_speed();
  auto point = model.make_point();
  if (const std::optional<double> C_M = model.uniform_C_bound()) {
    model.evaluate(y0, *point);  // M does not depend on the configuration
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(point->M)).eigenvalues();
    b.M_m = eig.minCoeff();
    b.M_M = eig.maxCoeff();
    b.C_M = std::max(b.C_M, *C_M);
    b.poses = 1;
    b.method = "exact for free rigid bodies: M constant; ||C(X, a)|| = max_i ||S(M_i a_i)|| <= max_i eig(M_i) ||a||";
    return b;
  }
  const auto ys = coordinates_along_motion(model, motion, y0, poses);
  b.M_m = 1e300;
  for (const auto& y : ys) {
    model.evaluate(y.data(), *point);
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(point->M)).eigenvalues();
    b.M_m = std::min(b.M_m, eig.minCoeff());
    b.M_M = std::max(b.M_M, eig.maxCoeff());
    b.C_M = std::max(b.C_M, sampled_C_bound(model, *point));
  }
  b.poses = poses;
  std::ostringstream os;
  os << "sampled at " << poses << " poses along the commanded motion (inverse kinematics tracked from the initial "
     << "configuration); C_M = max over the poses of sqrt(sum_k ||C(X, e_k)||^2) (Cauchy-Schwarz, conservative in a; "
     << "not a bound between the poses)";
  b.method = os.str();
  return b;
}

}  // namespace ofc::stability
