#pragma once
/// Software-in-the-loop replay of a design's exported controller (docs/reference/design.md): the
/// harness of the export tests (tests/export/replay.c, embedded in ofc at build time) compiled
/// with the exported C by the host's C compiler ($CC, else `cc`), fed the trace of ofc's own run
/// (t, the measurement y, ofc's command u per sample) and required to reproduce every command
/// within |u_c - u| <= 1e-12 |u| + abs_tolerance (the export tests' 1e-12 for every system type:
/// the double export performs ofc's operations in ofc's order, docs/reference/export.md).
/// Without a C compiler the replay is reported as not run.
#include <string>

namespace ofc::design {

struct SilReplay {
  bool ran = false;     ///< compiled and run
  bool passed = false;  ///< every command within the tolerance
  std::string summary;  ///< the harness's line (rows, max_abs, max_rel, sizeof_real), or why not run
  double abs_tolerance = 0;
};

/// The harness's text (to be written as `replay.c` beside the exported files).
std::string replay_harness();

/// Compiles `dir`/replay.c with `dir`/ofc_controller.c into `dir`/replay and runs it on `trace`.
SilReplay run_sil_replay(const std::string& dir, const std::string& trace, double abs_tolerance);

}  // namespace ofc::design
