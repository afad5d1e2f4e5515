#pragma once
/// Numbers in messages and printed tables: `digits` significant digits in the stream's default
/// float format (e.g. 0.0001234, 1.234e+05), the one formatting the commands' text output, the
/// design report and the error messages share. Files of numbers (CSV, JSON) use
/// io::format_double (output_file.hpp), which round-trips.
#include <sstream>
#include <string>

namespace ofc::io {

inline std::string significant(double v, int digits) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

}  // namespace ofc::io
