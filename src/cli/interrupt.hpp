#pragma once
/// SIGINT / SIGTERM for long commands (sweep, tune): the first signal asks the command to stop
/// cleanly (start nothing new, flush, say how to resume, exit 130 / 143); a second one ends the
/// process at once. The flag is the one piece of process-wide state, as signals are.
#include <atomic>

namespace ofc::cli {

/// Installs the handlers (idempotent) and returns the flag they set.
const std::atomic<bool>& install_interrupt_handlers();
/// The signal that set the flag (SIGINT, SIGTERM), 0 if none.
int interrupt_signal();
/// The exit status for that signal: 128 + signal number (130, 143).
int interrupt_status();

}  // namespace ofc::cli
