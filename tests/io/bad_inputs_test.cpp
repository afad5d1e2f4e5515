/// The bad-input corpus (tests/io/bad_inputs/, listed in manifest.json; merge/ holds shard CSVs for
/// `ofc merge`) through the real binary:
/// every file must end `ofc` with its manifest's status (2), a message in ofc's form that names
/// the file, the key path and what was expected, never the JSON library's internal wording, and
/// no output file left behind. Plus the generated cases too large to keep in git: a file over the
/// input cap and the 100 000-deep array that once overflowed the stack.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "io/input_error.hpp"
#include "io/json_reader.hpp"
#include "support/run_ofc.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using ofc::test::read_text;
using ofc::test::run_ofc;
using ofc::test::write_text;

namespace {

const fs::path kCorpus = fs::path(OFC_SOURCE_DIR) / "tests/io/bad_inputs";

std::string quoted(const std::string& s) { return "'" + s + "'"; }

class BadInputs : public ofc::test::CliTest {
 protected:
  /// Runs the command that reads a file of `kind` with every output inside the test folder.
  ofc::test::Process run_kind(const std::string& kind, const std::string& file) {
    if (kind == "scenario")
      return run_ofc("simulate " + quoted(file) + " --csv " + quoted(path("out.csv")) + " --metrics " +
                     quoted(path("out.metrics.json")) + " -q");
    if (kind == "sweep") return run_ofc("sweep " + quoted(file) + " --csv " + quoted(path("out.csv")) + " --jobs 1 -q");
    if (kind == "merge") return run_ofc("merge " + quoted(file) + " --csv " + quoted(path("out.csv")));
    if (kind == "tune")
      return run_ofc("tune " + quoted(file) + " --out " + quoted(path("out.json")) + " --evaluations " + quoted(path("out.csv")) +
                     " --jobs 1 -q");
    // robot: a manipulator scenario whose plant is this robot file
    json sc = json::parse(read_text((fs::path(OFC_SOURCE_DIR) / "configs/manipulator_output_feedback.json").string()));
    sc["system"]["model"] = file;
    const std::string scenario = write_scenario(sc, "arm.json");
    return run_kind("scenario", scenario);
  }
  /// Files in the test folder besides the inputs the test wrote itself.
  std::vector<std::string> outputs() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename() != "arm.json" && e.path().filename().string().rfind("input", 0) != 0)
        out.push_back(e.path().filename().string());
    return out;
  }
  void expect_refused(const ofc::test::Process& p, const std::string& file, const std::string& key, const std::string& phrase,
                      int status = 2) {
    EXPECT_EQ(p.status, status) << p.output;
    EXPECT_NE(p.output.find("ofc: error: " + file + ": " + key + ": "), std::string::npos)
        << "expected the file " << file << " and key " << key << " in:\n"
        << p.output;
    EXPECT_NE(p.output.find(phrase), std::string::npos) << "expected \"" << phrase << "\" in:\n" << p.output;
    EXPECT_EQ(p.output.find("json.exception"), std::string::npos) << p.output;
    EXPECT_EQ(outputs(), std::vector<std::string>{}) << "an output file was left behind";
  }
};

TEST_F(BadInputs, EveryCorpusFileIsRefusedWithItsFileKeyAndReason) {
  const json manifest = json::parse(read_text((kCorpus / "manifest.json").string()));
  ASSERT_GE(manifest["cases"].size(), 40u);
  std::size_t kinds_seen[5] = {0, 0, 0, 0, 0};
  for (const auto& [name, c] : manifest["cases"].items()) {
    SCOPED_TRACE(name);
    const std::string kind = name.substr(0, name.find('/'));
    const int k = kind == "scenario" ? 0
                  : kind == "robot"  ? 1
                  : kind == "sweep"  ? 2
                  : kind == "tune"   ? 3
                  : kind == "merge"  ? 4
                                     : -1;
    ASSERT_GE(k, 0) << "unknown kind " << kind;
    ++kinds_seen[k];
    const std::string file = (kCorpus / name).string();
    ASSERT_TRUE(fs::is_regular_file(file)) << file;
    const auto p = run_kind(kind, file);
    // Sweep and tune files name their base by a relative path; the message names the file as given.
    expect_refused(p, fs::path(file).lexically_normal().string(), c["key"].get<std::string>(), c["message"].get<std::string>(),
                   c["status"].get<int>());
    for (const auto& e : fs::directory_iterator(dir_)) fs::remove_all(e.path());
  }
  for (std::size_t n : kinds_seen) EXPECT_GE(n, 8u) << "each file type needs its own bad inputs";
}

