// `ofc export` (docs/reference/export.md): the generated C compiled with the system's C compilers
// at test time, replayed on `ofc simulate --trace` files, loaded into the closed loop, and compared
// with ofc's own controllers on random measurements.
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "export/controller_export.hpp"
#include "export/loaded_controller.hpp"
#include "io/scenario.hpp"
#include "support/run_ofc.hpp"
#include "support/source_tree.hpp"

namespace ofc::exporter {
namespace {

namespace fs = std::filesystem;

std::string config(const std::string& name) { return std::string(OFC_SOURCE_DIR) + "/configs/" + name; }
std::string replay_source() { return test::source_file("tests/export/replay.c"); }

// The flags the generated code promises to compile warning-free with (docs/reference/export.md).
const std::string kStrict = " -std=c99 -pedantic -Wall -Wextra -Werror -Wconversion -O2 ";

class ExportC : public test::CliTest {
 protected:
  /// `ofc export` of `scenario` into `dir` (relative to the test folder).
  void export_to(const std::string& scenario, const std::string& dir, const std::string& extra = "") {
    const auto r = test::run_ofc("export " + scenario + " --out " + path(dir) + " -q" + extra);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  void trace(const std::string& scenario, const std::string& name, const std::string& extra = "") {
    const auto r = test::run_ofc("simulate " + scenario + " -q --csv " + path(name + ".csv") + " --trace " +
                                 path(name + ".trace.csv") + " --metrics " + path(name + ".json") + extra);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  /// The replay harness built with `cc` and the strict flags against the code in `dir`.
  std::string build_replay(const std::string& cc, const std::string& dir) {
    const std::string exe = path(dir + "/replay");
    const std::string code = (std::filesystem::path(path(dir)) / "ofc_controller.c").string();
    const auto r = test::shell(cc + kStrict + "-I " + path(dir) + " " + replay_source() + " " + code + " -lm -o " + exe);
    EXPECT_EQ(r.status, 0) << cc << ":\n" << r.output;
    return exe;
  }
  std::string build_shared(const std::string& dir) {
    const std::string so = path(dir + "/libctl.so");
    const auto r =
        test::shell(std::string(OFC_C_COMPILER) + kStrict + "-fPIC -shared " + path(dir) + "/ofc_controller.c -lm -o " + so);
    EXPECT_EQ(r.status, 0) << r.output;
    return so;
  }
};

// Software in the loop, double: every command of the run, noise and quantisation included, from
// the measurements the run's controller received, within 1e-12 relative + 1e-12 absolute (the
// export's promise) for every system type: free bodies, the Comau proxy arm from its DH file and
// from its URDF and the UR5e (URDF) in operational space, the 7-joint Panda in joint space. The C
// repeats the C++ operations in Eigen's order (its SSE2 reductions, the x0 + (x1 + x2) of row 2 of
// a fixed 3 x 3 product and of a trace, its PartialPivLU and LDLT solves: docs/reference/export.md),
// so the arms replay bit for bit with gcc 12 and clang-14 (measured max |du| = 0) and the free
// bodies' filtered baselines within 5.3e-15 N m. The tolerance cannot be looser than that: the
// Comau proxy's observer (K_p 3e4, 22 s of stick-slip) amplifies a last-bit difference of its
// state to ~1e-11 N m within 3 s (measured while the C summed the trace and row 2 left to right:
// 1.4e-11 N m, failing 1e-12). 1e-12 still catches any wrong term: a gain's or a link inertia's
// contribution to u is >= 1e-6 here. Breaks tried: the trace of R_ee summed (m0 + m4) + m8 in
// arm_operational.c.in fails the three Comau cases (both controllers, DH and URDF); one link inertia of the generated C
// perturbed by 1e-6 relative (LINK_I[2][0] of the UR5e) fails the replay (ExportC.
// PerturbedLinkInertiaIsCaught below does it on every run).
struct ReplayCase {
  const char* config;
  const char* rows;   // the replay's row count: K + 1 samples
  const char* model;  // "" or a system.model to put in place of the config's (a URDF of the same arm)
};

class ExportReplay : public ExportC, public ::testing::WithParamInterface<ReplayCase> {};

TEST_P(ExportReplay, ReproducesEveryCommandOfTheTrace) {
  std::string sc = config(GetParam().config);
  if (*GetParam().model) {
    auto j = nlohmann::json::parse(test::read_text(sc));
    j["system"]["model"] = config(GetParam().model);
    sc = write_scenario(j, "scenario.json");
  }
  trace(sc, "run");
  export_to(sc, "gen");
  const std::string exe = build_replay(OFC_C_COMPILER, "gen");
  const std::string tol = " 1e-12 1e-12";
  const auto r = test::shell(exe + " " + path("run.trace.csv") + tol);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(std::string("rows ") + GetParam().rows + " "), std::string::npos) << r.output;
  const std::string clang = OFC_CLANG;
  if (clang.empty()) GTEST_SKIP() << "clang-14 not found: the gcc build was checked only";
  const auto c = test::shell(build_replay(clang, "gen") + " " + path("run.trace.csv") + tol);
  EXPECT_EQ(c.status, 0) << c.output;
}

INSTANTIATE_TEST_SUITE_P(CaseStudies, ExportReplay,
                         ::testing::Values(ReplayCase{"spacecraft_output_feedback.json", "601", ""},
                                           ReplayCase{"spacecraft_passivity_filter.json", "601", ""},
                                           ReplayCase{"formation_two_spacecraft.json", "601", ""},
                                           ReplayCase{"formation_two_spacecraft_passivity_filter.json", "601", ""},
                                           ReplayCase{"spacecraft_actuated.json", "601", ""},  // commands before the actuator
                                           ReplayCase{"manipulator_output_feedback.json", "22001", ""},
                                           ReplayCase{"manipulator_passivity_difference.json", "22001", ""},
                                           ReplayCase{"manipulator_output_feedback.json", "22001",
                                                      "robots/comau_smart3s_proxy.urdf"},
                                           ReplayCase{"ur5e_operational_output_feedback.json", "5001", ""},
                                           ReplayCase{"panda_joint_output_feedback.json", "6001", ""},
                                           ReplayCase{"panda_joint_passivity_difference.json", "6001", ""}),
                         [](const auto& info) {
                           const std::string s = info.param.config;
                           return s.substr(0, s.find('.')) + (*info.param.model ? "_urdf" : "");
                         });

// The replay can fail: one link inertia of the generated UR5e model perturbed by 1e-6 relative
// (far below any modelling error, far above the replay's round-off) must break the 1e-12 match.
TEST_F(ExportC, PerturbedLinkInertiaIsCaught) {
  const std::string sc = config("ur5e_operational_output_feedback.json");
  trace(sc, "run");
  export_to(sc, "gen");
  std::string c = test::read_text(path("gen/ofc_controller.c"));
  // I_xx of link 3 (the forearm): through the joint frames it enters M_q of joints 1-3. (Link 1's
  // I_xx would not do: link 1 turns about its own z axis on a fixed base, its I_xx enters no term.)
  const std::size_t at = c.find("static const real_t LINK_I[NJ][9] = {{");
  ASSERT_NE(at, std::string::npos);
  const std::size_t first = c.find("}, {", c.find("}, {", at) + 1) + 4;
  const std::size_t end = c.find(',', first);
  const double value = std::stod(c.substr(first, end - first));
  ASSERT_GT(value, 0.0);
  char perturbed[64];
  std::snprintf(perturbed, sizeof perturbed, "%.17g", value * (1.0 + 1e-6));
  c.replace(first, end - first, perturbed);
  test::write_text(path("gen/ofc_controller.c"), c);
  const auto r = test::shell(build_replay(OFC_C_COMPILER, "gen") + " " + path("run.trace.csv") + " 1e-12 1e-12");
  EXPECT_EQ(r.status, 1) << r.output;
}

TEST_F(ExportC, TraceDoesNotChangeTheRun) {
  const std::string sc = config("spacecraft_output_feedback.json");
  trace(sc, "with");
  const auto r = test::run_ofc("simulate " + sc + " -q --csv " + path("without.csv") + " --metrics " + path("without.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(test::read_text(path("with.csv")), test::read_text(path("without.csv")));
  EXPECT_EQ(test::read_text(path("with.json")), test::read_text(path("without.json")));
  // The trace's commands are the CSV's u columns (the same samples, log_every = 1).
  const std::string tr = test::read_text(path("with.trace.csv"));
  EXPECT_EQ(tr.substr(0, tr.find('\n')), "t,y_1,y_2,y_3,y_4,u_1,u_2,u_3");
}

// Closed loop with the exported controller loaded in place of ofc's: the same metrics to 1e-9
// relative (equal commands to ~1e-15 drive a stable loop; the integrator is deterministic, so
// only the commands' round-off can separate the two runs).
TEST_F(ExportC, ControllerLibGivesTheSameMetrics) {
  for (const char* name : {"spacecraft_output_feedback.json", "formation_two_spacecraft_passivity_filter.json"}) {
    const std::string sc = config(name);
    export_to(sc, "gen");
    const std::string so = build_shared("gen");
    trace(sc, "own");
    trace(sc, "lib", " --controller-lib " + so);
    const auto a = read_json("own.json"), b = read_json("lib.json");
    EXPECT_EQ(b["status"], "ok");
    int compared = 0;
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!it->is_number_float()) continue;
      const double x = it->get<double>(), y = b[it.key()].get<double>();
      EXPECT_LE(std::abs(x - y), 1e-9 * std::abs(x)) << name << " " << it.key();
      ++compared;
    }
    EXPECT_GE(compared, 4) << name;
  }
}

// The float build: the same trace, commands within a bound derived from float's epsilon and the
// loop's gains (docs/reference/export.md, "Float"): |du| <= 64 eps_f (K_p + K_v L_v / m_min), here
// 64 * 1.19e-7 * (1600 + 35 * 120 / 0.882) = 0.048 N m absolute, with 1e-3 relative for the
// products of u's size. A float observer that lost a term (or a float literal read as double
// and truncated) is off by far more.
TEST_F(ExportC, FloatBuildStaysWithinItsBound) {
  const std::string sc = config("spacecraft_output_feedback.json");
  trace(sc, "run");
  export_to(sc, "f", " --precision float");
  const std::string gen = test::read_text(path("f/ofc_controller.h"));
  EXPECT_NE(gen.find("typedef float ofc_real;"), std::string::npos);
  const std::string exe = build_replay(OFC_C_COMPILER, "f");
  const auto r = test::shell(exe + " " + path("run.trace.csv") + " 1e-3 0.048");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("sizeof_real 4"), std::string::npos) << r.output;
  // And it is not the double code: float round-off is visible.
  const auto exact = test::shell(exe + " " + path("run.trace.csv") + " 1e-12 1e-12");
  EXPECT_EQ(exact.status, 1) << exact.output;
}

/// A random unit quaternion within `angle` of q, either sign.
Quaternion near(const Quaternion& q, double angle, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vector3d axis(u(rng), u(rng), u(rng));
  const Quaternion r = q * Quaternion::from_angle_axis(angle * std::abs(u(rng)), axis);
  return u(rng) < 0.0 ? -r : r;
}

// The exported code against ofc's own controller on random measurements at random instants (not
// only along the trace): each sample a random attitude within 0.6 rad of the desired one, of
// either quaternion sign, at a random time in [0, 2.5] s (before, during and after the motion).
// Same tolerance as the replay.
TEST_F(ExportC, SpacecraftMatchesTheBuiltInControllerOnRandomStates) {
  for (const char* name : {"spacecraft_output_feedback.json", "spacecraft_passivity_filter.json"}) {
    const std::string sc_path = config(name);
    export_to(sc_path, "gen");
    LoadedController lib(build_shared("gen"), "ofc_", 4, 3);
    const scenario::Scenario sc = io::load_scenario(sc_path);
    const scenario::Problem problem = scenario::build_problem(sc);
    const scenario::Instance instance = scenario::build_instance(sc, problem);
    scenario::Setup st = scenario::make_setup(problem, instance);
    controllers::Controller& own = *st.controller;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> when(0.0, 2.5);
    trajectory::DesiredState d;
    auto measurement = [&](double t) {
      problem.motion->evaluate(t, d);
      const Quaternion q = near(d.X_d.Q[0], 0.6, rng);
      return std::vector<double>{q.eta, q.eps(0), q.eps(1), q.eps(2)};
    };
    std::vector<double> xc(64), xc_next(64), y = measurement(0.0);
    own.init(0.0, y.data(), xc.data());
    lib.init(0.0, y.data(), nullptr);
    const Vec v_true = Vec::Zero(3);
    double largest = 0.0;
    for (int k = 0; k < 400; ++k) {
      const double t = when(rng);
      y = measurement(t);
      Vec u_own, u_lib;
      own.sample(t, instance.options.T, y.data(), v_true, xc.data(), u_own, xc_next.data());
      xc = xc_next;
      lib.sample(t, instance.options.T, y.data(), v_true, nullptr, u_lib, nullptr);
      ASSERT_EQ(u_lib.size(), 3);
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE(std::abs(u_lib(j) - u_own(j)), 1e-12 * std::abs(u_own(j)) + 1e-12) << name << " sample " << k << " u_" << j + 1;
        largest = std::max(largest, std::abs(u_own(j)));
      }
    }
    EXPECT_GT(largest, 10.0) << name;  // random states far from the motion: large commands, a real test
  }
}

// ofc_step_ref with the desired motion computed by ofc (trajectory::DesiredMotion) in the layout
// of docs/reference/export.md gives ofc's own commands: the layout is the documented one, and the
// baked-in motion of ofc_step is not needed for equality. The formation (n = 6, l = 2) exercises
// every block of the layout. Same tolerance as the replay.
TEST_F(ExportC, StepRefWithOfcsReferenceGivesTheBuiltInCommands) {
  const std::string sc_path = config("formation_two_spacecraft.json");
  export_to(sc_path, "gen");
  const std::string so = build_shared("gen");
  void* h = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(h, nullptr) << dlerror();
  auto init = reinterpret_cast<void (*)(void*, const double*)>(dlsym(h, "ofc_init"));
  auto step_ref = reinterpret_cast<int (*)(void*, const double*, const double*, double*)>(dlsym(h, "ofc_step_ref"));
  ASSERT_TRUE(init && step_ref);
  const scenario::Scenario sc = io::load_scenario(sc_path);
  const scenario::Problem problem = scenario::build_problem(sc);
  const scenario::Instance instance = scenario::build_instance(sc, problem);
  scenario::Setup st = scenario::make_setup(problem, instance);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  trajectory::DesiredState d;
  std::vector<double> state(4096), xc(64), xc_next(64), ref(3 * 6 + 10 * 2), y(14), u(12);
  auto measure = [&](double t) {
    problem.motion->evaluate(t, d);
    for (int j = 0; j < 6; ++j) y[j] = d.X_d.x(j) + noise(rng);
    for (int i = 0; i < 2; ++i) {
      const Quaternion q = d.X_d.Q[i] * Quaternion::from_angle_axis(0.05, Vector3d(noise(rng), noise(rng), 1.0));
      y[6 + 4 * i] = q.eta;
      for (int k = 0; k < 3; ++k) y[7 + 4 * i + k] = q.eps(k);
    }
    for (int j = 0; j < 6; ++j) {
      ref[j] = d.X_d.x(j);
      ref[6 + j] = d.x_dot(j);
      ref[12 + j] = d.x_ddot(j);
    }
    for (int i = 0; i < 2; ++i) {
      double* r = ref.data() + 18 + 10 * i;
      r[0] = d.X_d.Q[i].eta;
      for (int k = 0; k < 3; ++k) {
        r[1 + k] = d.X_d.Q[i].eps(k);
        r[4 + k] = d.omega_0[i](k);
        r[7 + k] = d.omega_dot_0[i](k);
      }
    }
  };
  measure(0.0);
  st.controller->init(0.0, y.data(), xc.data());
  init(state.data(), y.data());
  const double T = instance.options.T;
  for (int k = 0; k <= 600; ++k) {
    const double t = k * T;
    measure(t);
    Vec u_own;
    st.controller->sample(t, T, y.data(), Vec::Zero(12), xc.data(), u_own, xc_next.data());
    xc = xc_next;
    ASSERT_EQ(step_ref(state.data(), ref.data(), y.data(), u.data()), 0);
    for (int j = 0; j < 12; ++j)
      ASSERT_LE(std::abs(u[j] - u_own(j)), 1e-12 * std::abs(u_own(j)) + 1e-12) << "t " << t << " u_" << j + 1;
  }
  // A non-finite measurement: non-zero, command zeroed (docs/reference/export.md).
  y[7] = std::nan("");
  EXPECT_EQ(step_ref(state.data(), ref.data(), y.data(), u.data()), 1);
  for (double v : u) EXPECT_EQ(v, 0.0);
  dlclose(h);
}

TEST_F(ExportC, TwoExportsAreByteIdentical) {
  const std::string sc = config("formation_two_spacecraft.json");
  export_to(sc, "a");
  export_to(sc, "b");
  for (const char* f : {"ofc_controller.h", "ofc_controller.c"}) {
    const std::string a = test::read_text(path(std::string("a/") + f));
    EXPECT_GT(a.size(), 1000u) << f;
    EXPECT_EQ(a, test::read_text(path(std::string("b/") + f))) << f;
  }
}

TEST_F(ExportC, PrefixRenamesEveryPublicName) {
  export_to(config("spacecraft_output_feedback.json"), "p", " --prefix att_");
  const std::string h = test::read_text(path("p/att_controller.h"));
  for (const char* name :
       {"#define ATT_NY 4", "#define ATT_NU 3", "att_state;", "int att_step(", "int att_step_ref(", "void att_init("})
    EXPECT_NE(h.find(name), std::string::npos) << name;
  EXPECT_EQ(h.find("ofc_"), std::string::npos);
  const auto r =
      test::shell(std::string(OFC_C_COMPILER) + kStrict + "-c " + path("p/att_controller.c") + " -o " + path("p/att.o"));
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST_F(ExportC, BadInputExitsTwo) {
  // A scenario without a controller block.
  auto j = nlohmann::json::parse(test::read_text(config("spacecraft_output_feedback.json")));
  j.erase("controller");
  const auto no_controller = test::run_ofc("export " + write_scenario(j) + " --out " + path("x"));
  EXPECT_EQ(no_controller.status, 2) << no_controller.output;
  EXPECT_NE(no_controller.output.find("controller"), std::string::npos) << no_controller.output;
  // An output folder that cannot be created: its parent is a file.
  test::write_text(path("file"), "x");
  const auto unwritable = test::run_ofc("export " + config("spacecraft_output_feedback.json") + " --out " + path("file/gen"));
  EXPECT_EQ(unwritable.status, 2) << unwritable.output;
  EXPECT_NE(unwritable.output.find(path("file")), std::string::npos) << unwritable.output;
  EXPECT_FALSE(fs::exists(path("file/gen")));
  // Continuous time has no sampled controller to export.
  auto c = nlohmann::json::parse(test::read_text(config("spacecraft_output_feedback.json")));
  c["sampling"]["period"] = 0.0;
  c.erase("sensor");
  const auto continuous = test::run_ofc("export " + write_scenario(c, "c.json") + " --out " + path("c"));
  EXPECT_EQ(continuous.status, 2) << continuous.output;
  EXPECT_NE(continuous.output.find("sampling.period"), std::string::npos) << continuous.output;
  // The baseline with the plant's true velocity: nothing a target could run.
  auto tv = nlohmann::json::parse(test::read_text(config("spacecraft_passivity_filter.json")));
  tv["controller"]["velocity"] = "true";
  tv["controller"].erase("filter_tau");
  const auto true_velocity = test::run_ofc("export " + write_scenario(tv, "tv.json") + " --out " + path("tv"));
  EXPECT_EQ(true_velocity.status, 2) << true_velocity.output;
  EXPECT_NE(true_velocity.output.find("controller.velocity"), std::string::npos) << true_velocity.output;
  // A library of another system.
  export_to(config("formation_two_spacecraft.json"), "two");
  const std::string so = build_shared("two");
  const auto wrong = test::run_ofc("simulate " + config("spacecraft_output_feedback.json") + " -q --csv " + path("w.csv") +
                                   " --controller-lib " + so);
  EXPECT_EQ(wrong.status, 2) << wrong.output;
  EXPECT_NE(wrong.output.find("14 measurements"), std::string::npos) << wrong.output;
}

}  // namespace
}  // namespace ofc::exporter
