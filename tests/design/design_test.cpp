// ofc design: the reader's refusals, the window metrics against the logged rows, the pre-search
// infeasibility against the rigid body's closed-form feedforward, and a small design end to end
// against an independent re-simulation of the file it writes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "design/evaluation.hpp"
#include "design/feasibility.hpp"
#include "io/design_file.hpp"
#include "scenario/assembly.hpp"
#include "support/csv_rows.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"
#include "support/source_tree.hpp"
#include "trajectory/desired_motion.hpp"

namespace ofc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A folder of its own per test, with the spacecraft scenario beside the design file.
struct DesignFolder {
  fs::path dir;
  explicit DesignFolder(const std::string& name, double t_final = 3.0) {
    dir = fs::temp_directory_path() / ("ofc_design_test_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "base.json") << test::spacecraft_scenario(t_final).dump(2);
  }
  ~DesignFolder() { fs::remove_all(dir); }
  std::string write(const json& design) const {
    const fs::path p = dir / "design.json";
    std::ofstream(p) << design.dump(2);
    return p.string();
  }
};

json minimal_design() {
  return json::parse(R"({ "name": "d", "base": "base.json",
    "parameters": { "controller.Kp": [400, 6400] },
    "requirements": [ { "kind": "tracking", "metric": "rms_att", "max": 1e-3 } ],
    "seeds": { "search": [1], "verify": [2] }, "budget": { "evaluations": 4 } })");
}

/// The InputError's key path and message of loading `design`.
std::string refusal(const DesignFolder& f, const json& design) {
  try {
    const io::DesignFile file = io::load_design(f.write(design));
    const design::Evaluator ev(file.spec);
  } catch (const InputError& e) {
    return e.key_path() + " | " + e.what();
  }
  return "accepted";
}

TEST(DesignFile, RefusesWhatCannotBeVerifiedNamingTheKey) {
  const DesignFolder f("refusals");
  json d = minimal_design();
  d["requirements"][0]["kind"] = "trackin";
  EXPECT_NE(refusal(f, d).find("requirements[0].kind |"), std::string::npos) << refusal(f, d);
  d = minimal_design();
  d["requirements"][0]["metric"] = "rms_speed";
  EXPECT_NE(refusal(f, d).find("requirements[0].metric |"), std::string::npos) << refusal(f, d);
  d = minimal_design();
  d["requirements"].push_back({{"kind", "torque_limit"}, {"limit", 0.0}});
  EXPECT_NE(refusal(f, d).find("requirements[1].limit |"), std::string::npos) << refusal(f, d);
  d = minimal_design();
  d["requirements"].push_back({{"kind", "torque_limit"}, {"limit", json::array({1.0, -1.0, 1.0})}});
  EXPECT_NE(refusal(f, d).find("requirements[1].limit[1] |"), std::string::npos) << refusal(f, d);
  d = minimal_design();
  d["parameters"] = {{"controller.Kq", json::array({1, 2})}};
  EXPECT_NE(refusal(f, d).find("parameters.controller.Kq |"), std::string::npos) << refusal(f, d);
  d = minimal_design();
  d["parameters"] = {{"controller.Kp", json::array({2000, 6400})}};  // the base's 1600 is outside
  EXPECT_NE(refusal(f, d).find("parameters.controller.Kp"), std::string::npos) << refusal(f, d);
  d = minimal_design();
  d["requirements"][0]["after"] = 1.0;
  d["requirements"][0]["metric"] = "chatter";
  EXPECT_NE(refusal(f, d).find("requirements[0].after |"), std::string::npos) << refusal(f, d);
  d = minimal_design();
  d["requirements"].push_back({{"kind", "model_error"}, {"inertia_scale", json::array({1.2, 1.4})}});
  EXPECT_NE(refusal(f, d).find("requirements[1].inertia_scale |"), std::string::npos) << refusal(f, d);
  d = minimal_design();
  d["requirements"][0]["metric"] = "rms_pos";  // the spacecraft has no position coordinates
  EXPECT_NE(refusal(f, d).find("requirements[0].metric |"), std::string::npos) << refusal(f, d);
  d = minimal_design();
  d["budget"]["evaluations"] = 0;
  EXPECT_NE(refusal(f, d).find("budget.evaluations |"), std::string::npos) << refusal(f, d);
  EXPECT_EQ(refusal(f, minimal_design()), "accepted");
}

