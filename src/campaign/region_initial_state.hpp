#pragma once
/// The initial state of a run from a chosen closed-loop state zeta(0) = [sigma_d; e_d; sigma_e;
/// e_e] (33), for `ofc region`: the inverse of stability::initial_norm's map.
///
/// With X_d(0), v_d from the desired motion at t = 0 (paper's sign conventions, (11)-(19)):
///   e_d  -> X(0):   x = x_d - x~_d,  Q = Q_d * Q~_d^-1,  Q~_d = {+sqrt(1 - |eps~_d|^2), eps~_d}
///   e_e  -> X_e(0): x_e = x + x~_e, Q_e = Q * Q~_e,     Q~_e = {+sqrt(1 - |eps~_e|^2), eps~_e}
///   e_de from X_e and X_d (18)-(19);  v(0) = v_d + Lambda_d e_de - sigma_d   (28)
///   v_e(0) = v + sigma_e - Lambda_e e_e                                     (29)
/// The plant coordinates come from X(0) by stability::solve_coordinates (the arm: inverse
/// kinematics from the instance's own initial joints, i.e. on its branch), the plant's velocity
/// state from v by the linear map nu -> v of MechanicalSystem::velocity.
/// Attitude errors are taken on the eta~ >= 0 branch, so |eps~| <= 1 (rotations up to pi):
/// `attitude_scale_limit` gives the largest scale of a direction that stays there.
#include <string>
#include <vector>

#include "scenario/assembly.hpp"

namespace ofc::campaign {

/// Why a zeta(0) has no initial state: empty when it has one.
struct InitialStateError {
  std::string reason;
  bool ok() const { return reason.empty(); }
};

/// Set instance.s0, instance.controller.v_e0 and instance.controller.X_e0 so that the run starts
/// at zeta(0) = `zeta` (size 4p). On failure (|eps~| > 1, unreachable pose, a joint limit or a
/// singularity at t = 0) the instance is left unchanged and the reason returned.
InitialStateError set_initial_zeta(const scenario::Problem& problem, scenario::Instance& instance,
                                   const std::vector<double>& zeta);

/// The largest s with |eps~| <= 1 in every attitude block of s * direction's e_d and e_e parts
/// (+inf when the direction has no attitude component).
double attitude_scale_limit(const systems::Layout& L, const std::vector<double>& direction);

/// Names of the 4p components of zeta (33), 1-based within each block: "sigma_d[1]" ..
/// "e_e[p]", with "(x)" / "(att)" marking position and attitude entries.
std::vector<std::string> zeta_labels(const systems::Layout& L);

}  // namespace ofc::campaign
