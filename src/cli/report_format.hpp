#pragma once
/// Number formatting shared by the commands that print tables (region, margins).
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace ofc::cli {

/// Five significant digits, for printed tables.
inline std::string num5(double v) {
  std::ostringstream os;
  os << std::setprecision(5) << v;
  return os.str();
}

}  // namespace ofc::cli
