#pragma once
/// The project's DH arm (configs/robots/comau_smart3s_proxy.json) as the oracle tests of the chain
/// algorithms need it: the robot file through the loader (so its joint list, converted from the
/// DH table at load time), the same arm built by KDL straight from the DH rows (an independent
/// conversion), and reproducible random cases.
#include <cstdint>
#include <kdl/chain.hpp>
#include <kdl/jntarray.hpp>
#include <random>
#include <string>
#include <vector>

#include "io/robot_file.hpp"
#include "systems/robot_chain.hpp"

#ifndef OFC_SOURCE_DIR
#error "OFC_SOURCE_DIR is set by CMake (paths come from the build, never from a literal)"
#endif

namespace ofc::test {

inline const systems::RobotModel& dh_proxy() {
  static const systems::RobotModel model =
      io::load_robot_model(std::string(OFC_SOURCE_DIR) + "/configs/robots/comau_smart3s_proxy.json");
  return model;
}

/// Uniform doubles from std::mt19937_64 by a written-out transform (53 random mantissa bits), so
/// the samples are the same with every standard library.
class DhSampler {
 public:
  explicit DhSampler(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(rng_() >> 11) * 0x1.0p-53); }
  Vector6d vector(double lo, double hi) {
    Vector6d v;
    for (int i = 0; i < 6; ++i) v[i] = uniform(lo, hi);
    return v;
  }

 private:
  std::mt19937_64 rng_;
};

/// One random case: configuration over a full turn, rates and two spare vectors up to 2 rad/s.
struct DhCase {
  Vector6d q, qdot, a, b;
};

inline std::vector<DhCase> dh_cases(std::uint64_t seed, int count = 50) {
  constexpr double kPi = 3.14159265358979323846;
  DhSampler s(seed);
  std::vector<DhCase> out(count);
  for (DhCase& c : out) {
    c.q = s.vector(-kPi, kPi);
    c.qdot = s.vector(-2.0, 2.0);
    c.a = s.vector(-2.0, 2.0);
    c.b = s.vector(-2.0, 2.0);
  }
  return out;
}

/// The arm as a KDL chain from the DH rows: segment i = joint about z_{i-1}, then the DH
/// transform with theta0 (so KDL's joint angle is q_i itself), and the link inertia expressed in
/// the segment's tip frame = DH frame i. KDL's RigidBodyInertia takes the COM and the inertia
/// ABOUT THE COM. Rotor inertias are left out (KDL 1.5 would add Joint inertia to H's diagonal
/// only; the tests add them themselves so the check does not depend on the KDL version).
inline KDL::Chain kdl_chain_from_dh(const systems::RobotModel& m) {
  KDL::Chain chain;
  for (int i = 0; i < 6; ++i) {
    const systems::DHRow& r = m.dh[i];
    const systems::LinkInertial& l = m.links[i];
    const KDL::RotationalInertia I(l.I(0, 0), l.I(1, 1), l.I(2, 2), l.I(0, 1), l.I(0, 2), l.I(1, 2));
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(r.a, r.alpha, r.d, r.theta0),
                                  KDL::RigidBodyInertia(l.m, KDL::Vector(l.com.x(), l.com.y(), l.com.z()), I)));
  }
  return chain;
}

inline KDL::JntArray kdl_joints(const Eigen::VectorXd& v) {
  KDL::JntArray a(static_cast<unsigned>(v.size()));
  a.data = v;
  return a;
}

}  // namespace ofc::test
