// A command line with a name ofc does not know, through the binary: the unknown subcommand or
// option is named, exit 2, and a typo (one edit away from a known name) is answered with that
// name. The expected suggestion is the name the test itself misspelt, not one read from ofc.
// The command names are those of docs/cli.md.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/run_ofc.hpp"

namespace ofc::cli {
namespace {

using test::run_ofc;

const std::vector<std::string> commands{"simulate", "check", "sweep", "merge", "tune", "region", "margins", "export"};

TEST(UnknownNameCli, AnUnknownCommandIsNamedWithExitTwo) {
  const auto p = run_ofc("deploy x.json");  // `export` exists since issue 19
  EXPECT_EQ(p.status, 2);
  EXPECT_EQ(p.output, "ofc: error: unknown command 'deploy' (ofc --help lists them)\n");
}

TEST(UnknownNameCli, EachCommandMisspeltOnceIsSuggested) {
  for (const std::string& name : commands) {
    std::string dropped = name.substr(0, name.size() - 1);  // the last letter missing
    std::string swapped = name;                             // two neighbours swapped
    std::swap(swapped[1], swapped[2]);
    std::string replaced = name;  // one letter wrong ('x' is in no command name)
    replaced[name.size() / 2] = 'x';
    for (const std::string& typo : {dropped, swapped, replaced}) {
      const auto p = run_ofc(typo + " x.json");
      EXPECT_EQ(p.status, 2) << typo;
      EXPECT_EQ(p.output, "ofc: error: unknown command '" + typo + "' (did you mean '" + name + "'? ofc --help lists them)\n");
    }
  }
}

TEST(UnknownNameCli, AnUnknownOptionIsNamedWithItsCommandAndTheNearestOption) {
  struct Case {
    std::string args, option, command, meant;
  };
  // Each a real option of its command (docs/cli.md) misspelt once, or no option at all.
  const std::vector<Case> cases{{"simulate x.json --cvs out.csv", "--cvs", "simulate", "--csv"},
                                {"margins x.json --seed 3", "--seed", "margins", "--seeds"},
                                {"region x.json --jbos=2", "--jbos", "region", "--jobs"},
                                {"sweep x.json --resum", "--resum", "sweep", "--resume"},
                                {"simulate x.json --frobnicate", "--frobnicate", "simulate", ""},
                                {"--verison", "--verison", "", "--version"}};
  for (const auto& c : cases) {
    const auto p = run_ofc(c.args);
    EXPECT_EQ(p.status, 2) << c.args;
    const std::string cmd = c.command.empty() ? "ofc" : "ofc " + c.command;
    EXPECT_EQ(p.output, "ofc: error: unknown option '" + c.option + "' of '" + cmd + "' (" +
                            (c.meant.empty() ? "" : "did you mean '" + c.meant + "'? ") + cmd + " --help lists them)\n")
        << c.args;
  }
}

}  // namespace
}  // namespace ofc::cli
