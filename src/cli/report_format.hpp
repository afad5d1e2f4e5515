#pragma once
/// Number formatting shared by the commands that print tables and write JSON reports
/// (region, margins).
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace ofc::cli {

/// Five significant digits, for printed tables.
inline std::string num5(double v) {
  std::ostringstream os;
  os << std::setprecision(5) << v;
  return os.str();
}

/// JSON has no NaN or infinity: those are written as null.
inline nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace ofc::cli
