#include "io/scenario_edit.hpp"

namespace ofc::io {

namespace {

/// x * factor for a number, or each number of an array / object (a gain as written, SPEC 6).
json scaled(const json& x, double factor) {
  if (x.is_number()) return x.get<double>() * factor;
  json out = x;
  if (x.is_array() || x.is_object())
    for (auto it = out.begin(); it != out.end(); ++it) *it = scaled(*it, factor);
  return out;
}

}  // namespace

json scaled_gains_document(const json& document, const std::array<double, 4>& factor) {
  static constexpr const char* kScaled[4] = {"Kp", "Kv", "Lp", "Lv"};
  json doc = document;
  for (int i = 0; i < 4; ++i) doc["controller"][kScaled[i]] = scaled(document["controller"][kScaled[i]], factor[i]);
  return doc;
}

}  // namespace ofc::io