// The window metrics of a tracking requirement with `after`, against the same run's logged rows
// reduced by hand (an independent route: the rows of scenario::run, not the design's sink).
// Broken on purpose (the window started at 0 instead of `after`): it failed, 5.0 mrad (the
// initial transient) against 0.45 mrad after 2 s.
TEST(DesignEvaluation, WindowMetricsAreTheLoggedRowsAfterTheTime) {
  const DesignFolder f("window");
  json d = minimal_design();
  d["requirements"] = json::parse(R"([ { "kind": "tracking", "metric": "max_att", "after": 2.0, "max": 1 },
                                       { "kind": "tracking", "metric": "rms_att", "after": 2.5, "max": 1 } ])");
  const io::DesignFile file = io::load_design(f.write(d));
  const design::Evaluator ev(file.spec);
  const design::CandidateResult c = ev.evaluate({1600.0}, {1}, design::EvaluationOptions{});
  ASSERT_EQ(c.failed, 0) << c.runs[0].status;

  scenario::Scenario sc = ev.corner_with(0, {1600.0});
  const scenario::Problem problem = scenario::build_problem(sc);
  scenario::Instance in = scenario::build_instance(sc, problem);
  in.seed = 1;
  const simulation::RunResult run = scenario::run(problem, in);
  const std::size_t nc = run.columns.size();
  double max2 = 0.0, sum = 0.0;
  long rows = 0;
  for (std::size_t i = 0; i < run.row_count(); ++i) {
    const double* r = run.data.data() + i * nc;
    const double a = std::sqrt(r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);  // ed_1..ed_3: eps~_d of the one body
    if (r[0] >= 2.0 - 1e-12) max2 = std::max(max2, a);
    if (r[0] >= 2.5 - 1e-12) sum += a * a, ++rows;
  }
  ASSERT_GT(rows, 0);
  // Same rows, same arithmetic order up to the sum: equal to rounding.
  EXPECT_NEAR(*c.values[0].value, max2, 1e-15);
  EXPECT_NEAR(*c.values[1].value, std::sqrt(sum / rows), 1e-12 * std::sqrt(sum / rows));
  EXPECT_LT(*c.values[0].value, run.metrics.max_att);  // the window leaves out the transient
}

/// The rigid body's command on its desired motion, in closed form: rotating about the fixed
/// base axis a, w_b = b theta sdot with b = R_start^T a constant, so
/// u_d = J b theta sddot + theta^2 sdot^2 (b x J b) (Euler's equations).
Vector3d rigid_body_feedforward(double t, const Matrix3d& J, const Vector3d& b, double theta, double duration) {
  const trajectory::TimeLaw s = trajectory::quintic(t, duration);
  return J * b * theta * s.s_ddot + theta * theta * s.s_dot * s.s_dot * b.cross(J * b);
}

// Broken on purpose (the ideal run kept the controller model's 40% inertia error): the peaks
// differ by 40% and the test fails.
TEST(DesignFeasibility, TorqueLimitBelowTheMotionsOwnNeedIsInfeasible) {
  const DesignFolder f("feasibility");
  const Matrix3d J = Vector3d(1.0, 0.63, 0.85).asDiagonal();
  const Vector3d b = Vector3d(1, 1, 1).normalized();  // R_start = I
  const double theta = 0.5235987755982988, duration = 2.0;
  Vector3d peak = Vector3d::Zero();
  for (int k = 0; k <= 3000; ++k) peak = peak.cwiseMax(rigid_body_feedforward(k * 1e-3, J, b, theta, duration).cwiseAbs());

  json d = minimal_design();
  const double L = 0.5 * peak.maxCoeff();
  d["requirements"].push_back({{"kind", "torque_limit"}, {"limit", L}, {"saturated_max", 0.0}});
  const io::DesignFile file = io::load_design(f.write(d));
  const design::FeasibilityReport rep = design::check_feasibility(file.spec);
  ASSERT_EQ(rep.infeasible.size(), 1u);
  EXPECT_EQ(rep.infeasible[0].requirement, 1u);
  ASSERT_EQ(rep.motion_peak.size(), 3u);
  // The loop on its motion logs u_d to the integrator's error (rtol 1e-8), on the same 1 ms grid.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(rep.motion_peak[static_cast<std::size_t>(i)], peak(i), 1e-6 * peak.maxCoeff()) << i;

  // A limit above the peak: feasible (the check is not a blanket refusal).
  d["requirements"][1]["limit"] = 1.01 * peak.maxCoeff();
  const io::DesignFile ok = io::load_design(f.write(d));
  EXPECT_TRUE(design::check_feasibility(ok.spec).infeasible.empty());

  // The CLI: exit 1, the requirement named INFEASIBLE in requirements.csv, no search.
  d["requirements"][1]["limit"] = L;
  f.write(d);
  const test::Process p = test::run_ofc_in(f.dir.string(), "design design.json --out out -q");
  EXPECT_EQ(p.status, 1) << p.output;
  std::ifstream csv(f.dir / "out" / "requirements.csv");
  std::stringstream text;
  text << csv.rdbuf();
  EXPECT_NE(text.str().find("INFEASIBLE"), std::string::npos) << text.str();
  EXPECT_FALSE(fs::exists(f.dir / "out" / "search.csv"));
}

