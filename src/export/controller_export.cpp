#include "export/controller_export.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "export/model_tables.hpp"
#include "export/templates.hpp"

namespace ofc::exporter {

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::vector<double> to_vector(const Vec& v) { return {v.data(), v.data() + v.size()}; }

std::string range(int from, int to) { return std::to_string(from) + ".." + std::to_string(to); }

std::string comment_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += " *   " + l + "\n";
  return s;
}

/// The layout comments of the header: y, u and ref, entry by entry.
void layout_values(ExportedModel kind, const systems::Layout& L, TemplateValues& v) {
  const int n = L.n, l = L.l;
  std::vector<std::string> y, u, ref;
  if (kind == ExportedModel::arm_operational) {
    y.push_back("y[0..5]  joint angles q_1..q_6 [rad] (the joint coordinates of the robot file)");
    u.push_back("u[0..5]  joint torques tau = J^T u (41) [N m]");
  } else if (kind == ExportedModel::arm_joint) {
    y.push_back("y[" + range(0, n - 1) + "]  joint angles q_1..q_" + std::to_string(n) +
                " [rad] (the joint coordinates of the robot file)");
    u.push_back("u[" + range(0, n - 1) + "]  joint torques tau = u [N m]");
  } else {
    for (int i = 0; i < l && n > 0; ++i)
      y.push_back("y[" + range(3 * i, 3 * i + 2) + "]  position of body " + std::to_string(i + 1) + " [m], base frame");
    for (int i = 0; i < l; ++i)
      y.push_back("y[" + range(n + 4 * i, n + 4 * i + 3) + "]  attitude quaternion {eta, eps} of body " + std::to_string(i + 1));
    for (int i = 0; i < l && n > 0; ++i)
      u.push_back("u[" + range(3 * i, 3 * i + 2) + "]  force on body " + std::to_string(i + 1) + " [N], base frame");
    for (int i = 0; i < l; ++i)
      u.push_back("u[" + range(n + 3 * i, n + 3 * i + 2) + "]  moment on body " + std::to_string(i + 1) +
                  " [N m], its body frame");
  }
  const std::string what = kind == ExportedModel::arm_joint ? "joint angles" : "positions";
  if (n > 0) {
    ref.push_back("ref[" + range(0, n - 1) + "]  x_d (" + what + ")" +
                  (kind == ExportedModel::arm_joint ? " [rad]" : " [m], base frame"));
    ref.push_back("ref[" + range(n, 2 * n - 1) + "]  xdot_d");
    ref.push_back("ref[" + range(2 * n, 3 * n - 1) + "]  xddot_d");
  }
  for (int i = 0; i < l; ++i) {
    const int o = 3 * n + 10 * i;
    ref.push_back("ref[" + range(o, o + 3) + "]  Q_d of body " + std::to_string(i + 1) + ", then ref[" + range(o + 4, o + 6) +
                  "] w_d^0 [rad/s] and ref[" + range(o + 7, o + 9) + "] wdot_d^0 [rad/s^2], base frame");
  }
  v["Y_LAYOUT"] = comment_lines(y);
  v["Y_NOTE"] = kind != ExportedModel::free_bodies
                    ? std::string()
                    : std::string(
                          " *   Quaternions are scalar first {eta, eps}, body frame -> base frame (R(Q) maps body\n"
                          " *   coordinates to base coordinates), and are expected normalised (ofc normalises the quantised\n"
                          " *   measurement before its controller sees it); their sign does not matter.\n");
  v["U_LAYOUT"] = comment_lines(u);
  v["REF_LAYOUT"] = comment_lines(ref);
}

/// The desired motion's constants (docs/reference/scenario.md `trajectory`).
void motion_values(const trajectory::DesiredMotion& motion, Precision pr, TemplateValues& v) {
  std::vector<std::vector<double>> q_start, axis, axis_unit;
  std::vector<double> angle;
  for (const auto& a : motion.attitude()) {
    q_start.push_back({a.start.eta, a.start.eps(0), a.start.eps(1), a.start.eps(2)});
    axis.push_back({a.axis(0), a.axis(1), a.axis(2)});
    const Vector3d u = a.axis.normalized();  // from_angle_axis normalises the stored axis again
    axis_unit.push_back({u(0), u(1), u(2)});
    angle.push_back(a.angle);
  }
  v["DURATION"] = c_number(motion.duration(), Precision::double_precision);
  v["DURATION_LITERAL"] = c_number(motion.duration(), pr);
  v["X_START"] = c_array(to_vector(motion.position_start()), pr);
  v["X_DISP"] = c_array(to_vector(motion.displacement()), pr);
  v["Q_START"] = c_rows(q_start, 4, pr);
  v["AXIS"] = c_rows(axis, 3, pr);
  v["AXIS_UNIT"] = c_rows(axis_unit, 3, pr);
  v["ANGLE"] = c_array(angle, pr);
}

void precision_values(Precision pr, TemplateValues& v) {
  const bool f = pr == Precision::float_precision;
  v["PRECISION"] = f ? "float" : "double";
  v["REAL"] = f ? "float" : "double";
  v["LIT"] = f ? "x##f" : "x";
  for (const char* fn : {"sqrt", "cos", "sin", "fabs", "exp", "tanh"}) v[upper(fn)] = std::string(fn) + (f ? "f" : "");
}

}  // namespace

