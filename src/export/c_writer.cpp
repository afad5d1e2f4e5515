#include "export/c_writer.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ofc::exporter {

std::string c_number(double v, Precision precision) {
  if (!std::isfinite(v)) throw std::invalid_argument("a non-finite number has no C literal");
  char buf[64];
  const bool is_float = precision == Precision::float_precision;
  if (is_float) std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(v)));
  else
    std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s(buf);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";  // a floating constant, not an int
  if (is_float) s += "f";
  return s;
}

std::string c_array(const std::vector<double>& values, Precision precision) {
  if (values.empty()) return "{" + c_number(0.0, precision) + "}";
  std::string s = "{";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) s += ", ";
    s += c_number(values[i], precision);
  }
  return s + "}";
}

std::string c_rows(const std::vector<std::vector<double>>& rows, std::size_t width, Precision pr) {
  if (rows.empty()) return "{" + c_array(std::vector<double>(width, 0.0), pr) + "}";
  std::string s = "{";
  for (std::size_t i = 0; i < rows.size(); ++i) s += (i ? ", " : "") + c_array(rows[i], pr);
  return s + "}";
}

}  // namespace ofc::exporter
