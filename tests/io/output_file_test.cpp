// Result files are replaced atomically (README, *Commands*): the previous file or the complete new
// one, never a partial file and never a temporary file left in the folder.
#include "io/output_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "support/run_ofc.hpp"

namespace ofc::io {
namespace {

namespace fs = std::filesystem;

using OutputFile = test::CliTest;  // only for its fresh temporary folder

std::vector<std::string> folder_entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST_F(OutputFile, ReplacesTheFileAndLeavesNothingElse) {
  const std::string target = path("r.csv");
  test::write_text(target, "previous\n");
  write_atomically(target, [](std::ostream& o) { o << "new content\n"; });
  EXPECT_EQ(test::read_text(target), "new content\n");
  EXPECT_EQ(folder_entries(dir_), std::vector<std::string>{"r.csv"});
  // Missing parent folders are created (the default results/ folder).
  write_atomically(path("a/b/c.json"), [](std::ostream& o) { o << "{}"; });
  EXPECT_EQ(test::read_text(path("a/b/c.json")), "{}");
  EXPECT_EQ(folder_entries(dir_ / "a" / "b"), std::vector<std::string>{"c.json"});
}

TEST_F(OutputFile, WriterThatFailsHalfWayLeavesThePreviousFileAndNoTemporary) {
  // The writer has already written part of the new content when it throws (as a run that fails
  // while its rows are being formatted would): its exception reaches the caller unchanged, the
  // previous file is byte for byte what it was, and the temporary file is gone.
  const std::string target = path("r.csv");
  test::write_text(target, "previous\n");
  struct WriterFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  EXPECT_THROW(write_atomically(target,
                                [](std::ostream& o) {
                                  for (int k = 0; k < 10000; ++k) o << "row " << k << ",1,2,3\n";  // > one buffer
                                  throw WriterFailure("formatting failed");
                                }),
               WriterFailure);
  EXPECT_EQ(test::read_text(target), "previous\n");
  EXPECT_EQ(folder_entries(dir_), std::vector<std::string>{"r.csv"});
}

TEST_F(OutputFile, UnwritableTargetsAreOutputErrorsNamingTheFile) {
  // A folder where the file should be, and a parent that is a regular file: both are refused
  // with the path in the message, before anything is written, and nothing is left behind.
  fs::create_directories(path("taken"));
  test::write_text(path("plain"), "x");
  for (const std::string& target : {path("taken"), path("plain/r.csv"), path("plain/sub/r.csv")}) {
    SCOPED_TRACE(target);
    EXPECT_THROW(check_writable(target), OutputError);
    try {
      write_atomically(target, [](std::ostream& o) { o << "data"; });
      ADD_FAILURE() << "no error";
    } catch (const OutputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(target + ": ", 0), 0u) << e.what();
    }
  }
  EXPECT_EQ(folder_entries(dir_), (std::vector<std::string>{"plain", "taken"}));
  EXPECT_TRUE(fs::is_empty(path("taken")));
  EXPECT_EQ(test::read_text(path("plain")), "x");
  EXPECT_NO_THROW(check_writable(path("new/folder/r.csv")));  // will be created
  EXPECT_FALSE(fs::exists(path("new")));                      // check_writable has no side effects
}

}  // namespace
}  // namespace ofc::io
