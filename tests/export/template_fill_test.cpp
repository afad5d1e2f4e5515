// The export templates (src/export/templates/) and their substitution (src/export/templates.hpp):
// every file is embedded as it is on disk, a placeholder without a value and a value no template
// uses are refused by name. Break tried: fill_one() made to leave an unknown placeholder in place
// (the old substitute() did): MissingValueIsRefusedByName fails.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "export/templates.hpp"

namespace ofc::exporter {
namespace {

std::string template_file_on_disk(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string template_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

TEST(ExportTemplates, EveryFileIsEmbeddedAsItIsOnDisk) {
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(OFC_SOURCE_DIR) + "/src/export/templates")) {
    if (e.path().extension() != ".in") continue;
    EXPECT_EQ(std::string(template_text(e.path().filename().string())), template_file_on_disk(e.path())) << e.path();
    ++files;
  }
  EXPECT_GE(files, 10);
  EXPECT_FALSE(template_error_of([] { (void)template_text("no_such.c.in"); }).empty());
}

TEST(ExportTemplates, FillsEveryPlaceholderOnce) {
  const auto out = fill_texts({{"a.c.in", "int @NAME@ = @N@; /* a@b, @ lone */"}, {"b.h.in", "#define @NAME@_N @N@"}},
                              {{"NAME", "x"}, {"N", "@N@"}});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], "int x = @N@; /* a@b, @ lone */");  // values are not scanned again
  EXPECT_EQ(out[1], "#define x_N @N@");
}

TEST(ExportTemplates, MissingValueIsRefusedByName) {
  const std::string why = template_error_of([] { (void)fill_texts({{"a.c.in", "int @NAME@ = @SIZE@;"}}, {{"NAME", "x"}}); });
  EXPECT_NE(why.find("@SIZE@"), std::string::npos) << why;
  EXPECT_NE(why.find("a.c.in"), std::string::npos) << why;
}

TEST(ExportTemplates, UnusedValueIsRefusedByName) {
  const std::string why = template_error_of([] {
    (void)fill_texts({{"a.c.in", "int @NAME@;"}}, {{"NAME", "x"}, {"STALE", "1"}});
  });
  EXPECT_NE(why.find("@STALE@"), std::string::npos) << why;
}

}  // namespace
}  // namespace ofc::exporter
