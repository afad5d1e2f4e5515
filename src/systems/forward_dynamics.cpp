#include "systems/forward_dynamics.hpp"

#include <Eigen/Cholesky>

#include "systems/crba.hpp"
#include "systems/kinematics.hpp"
#include "systems/rnea.hpp"

namespace ofc::systems {

JointVec forward_dynamics(const RobotChain& chain, const JointVec& q, const JointVec& qdot, const JointVec& tau) {
  ChainTerms t;         // on the stack: no allocation
  frames(chain, q, t);  // the plant needs no Jacobian
  crba_at_frames(chain, t, DynamicsLevel::mass_gravity);
  const JointVec rhs = tau - coriolis_torque(t, qdot) - gravity_torque(chain, t);
  return Eigen::LLT<JointMat>(t.M_q).solve(rhs);
}

}  // namespace ofc::systems
