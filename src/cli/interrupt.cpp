#include "cli/interrupt.hpp"

#include <unistd.h>
#include <csignal>

namespace ofc::cli {

namespace {

std::atomic<bool> g_stop{false};  // lock-free, so safe to set from a signal handler
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int sig) {
  if (g_stop.load()) _exit(128 + sig);  // second signal: the user insists
  g_signal = sig;
  g_stop.store(true);
}

}  // namespace

const std::atomic<bool>& install_interrupt_handlers() {
  static_assert(std::atomic<bool>::is_always_lock_free);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return g_stop;
}

int interrupt_signal() { return g_signal; }
int interrupt_status() { return g_signal ? 128 + g_signal : 0; }

}  // namespace ofc::cli
