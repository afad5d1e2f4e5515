#include "export/model_tables.hpp"

#include <stdexcept>

#include "systems/robot_chain.hpp"

namespace ofc::exporter {

namespace {

std::vector<double> row_major(const Matrix3d& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
}

std::vector<double> entries(const Vector3d& v) { return {v(0), v(1), v(2)}; }

std::vector<double> entries(const systems::JointVec& v) { return {v.data(), v.data() + v.size()}; }

ModelPart free_bodies_part(const systems::MechanicalSystem& model, Precision pr) {
  // M is constant for free bodies (blockdiag(m_i I_3, J_i), docs/model.md §1): evaluated once at
  // the identity attitudes, and the body inertias J_i read from its diagonal blocks for C(a).
  const systems::Layout L = model.layout();
  const int n = L.n, l = L.l, p = L.p();
  std::vector<double> y(static_cast<std::size_t>(model.coordinate_count()), 0.0);
  for (int i = 0; i < l; ++i) y[static_cast<std::size_t>(n + 4 * i)] = 1.0;
  auto point = model.make_point();
  model.evaluate(y.data(), *point);
  std::vector<double> m_rows;
  for (int r = 0; r < p; ++r)
    for (int c = 0; c < p; ++c) m_rows.push_back(point->M(r, c));
  std::vector<std::vector<double>> inertia;
  for (int i = 0; i < l; ++i) inertia.push_back(row_major(point->M.block<3, 3>(n + 3 * i, n + 3 * i)));
  // The C forms C(a) = blockdiag(0, -S(J_i a_i)) and g = 0: check that this is the system's model.
  Vec a(p);
  for (int j = 0; j < p; ++j) a[j] = 0.3 + 0.1 * j;
  Mat C;
  model.C(*point, a, C);
  Mat expected = Mat::Zero(p, p);
  for (int i = 0; i < l; ++i) {
    const int o = n + 3 * i;
    const Vector3d h = point->M.block<3, 3>(o, o) * a.segment<3>(o);
    expected.block<3, 3>(o, o) << 0.0, h(2), -h(1), -h(2), 0.0, h(0), h(1), -h(0), 0.0;
  }
  if ((C - expected).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + expected.cwiseAbs().maxCoeff()) ||
      point->g.cwiseAbs().maxCoeff() != 0.0)
    throw std::invalid_argument(
        "the system's C(X, a) or g is not that of free rigid bodies, which is all the exported C implements");
  ModelPart part;
  part.templates = {"free_bodies.c.in"};
  part.rates_template = "free_bodies_rates.c.in";
  part.values["MODEL_M"] = c_array(m_rows, pr);
  part.values["INERTIA"] = c_rows(inertia, 9, pr);
  part.description = n > 0 ? "rigid_bodies with translation" : (l == 1 ? "rigid_body" : "rigid_bodies (attitude only)");
  return part;
}

ModelPart arm_part(const systems::MechanicalSystem& model, ExportedModel kind, Precision pr) {
  const systems::RobotChain& chain = *model.joint_chain();
  const systems::ChainFriction& friction = *model.joint_friction();
  const int nj = chain.n();
  std::vector<std::vector<double>> R, p, axis, com, I;
  std::vector<double> mass;
  for (const systems::ChainJoint& j : chain.joints) {
    R.push_back(row_major(j.R));
    p.push_back(entries(j.p));
    axis.push_back(entries(j.axis));
    mass.push_back(j.inertial.m);
    com.push_back(entries(j.inertial.com));
    I.push_back(row_major(j.inertial.I));
  }
  ModelPart part;
  part.values["NJ"] = std::to_string(nj);
  part.values["JOINT_R"] = c_rows(R, 9, pr);
  part.values["JOINT_P"] = c_rows(p, 3, pr);
  part.values["JOINT_AXIS"] = c_rows(axis, 3, pr);
  part.values["LINK_M"] = c_array(mass, pr);
  part.values["LINK_COM"] = c_rows(com, 3, pr);
  part.values["LINK_I"] = c_rows(I, 9, pr);
  part.values["GRAVITY"] = c_array(entries(chain.gravity), pr);
  part.values["ROTOR"] = c_array(entries(chain.rotor_inertia), pr);
  part.templates = {"chain.c.in"};
  const bool with_friction = friction.any();
  part.values["MODEL_FRICTION"] = with_friction ? "1" : "0";
  if (with_friction) {
    part.templates.push_back("friction.c.in");
    part.values["FR_FV"] = c_array(entries(friction.Fv), pr);
    part.values["FR_FC"] = c_array(entries(friction.Fc), pr);
    part.values["FR_FS"] = c_array(entries(friction.Fs), pr);
    part.values["FR_VS"] = c_array(entries(friction.vs), pr);
    part.values["FR_EPS"] = c_array(entries(friction.eps), pr);
  }
  if (kind == ExportedModel::arm_operational) {
    part.templates.push_back("arm_operational.c.in");
    part.rates_template = "arm_operational_rates.c.in";
    part.values["TIP_R"] = c_array(row_major(chain.R_tip), pr);
    part.values["TIP_P"] = c_array(entries(chain.p_tip), pr);
    part.description = "manipulator in operational space (" + std::to_string(nj) + " joints, flange pose, docs/model.md §1.1)";
  } else {
    part.templates.push_back("arm_joint.c.in");
    part.rates_template = "arm_joint_rates.c.in";
    part.description = "manipulator in joint space (" + std::to_string(nj) + " joints, docs/model.md §1.2)";
  }
  return part;
}

}  // namespace

ExportedModel exported_model(const systems::MechanicalSystem& model) {
  if (!model.joint_chain()) return ExportedModel::free_bodies;
  if (model.joint_space()) return ExportedModel::arm_joint;
  const systems::Layout L = model.layout();
  if (L.n == 3 && L.l == 1 && model.joint_chain()->n() == 6) return ExportedModel::arm_operational;
  throw std::invalid_argument(
      "an arm with " + std::to_string(model.joint_chain()->n()) + " joints and " + std::to_string(L.l) +
      " bodies in SO(3): the exported C implements the 6-joint arm in operational space and arms in joint space");
}

ModelPart model_part(const systems::MechanicalSystem& model, ExportedModel kind, Precision precision) {
  return kind == ExportedModel::free_bodies ? free_bodies_part(model, precision) : arm_part(model, kind, precision);
}

}  // namespace ofc::exporter
