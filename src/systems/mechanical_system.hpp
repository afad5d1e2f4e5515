#pragma once
/// The class of systems (5): M(X) vdot + C(X, v) v + g(X) = u on R^n x SO(3)^l.
///
/// One small abstract interface with const methods (Drake style) serves the rigid body, several
/// rigid bodies and the manipulator; the controllers, sensors and loop see only this. A system
/// object holds immutable parameters and is shared freely across threads; everything that
/// evolves (plant state, controller states, workspaces) belongs to the run.
///
/// Three vectors appear:
///  - the measured *coordinates* y: what a sensor reads (positions and quaternion components
///    [eta, eps] of each body for free bodies; joint angles q for the manipulator);
///  - the *plant state* s = [y; nu] integrated by SUNDIALS (nu = v for free bodies, qdot for
///    the arm);
///  - the *actuator command* c applied to the plant (u for free bodies, tau = J^T u (41)).
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "math/quaternion.hpp"
#include "math/types.hpp"

namespace ofc::systems {

struct RobotChain;     // systems/robot_chain.hpp
struct ChainFriction;  // systems/robot_chain.hpp

/// Block structure of R^n x SO(3)^l: p = m = n + 3l.
struct Layout {
  int n = 0;  ///< generalised coordinates in R^n
  int l = 0;  ///< bodies whose attitude is in SO(3)
  int p() const { return n + 3 * l; }
};

/// X = {x, Q_1..Q_l}.
struct Configuration {
  Vec x;                              ///< size n
  std::array<Quaternion, kMaxL> Q{};  ///< first l used; each maps body frame -> base frame
};

/// A sensor channel's default full-scale range, used when a scenario gives none.
struct ChannelRange {
  double lo = -1.0;
  double hi = 1.0;
  bool has_default = true;  ///< false: the scenario must give a range (e.g. positions)
};

/// One joint of an arm as setup code needs it (limits checks, messages).
struct JointInfo {
  std::string name;                      ///< the robot file's joint name, or "joint i"
  double lower = -1.0e9, upper = 1.0e9;  ///< travel limits [rad]
};

/// The model evaluated at one configuration: M and g, plus whatever a system caches to form
/// C(X, a) for several a without recomputing its kinematics.
struct ModelPoint {
  virtual ~ModelPoint() = default;
  Mat M;  ///< p x p, symmetric positive definite (Property 1)
  Vec g;  ///< p, potential forces
};

class MechanicalSystem {
 public:
  virtual ~MechanicalSystem() = default;

  virtual Layout layout() const = 0;

  // -- coordinates and configuration -------------------------------------------------------
  virtual int coordinate_count() const = 0;
  virtual ChannelRange default_range(int channel) const = 0;
  /// X from coordinates y (quaternions normalised; sign as stored in y).
  virtual void configuration(const double* y, Configuration& X) const = 0;
  /// Flip the quaternion blocks of y into the hemisphere of the desired attitudes (docs/model.md §3).
  virtual void align_coordinates(double* y, const Configuration& X_d) const = 0;
  /// v from y and its time derivative y_dot (rigid bodies: (38); arm: J(q) qdot).
  virtual void velocity_from_rate(const double* y, const double* y_dot, Vec& v) const = 0;
  /// Smallest singular value of the map qdot -> v at y (kinematic singularity check); +inf if
  /// none. Far from a singularity a system may return a lower bound instead (cheaper); within
  /// 0.05 of one it returns the exact value.
  virtual double min_singular_value(const double* /*y*/) const { return 1e300; }
  /// An arm's joint list, base to tip (its kinematics and inertias, rotor inertias and gravity),
  /// for code that generates the model elsewhere (`ofc export`); nullptr for a system that is not
  /// an arm. The list is the model this instance evaluates, whatever file it came from.
  virtual const RobotChain* joint_chain() const { return nullptr; }
  /// The per-joint friction this instance applies (a plant) or compensates (a controller model);
  /// nullptr when joint_chain() is.
  virtual const ChainFriction* joint_friction() const { return nullptr; }

