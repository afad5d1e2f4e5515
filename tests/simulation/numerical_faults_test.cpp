// Numerical faults are statuses, never aborts (issue 9): what a sweep's computed value or a
// tuner's candidate can put into a run and a scenario file cannot (JSON holds no NaN), a
// singular or non-finite model, `difference` velocity in continuous time, and a commanded motion
// that drives the arm through its wrist singularity.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <limits>

#include "io/robot_library.hpp"
#include "io/tune_file.hpp"
#include "scenario/assembly.hpp"
#include "support/comau_proxy.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"
#include "systems/rigid_bodies.hpp"
#include "tuning/objective.hpp"

namespace ofc::simulation {
namespace {

using nlohmann::json;
using namespace scenario;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Loop {
  Problem problem;
  Instance instance;
};

Loop spacecraft_run(json j = test::spacecraft_scenario()) {
  j["simulation"]["t_final"] = 0.5;
  const scenario::Scenario sc = test::scenario_from(j);
  Loop r;
  r.problem = build_problem(sc);
  r.instance = build_instance(sc, r.problem);
  return r;
}

TEST(NumericalFaults, NonFiniteOrNonPositiveGainsAreAnInvalidInputStatus) {
  for (const double bad : {kNaN, kInf, 0.0, -1.0}) {
    Loop r = spacecraft_run();
    r.instance.gains.Kv(1) = bad;
    const RunResult res = run(r.problem, r.instance);
    EXPECT_EQ(res.outcome, Outcome::invalid_input);
    EXPECT_TRUE(res.status.starts_with("invalid input: gain Kv entry 2 is ")) << res.status;
    EXPECT_EQ(res.rows, 0);
  }
  Loop r = spacecraft_run();
  r.instance.gains.Lambda_e(0) = kNaN;  // an observer gain
  EXPECT_TRUE(run(r.problem, r.instance).status.starts_with("invalid input: gain Lambda_e entry 1"))
      << run(r.problem, r.instance).status;
}

TEST(NumericalFaults, NonFiniteTimesAndStatesAreAnInvalidInputStatus) {
  Loop r = spacecraft_run();
  r.instance.options.T = kNaN;
  EXPECT_TRUE(run(r.problem, r.instance).status.starts_with("invalid input: sampling period"));
  r = spacecraft_run();
  r.instance.options.t_final = kInf;
  EXPECT_TRUE(run(r.problem, r.instance).status.starts_with("invalid input: t_final"));
  r = spacecraft_run();
  r.instance.s0(5) = kNaN;
  EXPECT_EQ(run(r.problem, r.instance).status, "invalid input: the initial state is not finite");
}

TEST(NumericalFaults, DifferenceVelocityInContinuousTimeIsAnInvalidInputStatus) {
  json j = test::spacecraft_scenario();
  j["controller"] = {{"type", "passivity"}, {"velocity", "difference"}, {"Kp", 1600}, {"Kv", 35}, {"Lambda_d", 0.01}};
  Loop r = spacecraft_run(j);
  r.instance.options.T = 0.0;  // a sweep over sampling.period reaching 0
  const RunResult res = run(r.problem, r.instance);
  EXPECT_EQ(res.outcome, Outcome::invalid_input);
  EXPECT_NE(res.status.find("`difference` velocity needs a sampling period T > 0"), std::string::npos) << res.status;
}

TEST(NumericalFaults, AModelWhoseInertiaIsNotFiniteOrSingularIsRefused) {
  // RigidBodies refuses it when it is built (a library user), ...
  for (const double bad : {kNaN, kInf, 0.0}) {
    systems::RigidBodyParameters b;
    b.inertia = Eigen::Vector3d(1.4, 0.882, bad).asDiagonal();
    EXPECT_THROW(systems::RigidBodies({b}, false), std::invalid_argument) << bad;
  }
  // ... and a model that produces a non-SPD M(q(0)) anyway (here a hand-written system that
  // returns a singular M) makes the run an invalid-input status, not a crash or a NaN history.
  struct SingularModel : systems::MechanicalSystem {
    std::shared_ptr<const systems::MechanicalSystem> inner;
    explicit SingularModel(std::shared_ptr<const systems::MechanicalSystem> m) : inner(std::move(m)) {}
    systems::Layout layout() const override { return inner->layout(); }
    int coordinate_count() const override { return inner->coordinate_count(); }
    systems::ChannelRange default_range(int c) const override { return inner->default_range(c); }
    void configuration(const double* y, systems::Configuration& X) const override { inner->configuration(y, X); }
    void align_coordinates(double* y, const systems::Configuration& X) const override { inner->align_coordinates(y, X); }
    void velocity_from_rate(const double* y, const double* yd, Vec& v) const override { inner->velocity_from_rate(y, yd, v); }
    std::unique_ptr<systems::ModelPoint> make_point() const override { return inner->make_point(); }
    void evaluate(const double* y, systems::ModelPoint& pt) const override {
      inner->evaluate(y, pt);
      pt.M.row(2).setZero();
      pt.M.col(2).setZero();
    }
    void C(const systems::ModelPoint& pt, const Vec& a, Mat& out) const override { inner->C(pt, a, out); }
    int state_size() const override { return inner->state_size(); }
    int actuator_count() const override { return inner->actuator_count(); }
    void rhs(double t, const double* s, const double* c, double* sd) const override { inner->rhs(t, s, c, sd); }
    void velocity(const double* s, Vec& v) const override { inner->velocity(s, v); }
    void normalise(double* s) const override { inner->normalise(s); }
    void actuator_command(const double* y, const Vec& u, double* c) const override { inner->actuator_command(y, u, c); }
    std::vector<int> quaternion_blocks() const override { return inner->quaternion_blocks(); }
  };
  Loop r = spacecraft_run();
  r.problem.model = std::make_shared<SingularModel>(r.problem.model);
  const RunResult res = run(r.problem, r.instance);
  EXPECT_EQ(res.outcome, Outcome::invalid_input);
  EXPECT_EQ(res.status,
            "invalid input: the controller model's inertia matrix M(q(0)) is not finite and positive definite (Property 1)");
}

TEST(NumericalFaults, ATunerCandidateThatMakesAnInvalidScenarioIsAFailedEvaluation) {
  const std::string dir = std::filesystem::temp_directory_path() / ("ofc_faults_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  test::write_text(dir + "/base.json", test::spacecraft_scenario().dump());
  test::write_text(dir + "/tune.json", R"({"base": "base.json", "algorithm": "LN_COBYLA", "max_evals": 5,
    "parameters": {"controller.Kv": {"min": 5, "max": 160, "log": true}},
    "objective": {"weights": {"rms_att": 1}}, "seeds": [1, 2], "constraints": {"max_command": 100}})");
  const tuning::TuneSpec spec = io::load_tune(dir + "/tune.json").spec;
  const tuning::Objective J(spec, 1);
  const tuning::Evaluation e = J({kNaN});
  EXPECT_EQ(e.failed, 2);
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(e.J, tuning::Objective::kFailurePenalty + 2);
  ASSERT_EQ(e.runs.size(), 2u);
  EXPECT_EQ(e.runs[0].outcome, Outcome::invalid_input);
  EXPECT_NE(e.runs[0].status.find("controller.Kv"), std::string::npos) << e.runs[0].status;
  EXPECT_NE(e.runs[0].status.find("got NaN"), std::string::npos) << e.runs[0].status;
  ASSERT_EQ(e.constraints.size(), 1u);
  EXPECT_GT(e.constraints[0], 0.0);
  std::filesystem::remove_all(dir);
}

TEST(NumericalFaults, AMotionThroughTheWristSingularityEndsWithASingularityStatus) {
  // The wrist swings from q5 = +0.4 to -0.4 with every other joint fixed: the flange turns about
  // joint 5's axis z_4 (fixed in the base frame while q1..q4 are) by -0.8 rad, a geodesic, which
  // is what a trajectory.attitude entry commands; its position moves on a short arc, commanded
  // as the straight line between the ends (a few mm off the arc). Halfway q5 = 0 aligns the axes
  // of joints 4 and 6 (z_3 and z_5) and J loses rank, so with the threshold at 1e-2 (sigma_min is
  // more than twice that at the start) the run must end with `singularity at t=...` near halfway.
  const std::string arm_file = std::string(OFC_SOURCE_DIR) + "/configs/manipulator_output_feedback.json";
  json j = json::parse(std::ifstream(arm_file));
  const test::ComauProxy arm = test::comau_proxy();
  const test::DhKinematics& kin = arm.kinematics;
  Vector6d qa = arm.q_rest;
  qa(4) = 0.4;
  Vector6d qb = qa;
  qb(4) = -0.4;
  const double threshold = 1e-2;
  ASSERT_GT(Eigen::JacobiSVD<Matrix6d>(kin.J(qa)).singularValues()(5), 2 * threshold);
  ASSERT_LT(Eigen::JacobiSVD<Matrix6d>(kin.J(0.5 * (qa + qb))).singularValues()(5), 1e-9);  // q5 = 0: rank lost
  Eigen::Vector3d pa, pb;
  Eigen::Matrix3d Ra, Rb;
  kin.forward_kinematics(qa, pa, Ra);
  kin.forward_kinematics(qb, pb, Rb);
  const Eigen::AngleAxisd turn(Rb * Ra.transpose());
  const double duration = 2.0;
  j["initial"] = {{"q", std::vector<double>(qa.data(), qa.data() + 6)}};
  j["trajectory"] = {{"duration", duration},
                     {"position", {{"displacement", {pb.x() - pa.x(), pb.y() - pa.y(), pb.z() - pa.z()}}}},
                     {"attitude", {{{"axis", {turn.axis().x(), turn.axis().y(), turn.axis().z()}}, {"angle", turn.angle()}}}}};
  j["simulation"]["t_final"] = 3.0;
  j["simulation"]["min_singular_value"] = threshold;
  j.erase("sensor");
  const RunResult r = simulate(test::scenario_from(j, arm_file));
  EXPECT_EQ(r.outcome, Outcome::singularity);
  ASSERT_TRUE(r.status.starts_with("singularity at t=")) << r.status;
  const double t = std::stod(r.status.substr(std::string("singularity at t=").size()));
  EXPECT_GT(t, 0.25 * duration) << r.status;
  EXPECT_LT(t, 0.75 * duration) << r.status;
}

}  // namespace
}  // namespace ofc::simulation