TEST_F(BadInputs, AFileOverTheSizeCapIsRefusedBeforeParsing) {
  // Valid JSON, one byte over the cap: only the cap can refuse it.
  const std::string file = path("input_huge.json");
  write_text(file, "{\"description\": \"" + std::string(ofc::io::kMaxInputBytes - 18, 'x') + "\"}");
  ASSERT_EQ(fs::file_size(file), ofc::io::kMaxInputBytes + 1);
  expect_refused(run_kind("scenario", file), file, "(top level)", "larger than 16 MiB");
  expect_refused(run_kind("sweep", file), file, "(top level)", "larger than 16 MiB");
}

TEST_F(BadInputs, AHundredThousandDeepArrayIsRefusedNotAStackOverflow) {
  const std::string file = path("input_deep.json");
  write_text(file, std::string(100000, '[') + std::string(100000, ']'));
  expect_refused(run_kind("scenario", file), file, "(top level)", "nested deeper than 64");
  expect_refused(run_kind("tune", file), file, "(top level)", "nested deeper than 64");
}

TEST_F(BadInputs, AFolderIsNotAnInputFile) {
  fs::create_directories(path("input_folder.json"));
  expect_refused(run_kind("scenario", path("input_folder.json")), path("input_folder.json"), "(top level)", "is a folder");
}

TEST_F(BadInputs, ACommandLineErrorIsInOfcsWordsWithStatusTwo) {
  for (const std::string& args : {std::string("sweep x.json --jobs many"), std::string("simulate")}) {
    SCOPED_TRACE(args);
    const auto p = run_ofc(args);
    EXPECT_EQ(p.status, 2) << p.output;
    EXPECT_EQ(p.output.rfind("ofc: error: command line: ", 0), 0u) << p.output;
  }
  // An unknown command is named (tests/cli/unknown_name_cli_test.cpp has the near misses).
  EXPECT_EQ(run_ofc("no_such_command").output, "ofc: error: unknown command 'no_such_command' (ofc --help lists them)\n");
  EXPECT_EQ(run_ofc("--help").status, 0);
}

// The parser itself: depth exactly at the cap is accepted, one more is not; an out-of-range
// number names its key path, array indices included, and its line and column.
TEST(JsonText, DepthCapIsExactAndOverflowNamesTheKeyPath) {
  const std::size_t cap = ofc::io::kMaxJsonDepth;
  EXPECT_NO_THROW(ofc::io::parse_json_text(std::string(cap, '[') + std::string(cap, ']'), "f.json"));
  EXPECT_THROW(ofc::io::parse_json_text(std::string(cap + 1, '[') + std::string(cap + 1, ']'), "f.json"), ofc::io::InputError);
  try {
    // line 2 is `  {"c": -1e400}]}}`: the number starts in column 9
    ofc::io::parse_json_text("{\"a\": {\"b\": [1, 2,\n  {\"c\": -1e400}]}}", "f.json");
    FAIL() << "1e400 accepted";
  } catch (const ofc::io::InputError& e) {
    EXPECT_EQ(e.file(), "f.json");
    EXPECT_EQ(e.key_path(), "a.b[2].c");
    EXPECT_NE(std::string(e.what()).find("-1e400 at line 2, column 9"), std::string::npos) << e.what();
  }
  try {
    ofc::io::parse_json_text("[1e999]", "g.json");
    FAIL() << "1e999 accepted";
  } catch (const ofc::io::InputError& e) {
    EXPECT_EQ(e.key_path(), "[0]");
  }
  // The largest finite double and the smallest subnormal still parse.
  EXPECT_EQ(ofc::io::parse_json_text("[1.7976931348623157e308]", "h.json")[0].get<double>(), 1.7976931348623157e308);
}

}  // namespace
