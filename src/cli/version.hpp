#pragma once
/// Which ofc wrote a result: the CMake project version and, when built from a git checkout, the
/// revision. Defined in one generated translation unit (cmake/version_stamp.cmake rewrites it on
/// a build only when the revision changed), so a new commit relinks ofc without recompiling it.
#include <string>

namespace ofc {

/// The project version, e.g. "0.1.0" (CMakeLists.txt `project(ofc VERSION ...)`).
std::string version_number();
/// The short git revision, "4218ec8", with "-dirty" when the checkout had uncommitted changes at
/// build time; empty when not built from a git checkout (a tarball).
std::string version_revision();
/// "0.1.0 (git 4218ec8)", or "0.1.0" without a revision: what `ofc --version` prints after "ofc "
/// and what every result file records (metrics and check JSON "ofc_version", sweep first line,
/// tune files).
std::string version_string();

}  // namespace ofc
