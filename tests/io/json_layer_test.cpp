// The JSON layer (io/json_reader.*) alone, on every input the project has and on seeded
// mutations of them: parse_json_text and every JsonNode accessor either succeed or throw
// io::InputError naming the file, whatever the bytes. Besides the ordinary suite, CI compiles
// this file with src/io/json_reader.cpp under ASan + UBSan (target ofc_json_sanitized_tests,
// scripts/test.sh): the layer every untrusted byte passes through, checked by the sanitizers on
// each CI run at the cost of two translation units (the whole suite under them is
// scripts/sanitize.sh).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/json_reader.hpp"

namespace ofc::io {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Every accessor on every node; each must return or throw InputError (anything else escapes
/// and fails the test).
long walk(const json& j, const std::string& file, const std::string& path, int depth) {
  long nodes = 1;
  const JsonNode n(j, file, path);
  auto attempt = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(e.file()), std::string::npos);
    }
  };
  attempt([&] { (void)n.number(); });
  attempt([&] { (void)n.positive(); });
  attempt([&] { (void)n.non_negative(); });
  attempt([&] { (void)n.integer(); });
  attempt([&] { (void)n.boolean(); });
  attempt([&] { (void)n.string(); });
  attempt([&] { (void)n.one_of({"a", "b"}); });
  attempt([&] { (void)n.numbers(); });
  attempt([&] { (void)n.numbers(3); });
  attempt([&] { (void)n.vector3(); });
  attempt([&] { (void)n.matrix3(); });
  attempt([&] { (void)n.size(); });
  attempt([&] { (void)n["name"]; });
  attempt([&] { (void)n[std::size_t{0}]; });
  attempt([&] { n.only_keys({"name", "system"}); });
  if (depth > 80) return nodes;  // the parser caps nesting at 64
  if (j.is_object())
    for (const auto& [k, v] : j.items()) nodes += walk(v, file, path + "." + k, depth + 1);
  if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i) nodes += walk(j[i], file, path + "[" + std::to_string(i) + "]", depth + 1);
  return nodes;
}

/// Parse `text`; on success walk the document. Returns whether it parsed.
bool exercise(const std::string& text, const std::string& file) {
  json doc;
  try {
    doc = parse_json_text(text, file);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    return false;
  }
  try {
    (void)parse_ordered_json_text(text, file);
  } catch (const InputError&) {
    ADD_FAILURE() << file << ": the ordered parse refused what the plain one accepted";
  }
  walk(doc, file, "", 0);
  return true;
}

std::vector<fs::path> inputs() {
  std::vector<fs::path> out;
  const fs::path src(OFC_SOURCE_DIR);
  for (const fs::path& dir : {src / "configs", src / "configs" / "robots"})
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path());
  for (const auto& e : fs::recursive_directory_iterator(src / "tests" / "io" / "bad_inputs"))
    if (e.is_regular_file()) out.push_back(e.path());
  return out;
}

TEST(JsonLayer, EveryProjectInputParsesOrIsAnInputError) {
  const auto files = inputs();
  ASSERT_GT(files.size(), 40u);
  long parsed = 0;
  for (const auto& f : files) parsed += exercise(slurp(f), f.string());
  EXPECT_GT(parsed, 20);  // the configs and the well-formed bad inputs reach the accessors
}

TEST(JsonLayer, SeededMutationsOfTheConfigsAreInputErrorsOrDocuments) {
  // Byte flips, insertions of JSON punctuation and truncations of every config (mt19937_64,
  // seeded: the same mutants on every run).
  std::mt19937_64 rng(20261215);
  const std::string punct = "{}[]\",:0123456789eE+-.\\ntfu\x00\xff";
  long refused = 0, accepted = 0;
  for (const auto& f : inputs()) {
    if (f.string().find("bad_inputs") != std::string::npos) continue;
    const std::string text = slurp(f);
    if (text.empty() || text.size() > 200000) continue;
    for (int k = 0; k < 60; ++k) {
      std::string m = text;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        const std::size_t at = rng() % m.size();
        switch (rng() % 3) {
          case 0:
            m[at] = punct[rng() % punct.size()];
            break;
          case 1:
            m.insert(at, 1, punct[rng() % punct.size()]);
            break;
          default:
            m.resize(at + 1);
            break;
        }
      }
      (exercise(m, f.string()) ? accepted : refused) += 1;
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(accepted, 0);
}

TEST(JsonLayer, DeepAndHugeInputsAreRefusedBeforeABigTreeIsBuilt) {
  const std::string deep_array = std::string(200000, '[') + std::string(200000, ']');
  EXPECT_THROW(parse_json_text(deep_array, "deep.json"), InputError);
  std::string deep_object;
  for (int i = 0; i < 50000; ++i) deep_object += "{\"a\":";
  deep_object += "1" + std::string(50000, '}');
  EXPECT_THROW(parse_json_text(deep_object, "deep_object.json"), InputError);
  const std::string at_cap = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(parse_json_text(at_cap, "cap.json"));
  const std::string over_cap = "[" + at_cap + "]";
  EXPECT_THROW(parse_json_text(over_cap, "over.json"), InputError);
  const std::string huge = "[" + std::string(kMaxInputBytes, ' ') + "]";
  EXPECT_THROW(parse_json_text(huge, "huge.json"), InputError);
}

}  // namespace
}  // namespace ofc::io
