/// libFuzzer harness: a measurement error trace as `ofc simulate --measurement-error` reads it
/// (io::read_measurement_error). The first input byte picks the loop the trace is read for (1 to
/// 16 measured channels, a period of 10 ms, 1 ms or 0.25 s), the rest is the CSV. A trace that
/// reads is then checked against the reader's promises: `channels` values per row, every value
/// finite, sample indices strictly increasing and non-negative. Only io::InputError may escape;
/// anything else (a crash, a sanitizer report, another exception, a broken promise) is a finding.
#include <cmath>

#include "fuzz/fuzz_support.hpp"
#include "io/input_error.hpp"
#include "io/measurement_error_trace.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ofc::fuzz::initialise();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int channels = 1 + (data[0] & 0x0f);
  static constexpr double kPeriods[] = {0.01, 0.001, 0.25, 0.01};
  const double period = kPeriods[(data[0] >> 4) & 0x03];
  const std::string path = ofc::fuzz::write_input(data + 1, size - 1, "trace_input.csv");
  try {
    const ofc::simulation::MeasurementErrorTrace trace = ofc::io::read_measurement_error(path, channels, period);
    if (trace.channels != channels) std::abort();
    if (trace.values.size() != trace.samples.size() * static_cast<std::size_t>(channels)) std::abort();
    for (double w : trace.values)
      if (!std::isfinite(w)) std::abort();
    for (std::size_t i = 0; i < trace.samples.size(); ++i) {
      if (trace.samples[i] < 0) std::abort();
      if (i > 0 && trace.samples[i] <= trace.samples[i - 1]) std::abort();
    }
  } catch (const ofc::io::InputError&) {
  }
  return 0;
}
