#include "io/measurement_error_trace.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

#include "io/input_error.hpp"
#include "io/output_file.hpp"
#include "io/text_bytes.hpp"

namespace ofc::io {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      f.push_back(cur);
      cur.clear();
    } else if (ch != '\r' && ch != ' ' && ch != '\t') {
      cur += ch;
    }
  }
  f.push_back(cur);
  return f;
}

/// The largest sample index a trace may name: 2^53, below which every index is an exact double
/// (a run of 10^9 samples is already far beyond any scenario; found by fuzz/trace_fuzz.cpp: a
/// time of 7.8e24 s converted to `long` was undefined behaviour).
constexpr double kMaxSample = 9007199254740992.0;

std::string column_name(int j) { return j == 0 ? "t" : "w_" + std::to_string(j); }

}  // namespace

simulation::MeasurementErrorTrace read_measurement_error(const std::string& path, int channels, double period) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the measurement error trace");
  simulation::MeasurementErrorTrace trace;
  trace.channels = channels;
  std::string line;
  long row = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = split(line);
    const std::string where = "row " + std::to_string(row);
    if (!header) {
      std::string expected = "t";
      for (int j = 1; j <= channels; ++j) expected += ",w_" + std::to_string(j);
      if (static_cast<int>(f.size()) != channels + 1)
        throw InputError(path, where + " (header)",
                         "expected " + std::to_string(channels + 1) + " columns `" + expected + "` (the measurement has " +
                             std::to_string(channels) + " channels), got " + std::to_string(f.size()));
      for (int j = 0; j <= channels; ++j)
        if (f[j] != column_name(j))
          throw InputError(path, where + " (header), column " + std::to_string(j + 1),
                           "expected `" + column_name(j) + "`, got `" + printable(f[j]) + "`");
      header = true;
      continue;
    }
    if (static_cast<int>(f.size()) != channels + 1)
      throw InputError(path, where, "expected " + std::to_string(channels + 1) + " fields, got " + std::to_string(f.size()));
    std::vector<double> values(channels + 1);
    for (int j = 0; j <= channels; ++j) {
      const char* b = f[j].data();
      const char* e = b + f[j].size();
      const auto r = std::from_chars(b, e, values[j]);
      if (f[j].empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(values[j]))
        throw InputError(path, where + ", column " + column_name(j), "expected a finite number, got `" + printable(f[j]) + "`");
    }
    const double t = values[0];
    const double kr = std::round(t / period);
    if (kr > kMaxSample) {  // beyond any run's length, and beyond what a `long` holds exactly
      std::ostringstream os;
      os << std::setprecision(17) << "expected a time of at most " << kMaxSample << " samples (T = " << period << " s), got "
         << t;
      throw InputError(path, where + ", column t", os.str());
    }
    if (t < 0 || std::abs(t / period - kr) > 1e-6) {
      std::ostringstream os;
      os << std::setprecision(17) << "expected a sampling instant k T (T = " << period << " s, k >= 0), got " << t;
      throw InputError(path, where + ", column t", os.str());
    }
    const long k = static_cast<long>(kr);
    if (!trace.samples.empty() && k <= trace.samples.back())
      throw InputError(path, where + ", column t", "expected times in increasing order, one row per sample");
    trace.samples.push_back(k);
    trace.values.insert(trace.values.end(), values.begin() + 1, values.end());
  }
  if (!header) throw InputError(path, "row 1 (header)", "expected the header `t,w_1,..` (the file is empty)");
  return trace;
}

void write_measurement_error(const std::string& path, const Eigen::MatrixXd& W, long first, double period,
                             const std::string& comment) {
  write_atomically(path, [&](std::ostream& o) {
    if (!comment.empty()) o << "# " << comment << "\n";
    o << "t";
    for (int j = 1; j <= W.cols(); ++j) o << ",w_" << j;
    o << "\n" << std::setprecision(17);
    for (long r = 0; r < W.rows(); ++r) {
      o << static_cast<double>(first + r) * period;
      for (int j = 0; j < W.cols(); ++j) o << "," << W(r, j);
      o << "\n";
    }
  });
}

}  // namespace ofc::io
