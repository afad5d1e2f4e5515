// ofc design's `disk_margin` and `certificate` requirements against the commands they name: the
// requirement's value on a candidate equals what `ofc loop --json` and `ofc certify --linear-only
// --json` write for the same scenario (written here by hand from the base file, not by the
// design's own knobs), and a bound just beyond the value flips the verdict. On the spacecraft
// (rigid_body) and on the DH arm (manipulator, the Comau proxy's model file).
//
// Deliberate breaks run (each failed the tests below, then was reverted):
//  - the all-channel value times (1 + 1e-6): the spacecraft's and the arm's all-channel checks
//    failed (kSame is 1e-9), and so did the flips around the true value;
//  - "each" as the largest loop-at-a-time alpha instead of the smallest: the spacecraft's check;
//  - the certificate's block bound read from the ellipsoid instead of the l1 bound: the attitude
//    (spacecraft) and position (arm) checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "design/evaluation.hpp"
#include "io/design_file.hpp"
#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A folder with a base scenario; the design file and a hand-edited scenario beside it.
struct LinearFolder {
  fs::path dir;
  LinearFolder(const std::string& name, const json& base) {
    dir = fs::temp_directory_path() / ("ofc_design_linear_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "base.json") << base.dump(2);
  }
  ~LinearFolder() { fs::remove_all(dir); }
  design::CandidateResult evaluate(const json& design, const std::vector<double>& p) const {
    std::ofstream(dir / "design.json") << design.dump(2);
    const io::DesignFile file = io::load_design((dir / "design.json").string());
    const design::Evaluator ev(file.spec);
    return ev.evaluate(p, file.spec.search_seeds, design::EvaluationOptions{});
  }
  json read(const std::string& name) const {
    std::ifstream in(dir / name);
    return json::parse(in);
  }
};

/// The largest entry of a (possibly nested) array of numbers.
double largest_entry(const json& j) {
  if (j.is_number()) return j.get<double>();
  double m = -HUGE_VAL;
  for (const auto& e : j) m = std::max(m, largest_entry(e));
  return m;
}

// Same analysis, same scenario numbers (the JSON writes 17 significant digits): equal up to the
// last bits of the round trip of the scenario's numbers through text.
constexpr double kSame = 1e-9;

/// The base's design with one parameter, the 1 ms delay, and the linear requirements.
json linear_design(const std::string& parameter, double lo, double hi, const json& extra) {
  json d = {{"name", "d"},
            {"base", "base.json"},
            {"parameters", {{parameter, {lo, hi}}}},
            {"seeds", {{"search", {1}}, {"verify", {2}}}}};
  d["requirements"] = json::array({{{"kind", "delay"}, {"delay", 0.001}}});
  for (const auto& r : extra) d["requirements"].push_back(r);
  return d;
}

void expect_flips(const LinearFolder& f, json d, std::size_t k, const char* key, double value) {
  d["requirements"][k][key] = value * (1 + 1e-3);
  const design::CandidateResult above = f.evaluate(d, {2500.0});
  d["requirements"][k][key] = value * (1 - 1e-3);
  const design::CandidateResult below = f.evaluate(d, {2500.0});
  const bool lower = std::string(key) == "min_alpha";  // a lower bound fails above the value
  EXPECT_EQ(above.values[k].pass, !lower) << key << " " << above.values[k].method;
  EXPECT_EQ(below.values[k].pass, lower) << key << " " << below.values[k].method;
}

TEST(DesignLinear, SpacecraftDiskMarginAndCertificateAreWhatLoopAndCertifyWrite) {
  const LinearFolder f("spacecraft", test::spacecraft_scenario(3.0));
  const json d = linear_design("controller.Kp", 400, 6400, json::parse(R"([
      { "kind": "disk_margin", "min_alpha": 0.1 },
      { "kind": "disk_margin", "min_alpha": 0.1, "channels": "each" },
      { "kind": "certificate" },
      { "kind": "certificate", "coordinates": "attitude", "max": 1 } ])"));
  const design::CandidateResult c = f.evaluate(d, {2500.0});
  ASSERT_EQ(c.failed, 0) << c.runs[0].status;
  for (std::size_t k = 1; k <= 4; ++k) ASSERT_TRUE(c.values[k].value) << k << " " << c.values[k].method;

  json sc = test::spacecraft_scenario(3.0);  // the candidate by hand: Kp = 2500, the requirement's delay
  sc["controller"]["Kp"] = 2500.0;
  sc["actuator"] = {{"delay", 0.001}};
  std::ofstream(f.dir / "candidate.json") << sc.dump(2);
  ASSERT_EQ(test::run_ofc_in(f.dir.string(), "loop candidate.json --json loop.json").status, 0);
  const test::Process cert = test::run_ofc_in(f.dir.string(), "certify candidate.json --linear-only --json cert.json");
  ASSERT_EQ(cert.status, 0) << cert.output;
  const json loop = f.read("loop.json"), certificate = f.read("cert.json");

  const double all = loop["all"]["disk"]["alpha_lower"].get<double>();
  double each = HUGE_VAL;
  for (const auto& ch : loop["channels"]) each = std::min(each, ch["disk"]["alpha"].get<double>());
  EXPECT_NEAR(*c.values[1].value, all, kSame * all);
  EXPECT_NEAR(*c.values[2].value, each, kSame * each);
  EXPECT_LE(all, each * (1 + 1e-9));  // all at once cannot tolerate more than one at a time
  const double radius = certificate["spectral_radius"].get<double>();
  EXPECT_NEAR(*c.values[3].value, radius, kSame);
  EXPECT_TRUE(c.values[3].pass);
  const double att = largest_entry(certificate["ultimate_bound"]["l1"]["att"]);
  EXPECT_NEAR(*c.values[4].value, att, kSame * att);

  expect_flips(f, d, 1, "min_alpha", all);
  expect_flips(f, d, 2, "min_alpha", each);
  expect_flips(f, d, 4, "max", att);
}

// Kp T^2 beyond the sampled loop's limit: no certificate (certify exits 1) and no disk margin.
TEST(DesignLinear, AnUnstableCandidateHasNeitherMarginNorCertificate) {
  json base = test::spacecraft_scenario(0.5);
  base["controller"]["Kp"] = 1600;
  const LinearFolder f("unstable", base);
  const json d = linear_design("controller.Kp", 400, 1e6, json::parse(R"([
      { "kind": "disk_margin", "min_alpha": 0.1 }, { "kind": "certificate" } ])"));
  const design::CandidateResult c = f.evaluate(d, {4e5});  // Kp T^2 = 10, beyond the ~4 of a double integrator
  EXPECT_FALSE(c.values[1].pass) << c.values[1].method;
  EXPECT_FALSE(c.values[2].pass) << c.values[2].method;
  EXPECT_FALSE(c.values[2].value.has_value()) << c.values[2].method;
}

TEST(DesignLinear, ArmDiskMarginAndPositionCertificateAreWhatLoopAndCertifyWrite) {
  std::ifstream in(fs::path(OFC_SOURCE_DIR) / "configs/manipulator_output_feedback.json");
  json base = json::parse(in);
  base["trajectory"]["duration"] = 0.2;
  base["simulation"]["t_final"] = 0.3;
  const LinearFolder f("arm", base);
  fs::create_directories(f.dir / "robots");
  fs::copy_file(fs::path(OFC_SOURCE_DIR) / "configs/robots/comau_smart3s_proxy.json", f.dir / "robots/comau_smart3s_proxy.json");
  const json d = linear_design("controller.Lambda_d", 2, 50, json::parse(R"([
      { "kind": "disk_margin", "min_alpha": 0.1 },
      { "kind": "certificate", "coordinates": "position", "max": 1 } ])"));
  const design::CandidateResult c = f.evaluate(d, {10.0});
  ASSERT_EQ(c.failed, 0) << c.runs[0].status;
  ASSERT_TRUE(c.values[1].value) << c.values[1].method;
  ASSERT_TRUE(c.values[2].value) << c.values[2].method;

  json sc = base;
  sc["controller"]["Lambda_d"] = 10.0;
  sc["actuator"] = {{"delay", 0.001}};
  std::ofstream(f.dir / "candidate.json") << sc.dump(2);
  ASSERT_EQ(test::run_ofc_in(f.dir.string(), "loop candidate.json --json loop.json").status, 0);
  ASSERT_EQ(test::run_ofc_in(f.dir.string(), "certify candidate.json --linear-only --json cert.json").status, 0);
  const double all = f.read("loop.json")["all"]["disk"]["alpha_lower"].get<double>();
  const double pos = largest_entry(f.read("cert.json")["ultimate_bound"]["l1"]["pos"]);
  EXPECT_NEAR(*c.values[1].value, all, kSame * all);
  EXPECT_NEAR(*c.values[2].value, pos, kSame * pos);
}

// torque_limit "model": the base's URDF's <limit effort> per joint (the Panda's file has seven,
// each effort="87", counted here in its text); a DH robot file holds none and is refused naming
// the key. Broken on purpose (io/urdf_file pushing 0 for every effort): load_design threw, the
// limit refused.
TEST(DesignLinear, TorqueLimitFromTheModelIsTheUrdfsEffort) {
  std::ifstream in(fs::path(OFC_SOURCE_DIR) / "configs/panda_joint_output_feedback.json");
  json base = json::parse(in);
  const LinearFolder f("effort", base);
  fs::create_directories(f.dir / "robots");
  fs::copy_file(fs::path(OFC_SOURCE_DIR) / "configs/robots/panda.urdf", f.dir / "robots/panda.urdf");
  std::ifstream urdf(f.dir / "robots/panda.urdf");
  const std::string text((std::istreambuf_iterator<char>(urdf)), std::istreambuf_iterator<char>());
  std::size_t count = 0;
  for (std::size_t k = text.find("effort=\"87\""); k != std::string::npos; k = text.find("effort=\"87\"", k + 1)) ++count;
  ASSERT_EQ(count, 7u);
  json d = linear_design("controller.Lambda_d", 2, 50, json::parse(R"([ { "kind": "torque_limit", "limit": "model" } ])"));
  std::ofstream(f.dir / "design.json") << d.dump(2);
  const io::DesignFile file = io::load_design((f.dir / "design.json").string());
  EXPECT_EQ(file.spec.requirements[1].limit, std::vector<double>(7, 87.0));

  std::ifstream dh_in(fs::path(OFC_SOURCE_DIR) / "configs/manipulator_output_feedback.json");
  json dh = json::parse(dh_in);
  std::ofstream(f.dir / "base.json") << dh.dump(2);
  fs::copy_file(fs::path(OFC_SOURCE_DIR) / "configs/robots/comau_smart3s_proxy.json", f.dir / "robots/comau_smart3s_proxy.json");
  try {
    io::load_design((f.dir / "design.json").string());
    ADD_FAILURE() << "a DH robot file's \"model\" limit was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key_path(), "requirements[1].limit") << e.what();
  }
}

TEST(DesignLinear, RefusesBadLinearRequirementsNamingTheKey) {
  const LinearFolder f("refusals", test::spacecraft_scenario(0.5));
  auto linear_refusal = [&](const json& r, const json& base_edit = json::object()) {
    json base = test::spacecraft_scenario(0.5);
    base.merge_patch(base_edit);
    std::ofstream(f.dir / "base.json") << base.dump(2);
    std::ofstream(f.dir / "design.json") << linear_design("controller.Kp", 400, 6400, json::array({r})).dump(2);
    try {
      const io::DesignFile file = io::load_design((f.dir / "design.json").string());
      const design::Evaluator ev(file.spec);
    } catch (const InputError& e) {
      return e.key_path();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(linear_refusal({{"kind", "disk_margin"}, {"min_alpha", 0.0}}), "requirements[1].min_alpha");
  EXPECT_EQ(linear_refusal({{"kind", "disk_margin"}, {"min_alpha", 0.5}, {"skew", 2}}), "requirements[1].skew");
  EXPECT_EQ(linear_refusal({{"kind", "disk_margin"}, {"min_alpha", 0.5}, {"channels", "some"}}), "requirements[1].channels");
  EXPECT_EQ(linear_refusal({{"kind", "certificate"}, {"coordinates", "attitude"}}), "requirements[1].max");
  EXPECT_EQ(linear_refusal({{"kind", "certificate"}, {"coordinates", "position"}, {"max", 1}}), "requirements[1].coordinates");
  EXPECT_EQ(linear_refusal({{"kind", "certificate"}}, {{"sensor", nullptr}}), "requirements[1].kind");
  EXPECT_EQ(linear_refusal({{"kind", "certificate"}, {"coordinates", "attitude"}, {"max", 1}}), "accepted");
  EXPECT_EQ(linear_refusal({{"kind", "disk_margin"}, {"min_alpha", 0.5}, {"channels", "each"}, {"skew", -0.5}}), "accepted");
}

}  // namespace
}  // namespace ofc
