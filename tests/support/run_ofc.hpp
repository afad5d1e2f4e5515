#pragma once
/// Run the built `ofc` binary as a user would, capturing its output and exit status.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace ofc::test {

struct Process {
  int status = -1;
  std::string output;  ///< stdout and stderr together
};

/// A shell command, its stdout and stderr together, and its exit status (-1 when it did not
/// exit normally).
inline Process shell(const std::string& cmd) {
  Process p;
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  if (!f) return p;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), f)) > 0) p.output.append(buf.data(), n);
  const int raw = pclose(f);
  p.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return p;
}

/// `ofc ARGS` with the working folder `cwd` (relative paths in ARGS, and ofc's default output
/// paths, are then inside it); "" keeps the test's own working folder.
inline Process run_ofc_in(const std::string& cwd, const std::string& args) {
  return shell((cwd.empty() ? "" : "cd '" + cwd + "' && ") + std::string(OFC_BINARY) + " " + args);
}

inline Process run_ofc(const std::string& args) { return run_ofc_in("", args); }

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// A fresh, empty temporary folder per test, removed afterwards; files are named inside it.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("ofc_" + std::string(info->test_suite_name()) + "_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write_scenario(const nlohmann::json& j, const std::string& name = "s.json") {
    write_text(path(name), j.dump(2));
    return path(name);
  }
  nlohmann::json read_json(const std::string& name) const { return nlohmann::json::parse(read_text(path(name))); }
  std::filesystem::path dir_;
};

}  // namespace ofc::test