  // -- model terms (5), as the controller evaluates them ---------------------------------------
  virtual std::unique_ptr<ModelPoint> make_point() const = 0;
  /// Fill M(X), g(X) and the cache at coordinates y.
  virtual void evaluate(const double* y, ModelPoint& point) const = 0;
  /// Fill at least M(X) (and g(X)) at y, for callers that need no C(X, a) afterwards (logging V):
  /// a system may skip the terms only C needs. `point` then serves only M and g, until the next
  /// evaluate. M is the same as evaluate's, bit for bit.
  virtual void evaluate_inertia(const double* y, ModelPoint& point) const { evaluate(y, point); }
  /// C(X, a) at the evaluated point (Property 3: linear in a; Property 2: Mdot - 2C skew).
  virtual void C(const ModelPoint& point, const Vec& a, Mat& C_out) const = 0;
  /// Forces the controller's model adds to u at the velocity estimate v (friction it knows of,
  /// docs/reference/scenario.md `controller_model.friction`); zero for models without such terms.
  virtual void compensation(const ModelPoint& /*point*/, const Vec& v, Vec& f) const { f.setZero(v.size()); }

  // -- plant --------------------------------------------------------------------------------
  virtual int state_size() const = 0;      ///< size of s = [y; nu]
  virtual int actuator_count() const = 0;  ///< size of c
  /// s_dot = f(t, s, c) with the command c held.
  virtual void rhs(double t, const double* s, const double* c, double* s_dot) const = 0;
  /// The plant's true velocity v at state s.
  virtual void velocity(const double* s, Vec& v) const = 0;
  /// Re-normalise the quaternions of s (between integrator restarts, never inside the RHS). Only
  /// the coordinate part is touched, so this applies to a coordinate vector y as well.
  virtual void normalise(double* s) const = 0;
  /// Actuator command from u at measured coordinates y: c = u, or tau = J^T(q) u (41).
  virtual void actuator_command(const double* y, const Vec& u, double* c) const = 0;
  /// Offsets in s (and y) of the unit-quaternion blocks [eta, eps], for charts on the state
  /// manifold (linearisation). Setup-time use only.
  virtual std::vector<int> quaternion_blocks() const { return {}; }
  /// True when c is not u itself (joint torques), so that the CSV logs it as `tau_*`.
  virtual bool logs_actuator_command() const { return false; }
  /// The inverse of actuator_command: u from a command c at coordinates y (u = J^-T tau for the
  /// arm in operational space; u = c otherwise). For a controller that computes c itself.
  virtual void input_from_command(const double* /*y*/, const double* c, Vec& u) const {
    u = Eigen::Map<const Eigen::VectorXd>(c, actuator_count());
  }

  // -- what the system is made of: setup-time queries, so that generic code asks rather than
  //    tests the type (never used in the per-sample path) ----------------------------------------
  /// Free rigid bodies, whose coordinates are their positions and quaternions (rigid_body: 1,
  /// rigid_bodies: k); 0 for an arm.
  virtual int free_body_count() const { return 0; }
  /// Joints of an arm, whose coordinates are its joint angles; 0 for free bodies.
  virtual int joint_count() const { return 0; }
  /// Joint j (< joint_count()): name and limits.
  virtual JointInfo joint(int /*j*/) const { return {}; }
  /// The arm's rest configuration (joint_count() angles, the default initial q); empty otherwise.
  virtual Vec rest_joints() const { return Vec(); }
  /// True when the desired motion is a path in the coordinates themselves (the arm in joint
  /// space: X = q, l = 0), false when it is a motion of the configuration X.
  virtual bool joint_space() const { return false; }
  /// Coordinates y of the configuration X, when they follow from X without an inverse problem
  /// (free bodies: positions and quaternions, rotations up to pi): writes y and returns true.
  /// False (y untouched) for the arm, whose y needs inverse kinematics.
  virtual bool coordinates_from_configuration(const Configuration& /*X*/, double* /*y*/) const { return false; }
  /// A c with ||C(X, a)|| <= c ||a|| for every X, when M is constant and the system knows such a
  /// bound in closed form (free bodies: max_i eig(M_i)); none when the bounds must be sampled.
  virtual std::optional<double> uniform_C_bound() const { return std::nullopt; }
};

}  // namespace ofc::systems
