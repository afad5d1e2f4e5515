#include "campaign/region_initial_state.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/QR>

#include "controllers/controller.hpp"
#include "stability/bounds.hpp"

namespace ofc::campaign {

namespace {

Quaternion from_eps(const Vector3d& eps) { return {std::sqrt(std::max(0.0, 1.0 - eps.squaredNorm())), eps}; }

/// Joint limits and singularity of the arm at coordinates y; empty when fine.
std::string arm_violation(const systems::MechanicalSystem& plant, const double* y, double min_singular_value) {
  std::ostringstream os;
  for (int j = 0; j < plant.joint_count(); ++j) {
    const systems::JointInfo jt = plant.joint(j);
    if (y[j] < jt.lower || y[j] > jt.upper) {
      os << "joint limit at t=0: q_" << j + 1 << " = " << y[j] << " rad outside [" << jt.lower << ", " << jt.upper << "]";
      return os.str();
    }
  }
  const double sv = plant.min_singular_value(y);
  if (sv < min_singular_value) {
    os << "singularity at t=0 (smallest singular value " << sv << ")";
    return os.str();
  }
  return {};
}

}  // namespace

double attitude_scale_limit(const systems::Layout& L, const std::vector<double>& d) {
  const int p = L.p();
  double limit = std::numeric_limits<double>::infinity();
  for (int block : {1, 3})  // e_d, e_e
    for (int i = 0; i < L.l; ++i) {
      const int o = block * p + L.n + 3 * i;
      const double norm = std::sqrt(d[o] * d[o] + d[o + 1] * d[o + 1] + d[o + 2] * d[o + 2]);
      if (norm > 0) limit = std::min(limit, 1.0 / norm);
    }
  return limit;
}

std::vector<std::string> zeta_labels(const systems::Layout& L) {
  std::vector<std::string> labels;
  for (const char* block : {"sigma_d", "e_d", "sigma_e", "e_e"})
    for (int j = 0; j < L.p(); ++j)
      labels.push_back(std::string(block) + "[" + std::to_string(j + 1) + "]" + (j < L.n ? "(x)" : "(att)"));
  return labels;
}

InitialStateError set_initial_zeta(const scenario::Problem& problem, scenario::Instance& instance,
                                   const std::vector<double>& zeta) {
  const systems::MechanicalSystem& plant = *problem.plant;
  const systems::Layout L = plant.layout();
  const int p = L.p(), nc = plant.coordinate_count(), ns = plant.state_size();
  if (static_cast<int>(zeta.size()) != 4 * p) throw std::invalid_argument("set_initial_zeta: zeta must have 4p entries");
  const Eigen::Map<const Eigen::VectorXd> z(zeta.data(), 4 * p);
  const Vec sigma_d = z.segment(0, p), e_d = z.segment(p, p), sigma_e = z.segment(2 * p, p), e_e = z.segment(3 * p, p);
  for (int i = 0; i < L.l; ++i)
    for (const auto* e : {&e_d, &e_e})
      if (e->segment<3>(L.n + 3 * i).norm() > 1.0 + 1e-12) {
        std::ostringstream os;
        os << "configuration space: |eps~_" << (e == &e_d ? "d" : "e") << "| = " << e->segment<3>(L.n + 3 * i).norm()
           << " > 1 for body " << i + 1 << " (beyond a rotation of pi)";
        return {os.str()};
      }

  trajectory::DesiredState d;
  problem.motion->evaluate(0.0, d);
  systems::Configuration X, X_e;
  X.x = d.X_d.x - e_d.head(L.n);                                                                        // (12)
  for (int i = 0; i < L.l; ++i) X.Q[i] = d.X_d.Q[i] * from_eps(e_d.segment<3>(L.n + 3 * i)).inverse();  // (14)
  X_e.x = X.x + e_e.head(L.n);                                                                          // (13)
  for (int i = 0; i < L.l; ++i) X_e.Q[i] = X.Q[i] * from_eps(e_e.segment<3>(L.n + 3 * i));              // (15)

  double y[kMaxState];
  for (int j = 0; j < nc; ++j) y[j] = instance.s0(j);
  // Free bodies: the coordinates are X itself (no inverse problem, rotations up to pi).
  if (!plant.coordinates_from_configuration(X, y)) {
    try {
      stability::solve_coordinates(plant, X, y, 1e-10);
    } catch (const std::runtime_error& e) {
      return {std::string("configuration space: ") + e.what()};
    }
  }
  if (std::string v = arm_violation(plant, y, instance.options.min_singular_value); !v.empty()) return {v};
  plant.configuration(y, X);  // as the loop will see it (quaternions normalised)

  controllers::ErrorTerms e_de;
  controllers::error_between(X_e, d.X_d, L, e_de);  // (18)-(19)
  Vec v_d, a_d;
  controllers::desired_velocity(d, X, L, v_d, a_d);
  const Vec v = v_d + instance.gains.Lambda_d.cwiseProduct(e_de.e) - sigma_d;  // (28)
  const Vec v_e = v + sigma_e - instance.gains.Lambda_e.cwiseProduct(e_e);     // (29)

  // nu -> v is linear at fixed coordinates: read its matrix column by column.
  StateVec s = StateVec::Zero(ns);
  for (int j = 0; j < nc; ++j) s(j) = y[j];
  Eigen::MatrixXd N(p, ns - nc);
  Vec column;
  for (int k = 0; k < ns - nc; ++k) {
    s(nc + k) = 1.0;
    plant.velocity(s.data(), column);
    N.col(k) = column;
    s(nc + k) = 0.0;
  }
  const Eigen::VectorXd nu = N.colPivHouseholderQr().solve(Eigen::VectorXd(v));
  for (int k = 0; k < ns - nc; ++k) s(nc + k) = nu(k);

  instance.s0 = s;
  instance.controller.v_e0 = v_e;
  instance.controller.X_e0 = X_e;
  return {};
}

}  // namespace ofc::campaign
