#pragma once
/// What a design can be refused for before any search (docs/reference/design.md#infeasible):
/// requirements that no parameter value can meet.
///
///  - `torque_limit` below what the desired motion itself needs. On the desired motion with an
///    exact model, every law of ofc commands u_d = M(X_d) vdot_d + C(X_d, v_d) v_d + g(X_d)
///    (all its error terms vanish), whatever its gains; so a design that tracks the motion
///    commands about u_d. The designer runs the base once in continuous time with exact
///    measurements, the controller's model equal to the plant and the initial state on the
///    desired motion (the loop then stays on it, up to the integrator's error, and logs u_d),
///    and compares |c_d,i(t)| with the limit L_i: when the fraction of the motion's logged
///    instants at which some channel needs more than L_i exceeds `saturated_max`, no gain can
///    track the motion within the limit. An arm in operational space whose initial joint angles
///    are not on the desired motion is not checked (said so): its u_d would need the inverse
///    kinematics of the start pose.
///  - A tracking bound below the certified quantisation floor needs `ofc certify`, which this
///    build does not have: not checked (said so).
#include <string>
#include <vector>

#include "design/design_spec.hpp"

namespace ofc::design {

struct Infeasible {
  std::size_t requirement = 0;  ///< index in DesignSpec::requirements
  std::string reason;
};

struct FeasibilityReport {
  std::vector<Infeasible> infeasible;
  std::vector<std::string> notes;   ///< what was checked, and what could not be
  std::vector<double> motion_peak;  ///< per command channel: max over the motion of |c_d,i| (with a torque_limit)
};

/// Throws InputError for a base that cannot run (already refused by the reader, in practice).
FeasibilityReport check_feasibility(const DesignSpec& spec);

}  // namespace ofc::design
