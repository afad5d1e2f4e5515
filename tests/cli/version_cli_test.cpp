// `ofc --version` and the provenance every result file records: the printed version is the CMake
// project version (OFC_VERSION, passed by CMake as a definition, not read from ofc), the revision
// is the checkout's HEAD as git itself reports it (or an ancestor of HEAD, when HEAD moved after
// the build); simulate's metrics, check's JSON and the sweep CSV carry the same string, and a
// synthesised scenario's description ends with it. A sweep
// started by another build of the same version resumes; one of another version does not.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>

#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// What git says HEAD of the source folder is (7 hex digits or more), or "" when the sources are
/// not a git checkout or git is missing: computed here independently of the build's stamp.
std::string git_head() {
  const std::string cmd = "git -C '" + std::string(OFC_SOURCE_DIR) + "' rev-parse --show-toplevel --short=7 HEAD 2>/dev/null";
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return "";
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, f)) out += buf;
  if (pclose(f) != 0) return "";
  const std::size_t nl = out.find('\n');
  if (nl == std::string::npos) return "";
  std::error_code ec;
  // Only ofc's own checkout: sources unpacked inside another repository have no revision.
  if (!fs::equivalent(out.substr(0, nl), OFC_SOURCE_DIR, ec)) return "";
  std::string head = out.substr(nl + 1);
  while (!head.empty() && (head.back() == '\n' || head.back() == '\r')) head.pop_back();
  return head;
}

/// "0.1.0 (git 4218ec8)" from `ofc --version`.
std::string printed_version() {
  const auto r = test::run_ofc("--version");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.rfind("ofc ", 0), 0u) << r.output;
  std::string v = r.output.substr(4);
  if (!v.empty() && v.back() == '\n') v.pop_back();
  return v;
}

using VersionCli = test::CliTest;

TEST_F(VersionCli, PrintsTheProjectVersionAndTheCheckoutsRevision) {
  const std::string v = printed_version();
  std::smatch m;
  ASSERT_TRUE(std::regex_match(v, m, std::regex(R"(([0-9]+\.[0-9]+\.[0-9]+)( \(git ([0-9a-f]{7,40})(-dirty)?\))?)"))) << v;
  EXPECT_EQ(m[1].str(), OFC_VERSION);
  const std::string head = git_head();
  if (head.empty()) {
    EXPECT_FALSE(m[2].matched) << "not a git checkout, yet a revision is printed: " << v;
  } else {
    ASSERT_TRUE(m[2].matched) << "a git checkout at " << head << ", yet no revision is printed: " << v;
    // HEAD may move after the build (a commit while the suite runs): the binary then names an
    // older commit. It must still be a commit of this checkout, HEAD or one of its ancestors.
    if (m[3].str() != head) {
      const std::string rev = m[3].str();
      const std::string git = "git -C '" + std::string(OFC_SOURCE_DIR) + "' ";
      EXPECT_EQ(std::system((git + "merge-base --is-ancestor " + rev + " HEAD 2>/dev/null").c_str()), 0)
          << "the binary's revision " << rev << " is neither HEAD (" << head << ") nor an ancestor of it";
      std::printf("note: the binary was built at %s, HEAD is now %s\n", rev.c_str(), head.c_str());
    }
  }
}

TEST_F(VersionCli, MetricsCheckAndSweepFilesRecordThePrintedVersion) {
  const std::string v = printed_version();
  json sc = test::spacecraft_scenario();
  sc["simulation"]["t_final"] = 0.2;
  const std::string s = write_scenario(sc);
  auto r = test::run_ofc("simulate " + s + " -q --csv " + path("a.csv") + " --metrics " + path("m.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_json("m.json")["ofc_version"], v);
  r = test::run_ofc("check " + s + " --json " + path("c.json"));
  ASSERT_NE(r.status, 2) << r.output;  // 0 or 1: the conditions' answer, a report either way
  EXPECT_EQ(read_json("c.json")["ofc_version"], v);
  // A written scenario must stay valid input (unknown keys are errors): the version goes into its description.
  r = test::run_ofc("check " + s + " --synthesize --rho 0.5 --out " + path("syn.json"));
  ASSERT_NE(r.status, 2) << r.output;
  const std::string d = read_json("syn.json")["description"];
  const std::string want = "(ofc " + v + ")";
  ASSERT_GE(d.size(), want.size()) << d;
  EXPECT_EQ(d.substr(d.size() - want.size()), want) << d;

  write_scenario(sc, "base.json");
  test::write_text(path("sweep.json"), R"({"base": "base.json", "grid": {"controller.Kp": [800, 1600]}, "seeds": [1]})");
  r = test::run_ofc("sweep " + path("sweep.json") + " -q --jobs 1 --csv " + path("w.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string w = test::read_text(path("w.csv"));
  const std::string first = w.substr(0, w.find('\n'));
  EXPECT_EQ(first.rfind("# ofc " OFC_VERSION " sweep ", 0), 0u) << first;
  const std::size_t paren = v.find(" (git ");
  // "0.1.0 (git abc1234)" -> the line ends with " git abc1234"; "0.1.0" -> no revision.
  const std::string tail = paren == std::string::npos ? "" : " git " + v.substr(paren + 6, v.size() - paren - 7);
  if (tail.empty()) {
    EXPECT_EQ(first.find(" git "), std::string::npos) << first;
  }
  ASSERT_GE(first.size(), tail.size());
  EXPECT_EQ(first.substr(first.size() - tail.size()), tail) << first;

  // A partial file started by another build of the same version (another revision) resumes: its
  // rows are kept, so the result equals the uninterrupted sweep but for the first line.
  std::string header_and_one_row = w.substr(first.size() + 1);
  header_and_one_row = header_and_one_row.substr(0, header_and_one_row.find('\n', header_and_one_row.find('\n') + 1) + 1);
  const std::string identity = first.substr(0, first.size() - tail.size());
  test::write_text(path("x.csv.partial"), identity + " git 0000000\n" + header_and_one_row);
  r = test::run_ofc("sweep " + path("sweep.json") + " -q --jobs 1 --resume --csv " + path("x.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string x = test::read_text(path("x.csv"));
  EXPECT_EQ(x.substr(0, x.find('\n')), identity + " git 0000000");
  EXPECT_EQ(x.substr(x.find('\n')), w.substr(w.find('\n')));

  // Another version is another program: resume refuses its partial file (exit 2, naming it).
  std::string other = identity;
  other.replace(other.find(OFC_VERSION), std::string(OFC_VERSION).size(), "999.0.0");
  test::write_text(path("y.csv.partial"), other + "\n" + header_and_one_row);
  r = test::run_ofc("sweep " + path("sweep.json") + " -q --jobs 1 --resume --csv " + path("y.csv"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("y.csv.partial"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace ofc::cli
