#pragma once
/// k free rigid bodies, optionally translating: the `rigid_body` (k = 1, attitude only) and
/// `rigid_bodies` systems of docs/model.md §1.
///
/// Attitude: Euler's equation (34), M_i wdot_i + C(w_i) w_i = u_i with C(w) = -S(M_i w), body frame.
/// Translation (optional): m_i xddot_i = f_i in the base frame. Then n = 3k (0 without
/// translation), l = k, M = blockdiag(m_1 I_3 .. m_k I_3, M_1 .. M_k), C = blockdiag(0, -S(M_i a_i)),
/// g = 0. Coordinates y = [x_1..x_k; Q_1..Q_k], plant state s = [y; v], v = [xdot_1..xdot_k; w_1..w_k].
#include <vector>

#include "systems/mechanical_system.hpp"

namespace ofc::systems {

struct RigidBodyParameters {
  Matrix3d inertia = Matrix3d::Identity();  ///< [kg m^2] about the centre of mass, body frame
  double mass = 1.0;                        ///< [kg] (used only with translation)
};

class RigidBodies final : public MechanicalSystem {
 public:
  /// Throws std::invalid_argument on a non-SPD inertia, a non-positive mass or too many bodies.
  RigidBodies(std::vector<RigidBodyParameters> bodies, bool translation);

  int body_count() const { return static_cast<int>(bodies_.size()); }
  bool translation() const { return translation_; }
  const RigidBodyParameters& body(int i) const { return bodies_[i]; }

  Layout layout() const override { return layout_; }
  int coordinate_count() const override { return layout_.n + 4 * layout_.l; }
  ChannelRange default_range(int channel) const override;
  void configuration(const double* y, Configuration& X) const override;
  void align_coordinates(double* y, const Configuration& X_d) const override;
  void velocity_from_rate(const double* y, const double* y_dot, Vec& v) const override;

  std::unique_ptr<ModelPoint> make_point() const override;
  void evaluate(const double* y, ModelPoint& point) const override;
  void C(const ModelPoint& point, const Vec& a, Mat& C_out) const override;

  int state_size() const override { return coordinate_count() + layout_.p(); }
  int actuator_count() const override { return layout_.p(); }
  void rhs(double t, const double* s, const double* c, double* s_dot) const override;
  void velocity(const double* s, Vec& v) const override;
  void normalise(double* s) const override;
  void actuator_command(const double* y, const Vec& u, double* c) const override;
  std::vector<int> quaternion_blocks() const override;
  int free_body_count() const override { return body_count(); }
  bool coordinates_from_configuration(const Configuration& X, double* y) const override;
  std::optional<double> uniform_C_bound() const override;

  /// Index of body i's quaternion [eta, eps] in y (and s).
  int quaternion_offset(int i) const { return layout_.n + 4 * i; }

 private:
  std::vector<RigidBodyParameters> bodies_;
  std::vector<Matrix3d> inertia_inverse_;  // precomputed once: the RHS solves with it every call
  bool translation_;
  Layout layout_;
};

}  // namespace ofc::systems
