#pragma once
/// What every libFuzzer harness shares: a private temporary folder holding a copy of configs/
/// (scenarios, robots/), so that paths the fuzzed file names (`system.model`, `base`) resolve as
/// they do for the CLI, and the write of the fuzzed bytes to a file in it that the loader then
/// reads by name, exactly as `ofc` does.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#ifndef OFC_SOURCE_DIR
#error "OFC_SOURCE_DIR must be defined by CMake"
#endif

namespace ofc::fuzz {

namespace fs = std::filesystem;

/// Created once per process (LLVMFuzzerInitialize), removed by the operating system's tmp policy.
inline fs::path& folder() {
  static fs::path dir;  // set once in initialise(), read-only afterwards
  return dir;
}

inline void initialise() {
  std::string pattern = (fs::temp_directory_path() / "ofc_fuzz_XXXXXX").string();
  if (!mkdtemp(pattern.data())) std::abort();
  folder() = pattern;
  const fs::path configs = fs::path(OFC_SOURCE_DIR) / "configs";
  fs::copy(configs, folder(), fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

/// Writes the fuzzed bytes to `<folder>/<name>` and returns that path.
inline std::string write_input(const std::uint8_t* data, std::size_t size, const char* name) {
  const std::string path = (folder() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();
  return path;
}

}  // namespace ofc::fuzz
