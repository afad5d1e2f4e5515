#include "io/prediction_json.hpp"

namespace ofc::io {

namespace {

nlohmann::json predicted_json(const stability::PredictedNoise& p) {
  nlohmann::json j;
  j["chatter"] = p.chatter;
  if (p.has_position) j["rms_pos"] = p.rms_pos;
  if (p.has_attitude) j["rms_att"] = p.rms_att;
  if (p.has_observer) j["rms_est"] = p.rms_est;
  return j;
}

}  // namespace

nlohmann::json prediction_json(const stability::NoisePrediction& p) {
  nlohmann::json j;
  j["end"] = predicted_json(p.end);
  if (p.motion) j["motion"] = predicted_json(*p.motion);
  else if (!p.motion_error.empty())
    j["motion"] = {{"error", p.motion_error}};
  j["levels_per_sample"] = p.levels_per_sample ? nlohmann::json(*p.levels_per_sample) : nlohmann::json(nullptr);
  return j;
}

void add_prediction(nlohmann::json& report, const stability::Analysis& a) {
  if (a.prediction) report["predicted"] = prediction_json(*a.prediction);
  else if (!a.prediction_error.empty())
    report["predicted"] = {{"error", a.prediction_error}};
}

}  // namespace ofc::io
