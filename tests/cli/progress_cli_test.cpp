// The progress lines of `ofc region` and `ofc margins` (cli/progress.hpp) through the binary, on a
// pipe as in scripts/run_case_studies.sh: nothing without --progress (stderr is no terminal), and
// with it lines whose last counts agree with what the command wrote: every direction of each
// phase, and as many margin steps as the curves file holds evaluated values.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>

#include "support/run_ofc.hpp"
#include "support/scenarios.hpp"

namespace ofc::cli {
namespace {

using nlohmann::json;
using ProgressCli = test::CliTest;

/// The paper's spacecraft with a short run: a few milliseconds per simulation.
/// The output's lines that start with `prefix`.
std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) out.push_back(line);
  return out;
}

TEST_F(ProgressCli, RegionCountsEveryDirectionOfBothPhasesAndOnlyWithProgress) {
  const std::string s = write_scenario(test::spacecraft_scenario(2.5));
  const std::string args = "region " + s + " --directions 3 --resolution 0.2 --slice-directions 4 -q --csv " + path("r.csv") +
                           " --json " + path("r.json") + " --slice-csv " + path("s.csv");
  const auto quiet = test::run_ofc(args);
  ASSERT_EQ(quiet.status, 0) << quiet.output;
  EXPECT_TRUE(lines_starting(quiet.output, "region: ").empty()) << quiet.output;

  const auto p = test::run_ofc(args + " --progress");
  ASSERT_EQ(p.status, 0) << p.output;
  const auto lines = lines_starting(p.output, "region: ");
  ASSERT_FALSE(lines.empty()) << p.output;
  // The directions phase ends at 3/3, the slice phase at 4/4; the run count never goes down and
  // is at least one run per direction.
  bool directions_done = false;
  long runs = 0;
  const std::regex re(R"(region: (\d+)/(\d+) (directions|slice directions), (\d+) runs, \d+ s)");
  for (const auto& l : lines) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(l, m, re)) << l;
    if (m[3] == "directions" && m[1] == "3" && m[2] == "3") directions_done = true;
    EXPECT_GE(std::stol(m[4]), runs) << l;
    runs = std::stol(m[4]);
  }
  EXPECT_TRUE(directions_done) << p.output;
  EXPECT_EQ(lines.back().rfind("region: 4/4 slice directions, ", 0), 0u) << p.output;
  EXPECT_GE(runs, 3 + 4);
}

TEST_F(ProgressCli, MarginsCountsTheStepsTheCurvesFileHolds) {
  const std::string s = write_scenario(test::spacecraft_scenario(2.5));
  const auto p = test::run_ofc("margins " + s + " --seeds 2 --resolution 0.2 --max-factor 4 --progress --csv " + path("m.csv") +
                               " --json " + path("m.json"));
  ASSERT_EQ(p.status, 0) << p.output;
  // A step is one value of one stress, run for each of its seeds: one group of consecutive rows
  // with the same stress and value in the curves file. The table has one row per stress.
  std::istringstream curves(test::read_text(path("m_curves.csv")));
  std::string line, previous;
  std::getline(curves, line);  // header
  long steps = 0;
  while (std::getline(curves, line)) {
    const std::size_t second = line.find(',', line.find(',') + 1);
    const std::string key = line.substr(0, second);
    if (key != previous) ++steps;
    previous = key;
  }
  const std::string table = test::read_text(path("m.csv"));
  const long stresses = static_cast<long>(std::count(table.begin(), table.end(), '\n')) - 1;
  const auto lines = lines_starting(p.output, "margins: ");
  ASSERT_FALSE(lines.empty()) << p.output;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_match(lines.back(), m, std::regex(R"(margins: (\d+) steps over (\d+) stresses \(last: \S+ at \S+\), \d+ s)")))
      << lines.back();
  EXPECT_EQ(std::stol(m[1]), steps);
  EXPECT_EQ(std::stol(m[2]), stresses);
}

}  // namespace
}  // namespace ofc::cli
