#pragma once
/// A file of this checkout (configs/, tests/data/, ...) by its path relative to the source tree.
#include <string>

namespace ofc::test {

inline std::string source_file(const std::string& rel) { return std::string(OFC_SOURCE_DIR) + "/" + rel; }

}  // namespace ofc::test