// A small design end to end: a bound the base gains miss, met by the search; the written
// design.json re-simulated by `ofc simulate` on a verify seed meets it (the CLI's own run, read
// back from its CSV), and the requirement table says PASS.
TEST(DesignCli, DesignsVerifiesAndWritesAScenarioThatMeetsTheBound) {
  const DesignFolder f("end_to_end");
  json d = minimal_design();
  d["parameters"] = {{"controller.Kv", json::array({8.75, 280})}};
  d["requirements"] = json::parse(R"([ { "kind": "tracking", "metric": "max_att", "after": 2.0, "max": 6e-4 } ])");
  d["budget"]["evaluations"] = 12;
  f.write(d);
  const test::Process p = test::run_ofc_in(f.dir.string(), "design design.json --out out -q -j 2");
  ASSERT_EQ(p.status, 0) << p.output;
  const test::Process s = test::run_ofc_in(f.dir.string(), "simulate out/design.json --csv sim.csv -q");
  ASSERT_EQ(s.status, 0) << s.output;
  std::ifstream sim(f.dir / "sim.csv");
  std::stringstream sim_text;
  sim_text << sim.rdbuf();
  double worst = 0.0;
  long counted = 0;
  for (const test::CsvRow& r : test::read_csv_rows(sim_text.str())) {
    const double t = std::stod(r.at("t"));
    const double a = std::hypot(std::stod(r.at("ed_1")), std::stod(r.at("ed_2")), std::stod(r.at("ed_3")));
    if (t >= 2.0 - 1e-12) worst = std::max(worst, a), ++counted;
  }
  ASSERT_GT(counted, 100);
  EXPECT_LE(worst, 6e-4);
  std::ifstream csv(f.dir / "out" / "requirements.csv");
  std::stringstream text;
  text << csv.rdbuf();
  EXPECT_NE(text.str().find("PASS"), std::string::npos) << text.str();

  // Same input, same output for any number of threads: one thread writes the same bytes.
  const test::Process one = test::run_ofc_in(f.dir.string(), "design design.json --out out1 -q -j 1");
  ASSERT_EQ(one.status, 0) << one.output;
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  for (const char* name :
       {"design.json", "requirements.csv", "requirements.md", "search.csv", "verify.csv", "report.md", "loop.json",
        "certificate.json", "export/ofc_controller.c", "export/ofc_controller.h", "export/trace.csv"})
    EXPECT_EQ(bytes(f.dir / "out" / name), bytes(f.dir / "out1" / name)) << name;

  // The verification's files are those of the commands they name, run here on design.json: `ofc
  // loop --json`, `ofc certify --json`, `ofc export`, and `ofc simulate --trace` on the first
  // verify seed (2), byte for byte. Broken on purpose (the trace run on the search seed, 1):
  // trace.csv differed.
  json designed = json::parse(bytes(f.dir / "out" / "design.json"));
  designed["sensor"]["seed"] = 2;
  std::ofstream(f.dir / "seeded.json") << designed.dump(2);
  ASSERT_EQ(test::run_ofc_in(f.dir.string(), "simulate seeded.json -q --csv s.csv --trace trace.csv").status, 0);
  EXPECT_EQ(bytes(f.dir / "trace.csv"), bytes(f.dir / "out" / "export" / "trace.csv"));
  ASSERT_EQ(test::run_ofc_in(f.dir.string(), "export out/design.json --out exported -q").status, 0);
  EXPECT_EQ(bytes(f.dir / "exported" / "ofc_controller.c"), bytes(f.dir / "out" / "export" / "ofc_controller.c"));
  ASSERT_EQ(test::run_ofc_in(f.dir.string(), "loop out/design.json --json loop.json").status, 0);
  EXPECT_EQ(bytes(f.dir / "loop.json"), bytes(f.dir / "out" / "loop.json"));
  ASSERT_EQ(test::run_ofc_in(f.dir.string(), "certify out/design.json --json certificate.json").status, 0);
  EXPECT_EQ(bytes(f.dir / "certificate.json"), bytes(f.dir / "out" / "certificate.json"));

  // The SIL replay, by the export tests' harness from the source tree and the test's C compiler:
  // the exported C reproduces every command of the trace within 1e-12 (as the report says).
  const std::string exe = (f.dir / "replay").string();
  const std::string harness = test::source_file("tests/export/replay.c");  // the source tree, from CMake
  const test::Process cc =
      test::shell(std::string(OFC_C_COMPILER) + " -std=c99 -O2 -I '" + (f.dir / "out" / "export").string() + "' '" + harness +
                  "' '" + (f.dir / "out" / "export" / "ofc_controller.c").string() + "' -lm -o '" + exe + "'");
  ASSERT_EQ(cc.status, 0) << cc.output;
  const test::Process rep = test::shell("'" + exe + "' '" + (f.dir / "out/export/trace.csv").string() + "' 1e-12 1e-12");
  EXPECT_EQ(rep.status, 0) << rep.output;
  EXPECT_NE(bytes(f.dir / "out" / "report.md").find("**PASS**, rows 601"), std::string::npos)
      << bytes(f.dir / "out" / "report.md");
}

