#include "design/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/number_text.hpp"
#include "scenario/assembly.hpp"

namespace ofc::design {

namespace {

std::string short_number(double x) { return io::significant(x, 4); }

/// The base on its desired motion: continuous time, exact measurements, exact model, the initial
/// state left to its defaults (on the desired motion's start), the true velocity for a
/// passivity law (no estimator error either), no actuator.
scenario::Scenario on_desired_motion(const DesignSpec& spec) {
  scenario::Scenario sc = spec.base;
  sc.period = 0.0;
  sc.sensor.present = false;
  sc.actuator = scenario::ActuatorSpec{};
  sc.controller_model.reset();
  if (!sc.output_feedback()) sc.controller.velocity = controllers::VelocitySource::true_velocity;
  const std::optional<std::vector<double>> q = sc.initial.q;
  sc.initial = scenario::InitialSpec{};
  if (sc.manipulator() && !sc.system.joint_space) sc.initial.q = q;  // the arm's pose needs its joint angles
  if (sc.manipulator() && sc.system.joint_space) sc.initial.q = sc.trajectory.joints_start;  // q(0) = q_d(0)
  sc.simulation.t_final = sc.trajectory.duration;
  return sc;
}

}  // namespace

FeasibilityReport check_feasibility(const DesignSpec& spec) {
  FeasibilityReport report;
  std::optional<std::size_t> limit_req;
  for (std::size_t k = 0; k < spec.requirements.size(); ++k) {
    const Requirement& r = spec.requirements[k];
    if (r.kind == RequirementKind::torque_limit) limit_req = k;
    if (r.kind == RequirementKind::tracking)
      report.notes.push_back(r.key +
                             ": no quantisation floor is checked before the search (certify's l1 bound is a worst case, "
                             "not a floor: docs/reference/design.md#infeasible)");
  }
  if (!limit_req) return report;
  const Requirement& r = spec.requirements[*limit_req];
  const scenario::Scenario sc = on_desired_motion(spec);
  const scenario::Problem problem = scenario::build_problem(sc);
  scenario::Instance in = scenario::build_instance(sc, problem);
  in.options.keep_rows = true;
  const simulation::RunResult run = scenario::run(problem, in);
  if (!run.ok()) {
    report.notes.push_back(r.key + ": not checked: the base on its desired motion did not run (" + run.status + ")");
    return report;
  }
  const systems::MechanicalSystem& plant = *problem.plant;
  const int p = plant.layout().p(), na = plant.actuator_count();
  const std::string prefix = plant.logs_actuator_command() ? "tau_" : "u_";
  const std::size_t nc = run.columns.size();
  std::size_t first = nc;
  for (std::size_t j = 0; j < nc; ++j)
    if (run.columns[j] == prefix + "1") first = j;
  // Off the motion at t = 0 (an arm whose initial joint angles are not its start pose): u_d unknown.
  double e0 = 0.0;
  for (int j = 1; j <= p; ++j) e0 = std::max(e0, std::abs(run.data[static_cast<std::size_t>(j)]));
  if (first == nc || e0 > 1e-9) {
    report.notes.push_back(r.key + ": not checked: the scenario's initial state is not on its desired motion (|e_d(0)| = " +
                           short_number(e0) + "), so the motion's own command is not known without inverse kinematics");
    return report;
  }
  report.motion_peak.assign(static_cast<std::size_t>(na), 0.0);
  long over = 0;
  for (std::size_t i = 0; i < run.row_count(); ++i) {
    const double* row = run.data.data() + i * nc;
    bool any = false;
    for (int c = 0; c < na; ++c) {
      const double v = std::abs(row[first + static_cast<std::size_t>(c)]);
      const double L = r.limit.size() == 1 ? r.limit[0] : r.limit[static_cast<std::size_t>(c)];
      report.motion_peak[static_cast<std::size_t>(c)] = std::max(report.motion_peak[static_cast<std::size_t>(c)], v);
      any = any || v > L;
    }
    over += any;
  }
  const double share = static_cast<double>(over) / static_cast<double>(std::max<std::size_t>(1, run.row_count()));
  std::ostringstream peaks;
  for (int c = 0; c < na; ++c) peaks << (c ? ", " : "") << short_number(report.motion_peak[static_cast<std::size_t>(c)]);
  const std::string what = "the desired motion itself needs |" + prefix.substr(0, prefix.size() - 1) + "| up to [" + peaks.str() +
                           "] (per channel) and more than the limit during " + short_number(100 * share) + "% of it";
  if (share > r.saturated_max) {
    report.infeasible.push_back({*limit_req, what + ", above saturated_max = " + short_number(r.saturated_max) +
                                                 ": any design that tracks the motion saturates at least that often"});
  } else {
    report.notes.push_back(r.key + ": " + what + " (within saturated_max)");
  }
  return report;
}

}  // namespace ofc::design
