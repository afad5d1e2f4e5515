// `ofc certify` and `simulate --measurement-error` as a user runs them: exit statuses, bad
// input named, the JSON layout of docs/reference/certify.md, and the adversarial trace.
// Deliberate breaks seen failing (each compiled into a copy of ofc, 2026-12-24): the box's
// quantiser part q/4 instead of q/2, and the noise probability erf(K/2) (WritesTheJson...), the
// exit status 2 for "no certificate" (UnstableSampledLoop...), the trace reader's header error
// without "(header)" (MeasurementErrorTrace...), K = 0 let through (NoiseSigmasMustBePositive), the
// continuous-time error naming `sampling` (BadInput...: the sensor is removed so that certify's own
// check is reached), the actuator's "NOT the limit" left out (CheckListsWhatIsCertified...).
#include <gtest/gtest.h>

#include <map>

#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::test {
namespace {

class CertifyCli : public CliTest {};

TEST_F(CertifyCli, WritesTheJsonAndAnAdversarialTraceThatSimulateReads) {
  const std::string s = write_scenario(spacecraft_scenario());
  const Process p = run_ofc("certify " + s + " --linear-only --json " + path("c.json") + " --adversarial " + path("w.csv"));
  ASSERT_EQ(p.status, 0) << p.output;
  const nlohmann::json j = read_json("c.json");
  EXPECT_FALSE(j["ultimate_bound"]["l1"].contains("pos"));  // n = 0
  ASSERT_EQ(j["ultimate_bound"]["l1"]["att"].size(), 1u);
  EXPECT_EQ(j["ultimate_bound"]["l1"]["att"][0].size(), 3u);
  EXPECT_EQ(j["ultimate_bound"]["l1"]["est"].size(), 3u);
  EXPECT_EQ(j["wbar"].size(), 4u);
  EXPECT_LT(j["spectral_radius"].get<double>(), 1.0);
  // erf(4 / sqrt 2) = 0.99993666 (tables).
  EXPECT_NEAR(j["noise_probability"].get<double>(), 0.999936657516, 1e-9);
  // The spacecraft's quantiser: 12 bits over [-1, 1], q = 2^-11; noise_power 1e-12 at T = 5 ms:
  // sigma = sqrt(1e-12 / 0.005); wbar = q/2 + 4 sigma.
  EXPECT_NEAR(j["wbar"][0].get<double>(), std::ldexp(1.0, -12) + 4 * std::sqrt(1e-12 / 0.005), 1e-15);
  nlohmann::json exact = spacecraft_scenario(3.0);
  exact.erase("sensor");
  const std::string e = write_scenario(exact, "exact.json");
  const Process q = run_ofc("simulate " + e + " -q --csv " + path("r.csv") + " --measurement-error " + path("w.csv"));
  EXPECT_EQ(q.status, 0) << q.output;
}

TEST_F(CertifyCli, BadInputExitsTwoNamingTheKey) {
  // Continuous time without a sensor (a sensor needs sampled data, which the reader checks first):
  // certify's own refusal, naming the period before it would name the missing sensor.
  nlohmann::json ct = spacecraft_scenario();
  ct["sampling"]["period"] = 0.0;
  ct.erase("sensor");
  Process p = run_ofc("certify " + write_scenario(ct, "ct.json"));
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_NE(p.output.find("sampling.period"), std::string::npos) << p.output;
  nlohmann::json ns = spacecraft_scenario();
  ns.erase("sensor");
  p = run_ofc("certify " + write_scenario(ns, "ns.json"));
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_NE(p.output.find("sensor"), std::string::npos) << p.output;
}

TEST_F(CertifyCli, NoiseSigmasMustBePositive) {
  const Process p = run_ofc("certify " + write_scenario(spacecraft_scenario()) + " --noise-sigmas 0");
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_NE(p.output.find("--noise-sigmas"), std::string::npos) << p.output;
}

TEST_F(CertifyCli, UnstableSampledLoopExitsOneWithNoCertificate) {
  // T = 50 ms with Kp = 1600 on the unit inertia: K_p T^2 / J = 4, beyond the sampled stability
  // limit of a PD loop on a double integrator (deadbeat is K_p T^2 = 1; the ZOH PD loop loses
  // stability below K_p T^2 = 4 whatever K_v); the certificate's radius is 5.66 here.
  nlohmann::json j = spacecraft_scenario();
  j["sampling"]["period"] = 0.05;
  j["simulation"]["t_final"] = 3.0;
  const Process p = run_ofc("certify " + write_scenario(j) + " --linear-only");
  EXPECT_EQ(p.status, 1) << p.output;
  EXPECT_NE(p.output.find("no certificate"), std::string::npos) << p.output;
}

TEST_F(CertifyCli, CheckListsWhatIsCertifiedOfEachDeparture) {
  // An actuator with a limit and a delay on the sampled, quantised spacecraft: `check` names each
  // departure with what `certify` covers; the limit (saturation) is not covered, the delay is, and
  // the noise's probability is erf(4 / sqrt 2) = 0.9999367 (tables).
  nlohmann::json j = spacecraft_scenario();
  j["actuator"] = {{"limit", 5.0}, {"delay", 0.002}};
  const Process p = run_ofc("check " + write_scenario(j) + " --json " + path("k.json"));
  ASSERT_EQ(p.status, 0) << p.output;
  const nlohmann::json k = read_json("k.json");
  ASSERT_GE(k["departures"].size(), 3u);  // sampled data, the sensor, the actuator (and the spacecraft's model error)
  std::map<std::string, std::string> by_what;
  for (const auto& d : k["departures"]) by_what[d["what"].get<std::string>().substr(0, 6)] = d["certify"].get<std::string>();
  ASSERT_TRUE(by_what.count("sensor") && by_what.count("an act") && by_what.count("sample")) << k["departures"].dump();
  EXPECT_NE(by_what["sensor"].find("0.9999367"), std::string::npos) << by_what["sensor"];
  EXPECT_NE(by_what["sensor"].find("quantiser's error always"), std::string::npos);
  EXPECT_NE(by_what["an act"].find("the delay"), std::string::npos);
  EXPECT_NE(by_what["an act"].find("NOT the limit"), std::string::npos);
  EXPECT_NE(p.output.find("What is certified of each"), std::string::npos) << p.output;
  // Without a limit nothing saturates: the actuator's line does not deny it.
  j["actuator"] = {{"delay", 0.002}};
  ASSERT_EQ(run_ofc("check " + write_scenario(j, "d.json") + " --json " + path("d.json.out")).status, 0);
  for (const auto& d : read_json("d.json.out")["departures"])
    EXPECT_EQ(d["certify"].get<std::string>().find("NOT"), std::string::npos);
}

TEST_F(CertifyCli, MeasurementErrorTraceWithWrongColumnsExitsTwo) {
  const std::string s = write_scenario(spacecraft_scenario());
  write_text(path("w.csv"), "t,w_1,w_2\n0,0,0\n");
  Process p = run_ofc("simulate " + s + " -q --csv " + path("r.csv") + " --measurement-error " + path("w.csv"));
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_NE(p.output.find("row 1 (header)"), std::string::npos) << p.output;
  write_text(path("w.csv"), "t,w_1,w_2,w_3,w_4\n0.0025,0,0,0,0\n");
  p = run_ofc("simulate " + s + " -q --csv " + path("r.csv") + " --measurement-error " + path("w.csv"));
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_NE(p.output.find("row 2, column t"), std::string::npos) << p.output;
  write_text(path("w.csv"), "t,w_1,w_2,w_3,w_4\n0.005,0,x,0,0\n");
  p = run_ofc("simulate " + s + " -q --csv " + path("r.csv") + " --measurement-error " + path("w.csv"));
  EXPECT_EQ(p.status, 2) << p.output;
  EXPECT_NE(p.output.find("column w_2"), std::string::npos) << p.output;
}

}  // namespace
}  // namespace ofc::test