bool valid_prefix(const std::string& prefix) {
  if (prefix.empty() || prefix.size() > 32 || !std::isalpha(static_cast<unsigned char>(prefix[0]))) return false;
  return std::all_of(prefix.begin(), prefix.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

ExportedCode export_controller(const scenario::Scenario& sc, const scenario::Problem& problem, const scenario::Instance& in,
                               const ExportOptions& opt) {
  if (!valid_prefix(opt.prefix))
    throw InputError(
        sc.file, "",
        "--prefix `" + opt.prefix + "`: expected a C identifier prefix ([A-Za-z][A-Za-z0-9_]*, at most 32 characters)");
  const systems::MechanicalSystem& model = *problem.model;
  ExportedModel kind{};
  try {
    kind = exported_model(model);
  } catch (const std::invalid_argument& e) {
    throw InputError(sc.file, "system", std::string("not exportable: ") + e.what());
  }
  if (!(in.options.T > 0.0))
    throw InputError(sc.file, "sampling.period",
                     "expected a sampling period > 0: the exported controller is the sampled-data one");
  const scenario::ControllerChoice& choice = in.controller;
  if (!choice.output_feedback && choice.velocity == controllers::VelocitySource::true_velocity)
    throw InputError(
        sc.file, "controller.velocity",
        "`true` is the plant's own velocity, which a target cannot measure: export `quaternion_filter` or `difference`");
  if (choice.X_e0)
    throw InputError(sc.file, "controller", "an initial estimate other than the first measurement is not exportable");

  const Precision pr = opt.precision;
  ModelPart part;
  try {
    part = model_part(model, kind, pr);
  } catch (const std::invalid_argument& e) {
    throw InputError(sc.file, "system", std::string("not exportable: ") + e.what());
  }
  const systems::Layout L = model.layout();
  const int n = L.n, l = L.l, p = L.p(), ny = model.coordinate_count();
  const std::string P = opt.prefix, PM = upper(opt.prefix);
  const std::string R = P + "real";
  const int nxa = std::max(n, 1), nla = std::max(l, 1);

  TemplateValues v = part.values;
  v["HEADER"] = P + "controller.h";
  v["SOURCE"] = P + "controller.c";
  v["GUARD"] = PM + "CONTROLLER_H";
  v["NAME"] = sc.name;
  v["SYSTEM"] = part.description;
  v["CONTROLLER"] =
      choice.output_feedback
          ? "output-feedback controller (22) + observer (24)"
          : std::string("passivity baseline (37)/(42) with the ") +
                (choice.velocity == controllers::VelocitySource::quaternion_filter ? "quaternion_filter" : "difference") +
                " velocity estimate";
  v["P"] = P;
  v["PM"] = PM;
  precision_values(pr, v);
  layout_values(kind, L, v);
  motion_values(*problem.motion, pr, v);
  v["PERIOD_LITERAL"] = c_number(in.options.T, Precision::double_precision);
  v["PERIOD"] = c_number(in.options.T, pr);
  v["N"] = std::to_string(n);
  v["L"] = std::to_string(l);
  v["NP"] = std::to_string(p);
  v["NY"] = std::to_string(ny);
  v["NU"] = std::to_string(p);
  v["NREF"] = std::to_string(3 * n + 10 * l);
  v["NXA"] = std::to_string(nxa);
  v["NLA"] = std::to_string(nla);
  v["KP"] = c_array(to_vector(in.gains.Kp), pr);
  v["KV"] = c_array(to_vector(in.gains.Kv), pr);
  v["LD"] = c_array(to_vector(in.gains.Lambda_d), pr);

  std::vector<std::string> source = {"common.c.in"};
  source.insert(source.end(), part.templates.begin(), part.templates.end());
  if (choice.output_feedback) {
    v["STATE_FIELDS"] = "  " + R + " z[" + std::to_string(p) + "];      /* observer state z (24) */\n" + "  " + R + " xe[" +
                        std::to_string(nxa) + "];     /* x_e" + (n ? "" : " (unused: n = 0)") + " */\n" + "  " + R + " qe[" +
                        std::to_string(nla) + "][4];  /* Q_e of each body" + (l ? "" : " (unused: l = 0)") + " */\n";
    v["LP"] = c_array(to_vector(in.gains.Lp), pr);
    v["LV"] = c_array(to_vector(in.gains.Lv), pr);
    v["LE"] = c_array(to_vector(in.gains.Lambda_e), pr);
    v["VE0"] = c_array(to_vector(choice.v_e0.size() ? choice.v_e0 : Vec(Vec::Zero(p))), pr);
    source.push_back("output_feedback.c.in");
  } else {
    v["STATE_FIELDS"] = "  " + R + " yp[" + std::to_string(ny) + "];   /* the previous (aligned) measurement y_k-1 */\n" + "  " +
                        R + " ydp[" + std::to_string(ny) + "];  /* the previous filtered rate y'_k-1 */\n";
    const bool filter = choice.velocity == controllers::VelocitySource::quaternion_filter;
    v["VELOCITY_FILTER"] = filter ? "1" : "0";
    v["FILTER_TAU"] = c_number(filter ? choice.filter_tau : 0.0, pr);  // in an #if 0 block for the difference
    source.push_back(part.rates_template);
    source.push_back("passivity.c.in");
  }
  source.push_back("api.c.in");

  std::vector<std::string> names = {"controller.h.in"};
  names.insert(names.end(), source.begin(), source.end());
  const std::vector<std::string> texts = fill(names, v);
  ExportedCode out;
  out.header_name = v["HEADER"];
  out.source_name = v["SOURCE"];
  out.header = texts[0];
  for (std::size_t i = 1; i < texts.size(); ++i) out.source += (i > 1 ? "\n" : "") + texts[i];
  return out;
}

}  // namespace ofc::exporter
