#pragma once
/// The `predicted` object of `check --json` (docs/cli.md): the noise prediction of
/// stability/noise_prediction.hpp.
#include <nlohmann/json.hpp>

#include "stability/analysis.hpp"

namespace ofc::io {

/// {"end": {"chatter", "rms_pos" (n > 0 only), "rms_att" (l > 0 only), "rms_est"}, "motion": the
/// same keys (when predicted), "levels_per_sample": number or null without a quantised channel}.
nlohmann::json prediction_json(const stability::NoisePrediction& p);

/// Adds `predicted` to check's report when the analysis made a prediction, or
/// `predicted: {"error": why}` when it could not (the sampled loop not locally stable); nothing
/// for scenarios without sampling or without a sensor.
void add_prediction(nlohmann::json& report, const stability::Analysis& analysis);

}  // namespace ofc::io