// A design whose verification writes no margins, certificate or controller (a continuous-time
// base: `loop`, `certify` and `export` take sampled data only) into a folder that holds an earlier
// design's: those files are removed, not left beside a report that says "none" for them. Seen
// failing with the removal taken out of io::write_verification_files: all six stayed.
TEST(DesignCli, AVerificationWithoutMarginsLeavesNoEarlierDesignsFiles) {
  const DesignFolder f("stale");
  json base = test::spacecraft_scenario(0.5);
  base["sampling"]["period"] = 0.0;
  base.erase("sensor");
  std::ofstream(f.dir / "base.json") << base.dump(2);
  json d = minimal_design();
  d["budget"]["evaluations"] = 1;
  f.write(d);
  fs::create_directories(f.dir / "out" / "export");
  const char* earlier[] = {"loop.json",        "certificate.json", "export/ofc_controller.c", "export/ofc_controller.h",
                           "export/trace.csv", "export/replay.c"};
  for (const char* name : earlier) std::ofstream(f.dir / "out" / name) << "an earlier design's\n";
  const test::Process p = test::run_ofc_in(f.dir.string(), "design design.json --out out -j 2");
  EXPECT_TRUE(p.status == 0 || p.status == 1) << p.output;  // a verdict either way, not an error
  EXPECT_TRUE(fs::exists(f.dir / "out" / "report.md"));
  for (const char* name : earlier) EXPECT_FALSE(fs::exists(f.dir / "out" / name)) << name << "\n" << p.output;
  EXPECT_EQ(p.output.find("loop.json"), std::string::npos) << p.output;  // not named among the files written
}

// The joint-space Panda (its robot file named relative to the base scenario): a design's
// design.json in another folder still finds the robot (the path is re-anchored), and the
// requirement kinds run on an arm (7 torque limits, the linearised delay margin). Broken on
// purpose (design.json written with the base's paths unchanged): `ofc simulate out/design.json`
// exits 2, "robots/panda.urdf: cannot open".
TEST(DesignCli, AnArmsDesignKeepsItsRobotFile) {
  const DesignFolder f("panda");
  fs::create_directories(f.dir / "robots");
  fs::copy_file(fs::path(OFC_SOURCE_DIR) / "configs/robots/panda.urdf", f.dir / "robots/panda.urdf");
  std::ifstream in(fs::path(OFC_SOURCE_DIR) / "configs/panda_joint_output_feedback.json");
  json base = json::parse(in);
  base["trajectory"]["duration"] = 0.2;
  base["simulation"]["t_final"] = 0.3;
  std::ofstream(f.dir / "base.json") << base.dump(2);
  json d = minimal_design();
  d["parameters"] = {{"controller.Lambda_d", json::array({2, 50})}};
  d["requirements"] = json::parse(R"([ { "kind": "tracking", "metric": "max_pos", "max": 5.0 },
                                       { "kind": "torque_limit", "limit": [87, 87, 87, 87, 12, 12, 12] },
                                       { "kind": "delay_margin", "min": 1e-4 } ])");
  d["budget"]["evaluations"] = 1;
  f.write(d);
  const test::Process p = test::run_ofc_in(f.dir.string(), "design design.json --out out/deeper -q -j 2");
  ASSERT_EQ(p.status, 0) << p.output;
  const test::Process s = test::run_ofc_in(f.dir.string(), "simulate out/deeper/design.json --csv sim.csv -q");
  EXPECT_EQ(s.status, 0) << s.output;
  std::ifstream designed(f.dir / "out/deeper/design.json");
  const json doc = json::parse(designed);
  EXPECT_EQ(doc["actuator"]["limit"].size(), 7u);
  // On its motion (q(0) = the quintic's start) the Panda's own command is known: checked, feasible.
  EXPECT_NE(p.output.find("the desired motion itself needs |tau| up to"), std::string::npos) << p.output;
}

}  // namespace
}  // namespace ofc
