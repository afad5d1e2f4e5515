#pragma once
/// The model bounds of Theorem 1 (docs/model.md §4), from the CONTROLLER's model (the theorem assumes it)
/// over the commanded motion:
///   M_m <= eig M(X) <= M_M (Property 1),  ||C(X, a)|| <= C_M ||a|| (Property 3),
///   v_dM = max_t ||v_d(t)||.
/// Free rigid bodies: exact, since M is constant and C(X, a) = blockdiag(0, -S(M_i a_i)) has
/// ||S(M_i a_i)|| = ||M_i a_i|| <= max eig M_i ||a||, attained on the eigenvector (C_M = M_M for
/// the rigid body). Other systems (the manipulator): M and C are sampled at poses along the
/// commanded motion, found by inverse kinematics tracked from the initial configuration, and
///   C_M = max over the poses of sqrt(sum_k ||C(X, e_k)||^2)
/// which bounds ||C(X, a)|| / ||a|| at each pose by Cauchy-Schwarz (C is linear in a); it is
/// conservative in a, not a bound between the sampled poses. `method` says which was used.
#include <string>
#include <vector>

#include "systems/mechanical_system.hpp"
#include "trajectory/desired_motion.hpp"

namespace ofc::stability {

struct ModelBounds {
  double M_m = 0.0;    ///< smallest eigenvalue of M over the motion (mixed units for the arm)
  double M_M = 0.0;    ///< largest eigenvalue of M over the motion
  double C_M = 0.0;    ///< Property 3 constant
  double v_dM = 0.0;   ///< max ||v_d(t)|| (mixed m/s and rad/s when n > 0)
  int poses = 0;       ///< poses at which M and C were evaluated (1 when exact)
  std::string method;  ///< how the bounds were obtained, for the report
};

/// Coordinates y with model.configuration(y) = X_d, by Gauss-Newton on the pose error
/// r = [x_d - x; 2 eps of Q^-1 * Q_d] with the Jacobian v = J(y) ydot read column by column from
/// model.velocity_from_rate (so generic: (38) for free bodies, J(q) for the arm), minimum-norm
/// steps, quaternion blocks re-normalised. Starts from and overwrites `y`. Throws
/// std::runtime_error when the pose error does not reach `tolerance` (an unreachable pose).
void solve_coordinates(const systems::MechanicalSystem& model, const systems::Configuration& X_d, double* y,
                       double tolerance = 1e-12);

/// Coordinates along the commanded motion at t_k = k duration / (count - 1), k = 0 .. count - 1,
/// each solved from the previous one (the first from `y0`), so the arm stays on one branch.
std::vector<std::vector<double>> coordinates_along_motion(const systems::MechanicalSystem& model,
                                                          const trajectory::DesiredMotion& motion, const double* y0, int count);

/// The bounds for `model` (the controller's) over `motion`, starting from coordinates `y0` (the
/// plant's initial coordinates). `poses`: how many poses to sample when the bounds are not exact.
ModelBounds model_bounds(const systems::MechanicalSystem& model, const trajectory::DesiredMotion& motion, const double* y0,
                         int poses = 401);

/// The sampled Property 3 bound at the evaluated point: sqrt(sum_k ||C(X, e_k)||_2^2).
double sampled_C_bound(const systems::MechanicalSystem& model, const systems::ModelPoint& point);

}  // namespace ofc::stability
