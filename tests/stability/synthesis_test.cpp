// Gain synthesis: the proposed gains satisfy (B11)-(B14) at rho, and are the smallest of their form.
#include "stability/synthesis.hpp"

#include "io/scenario_edit.hpp"

#include <gtest/gtest.h>

#include "support/scenarios.hpp"

namespace ofc::stability {
namespace {

struct Base {
  scenario::Setup setup;
  ModelBounds bounds;
};

Base prepare_base(const nlohmann::json& j) {
  Base b{scenario::build_setup(test::scenario_from(j)), {}};
  b.bounds = model_bounds(*b.setup.model, *b.setup.motion, b.setup.s0.data());
  return b;
}

TEST(StabilitySynthesis, SynthesisedGainsHoldAndShrinkingAnyByTenPercentBreaksOne) {
  // Shrinking K_p, K_v, L_p or L_v alone by 10% must break (B11), (B12), (B13) or (B14)
  // respectively (the factors sit 1e-6 above their minima); K_p's shrink also lowers (B13)'s
  // right-hand side, which then still holds. Checked at three radii.
  const Base b = prepare_base(test::spacecraft_scenario());
  for (double rho : {0.1, 0.5, 0.9}) {
    const Synthesis syn = synthesize(b.bounds, b.setup.gains, rho);
    for (bool m : syn.minimal) EXPECT_TRUE(m);
    const Conditions ok = evaluate_conditions(b.bounds, gain_eigenvalues(syn.gains), rho);
    EXPECT_TRUE(ok.all_hold()) << "rho = " << rho;
    for (int i = 0; i < 4; ++i) EXPECT_LT(ok.B[i].margin(), 1e-5 * ok.B[i].lhs) << "(B1" << i + 1 << ") not tight";
    for (int i = 0; i < 4; ++i) {
      auto f = syn.factor;
      f[i] *= 0.9;
      const Conditions shrunk = evaluate_conditions(b.bounds, gain_eigenvalues(scaled_gains(b.setup.gains, f)), rho);
      EXPECT_FALSE(shrunk.all_hold()) << "rho = " << rho << ", gain " << i;
      EXPECT_FALSE(shrunk.B[i].holds()) << "rho = " << rho << ", gain " << i;
    }
  }
}

TEST(StabilitySynthesis, KeepsTheBlockRatiosAndTheLambdas) {
  // Two translating bodies with per-block gains: every diagonal entry of a gain is scaled by the
  // same factor, so the position/attitude and body/body ratios are those of the scenario.
  auto j = test::spacecraft_scenario();
  j["system"] = {{"type", "rigid_bodies"},
                 {"translation", true},
                 {"bodies", {{{"inertia", {1.0, 0.63, 0.85}}, {"mass", 10.0}}, {{"inertia", {2.0, 2.0, 2.0}}, {"mass", 5.0}}}}};
  j["controller_model"] = j["system"];
  j["trajectory"]["attitude"] = {{{"axis", {1, 1, 1}}, {"angle", 0.5}}, {{"axis", {0, 0, 1}}, {"angle", 1.0}}};
  j["trajectory"]["position"] = {{"start", {0, 0, 0, 1, 1, 1}}, {"displacement", {1, 0, 0, 0, 1, 0}}};
  j["initial"] = nlohmann::json::object();
  j.erase("sensor");
  j["controller"]["Kp"] = {{"position", {100, 200, 300, 400, 500, 600}}, {"attitude", {1600, 800}}};
  j["controller"]["Lv"] = {{"position", 50}, {"attitude", {120, 90}}};
  const Base b = prepare_base(j);
  const Synthesis syn = synthesize(b.bounds, b.setup.gains, 0.5);
  EXPECT_TRUE(evaluate_conditions(b.bounds, gain_eigenvalues(syn.gains), 0.5).all_hold());
  for (int k = 0; k < b.setup.gains.Kp.size(); ++k) {
    EXPECT_NEAR(syn.gains.Kp(k) / b.setup.gains.Kp(k), syn.factor[0], 1e-15 * syn.factor[0]);
    EXPECT_NEAR(syn.gains.Lv(k) / b.setup.gains.Lv(k), syn.factor[3], 1e-15 * syn.factor[3]);
  }
  EXPECT_EQ(syn.gains.Lambda_d, b.setup.gains.Lambda_d);
  EXPECT_EQ(syn.gains.Lambda_e, b.setup.gains.Lambda_e);
  // The document as written: the same numbers, scaled, with the same shape.
  const nlohmann::json doc = io::scaled_gains_document(j, syn.factor);
  EXPECT_DOUBLE_EQ(doc["controller"]["Kp"]["position"][5].get<double>(), 600 * syn.factor[0]);
  EXPECT_DOUBLE_EQ(doc["controller"]["Kp"]["attitude"][1].get<double>(), 800 * syn.factor[0]);
  EXPECT_DOUBLE_EQ(doc["controller"]["Lv"]["position"].get<double>(), 50 * syn.factor[3]);
  EXPECT_DOUBLE_EQ(doc["controller"]["Kv"].get<double>(), 35 * syn.factor[1]);
  EXPECT_EQ(doc["controller"]["Lambda_d"], j["controller"]["Lambda_d"]);
  const Base again = prepare_base(doc);  // and it is a valid scenario with the synthesised gains
  for (int k = 0; k < again.setup.gains.Kp.size(); ++k)
    EXPECT_NEAR(again.setup.gains.Kp(k), syn.gains.Kp(k), 1e-12 * syn.gains.Kp(k));
}

TEST(StabilitySynthesis, WithoutMotionTheProportionalGainsAreUnconstrainedAndKept) {
  // v_dM = 0 (no rotation): beta = 0, so (B11) holds for every K_p and the factor stays 1.
  auto j = test::spacecraft_scenario();
  j["trajectory"]["attitude"][0]["angle"] = 0.0;
  const Base b = prepare_base(j);
  const Synthesis syn = synthesize(b.bounds, b.setup.gains, 0.5);
  EXPECT_FALSE(syn.minimal[0]);
  EXPECT_EQ(syn.factor[0], 1.0);
  EXPECT_TRUE(evaluate_conditions(b.bounds, gain_eigenvalues(syn.gains), 0.5).all_hold());
  EXPECT_THROW(synthesize(b.bounds, b.setup.gains, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace ofc::stability
