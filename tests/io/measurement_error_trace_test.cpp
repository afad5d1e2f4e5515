// io/measurement_error_trace: the reader's refusals found by fuzz/trace_fuzz.cpp (a time so large
// that its sample index does not fit a `long`; raw bytes in a message) and its promises on a file
// it accepts (rows at their sampling instants, values in channel order). Seen failing with the
// sample cap removed (ATimeBeyond...) and with fields quoted raw (RawBytes...).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/input_error.hpp"
#include "io/measurement_error_trace.hpp"

namespace ofc {
namespace {

std::string trace_file(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("ofc_trace_test_" + name + ".csv")).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// The message of the InputError the reader throws for `text` ("" if none).
std::string trace_error(const std::string& name, const std::string& text, int channels = 3, double period = 0.01) {
  const std::string path = trace_file(name, text);
  std::string what;
  try {
    (void)io::read_measurement_error(path, channels, period);
  } catch (const io::InputError& e) {
    what = e.what();
  }
  std::filesystem::remove(path);
  return what;
}

TEST(MeasurementErrorTrace, ReadsRowsAtTheirSamplingInstants) {
  const std::string path = trace_file("good", "# a comment\nt,w_1,w_2\n0,1e-3,-2e-3\n0.03,0,5\n");
  const simulation::MeasurementErrorTrace tr = io::read_measurement_error(path, 2, 0.01);
  std::filesystem::remove(path);
  ASSERT_EQ(tr.samples.size(), 2u);
  EXPECT_EQ(tr.samples[0], 0);
  EXPECT_EQ(tr.samples[1], 3);  // 0.03 s / 10 ms
  ASSERT_EQ(tr.values.size(), 4u);
  EXPECT_EQ(tr.values[1], -2e-3);
  EXPECT_EQ(tr.values[3], 5.0);
}

TEST(MeasurementErrorTrace, ATimeBeyondAnySampleIndexIsRefused) {
  // 7.8e24 s at T = 10 ms is sample 7.8e26: the conversion to `long` was undefined behaviour
  // (UBSan in trace_fuzz); now the reader names the row and the column.
  const std::string e = trace_error("huge", "t,w_1,w_2,w_3\n7777777777777777777777777,0,-0.001,0\n");
  EXPECT_NE(e.find("row 2, column t"), std::string::npos) << e;
  EXPECT_NE(e.find("at most"), std::string::npos) << e;
  // The largest index a double holds exactly (2^53) is the last one accepted.
  EXPECT_EQ(trace_error("edge", "t,w_1\n9007199254740992,0\n", 1, 1.0), "");
  EXPECT_NE(trace_error("over", "t,w_1\n9007199254740994,0\n", 1, 1.0), "");
}

TEST(MeasurementErrorTrace, RawBytesAreQuotedAsHex) {
  const std::string e = trace_error("bytes", "t,w_1,w_2,w_3\n0,\xFF\x01,0,0\n");
  EXPECT_NE(e.find("\\xFF\\x01"), std::string::npos) << e;
  EXPECT_EQ(e.find('\xFF'), std::string::npos) << e;
  const std::string h = trace_error("header", "t,w_\xFE\n", 1);
  EXPECT_NE(h.find("\\xFE"), std::string::npos) << h;
}

}  // namespace
}  // namespace ofc
