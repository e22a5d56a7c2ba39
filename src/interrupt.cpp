#include "fxsmc/core/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace fxsmc {
namespace {

std::atomic<int> g_signal{0};  // lock-free int: safe to store from a signal handler
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int signo) {
  g_signal.store(signo, std::memory_order_relaxed);
  // The next signal of this kind ends the process at once (the user insists).
  std::signal(signo, SIG_DFL);
}

}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupt_requested() noexcept { return g_signal.load(std::memory_order_relaxed) != 0; }

int interrupt_signal() noexcept { return g_signal.load(std::memory_order_relaxed); }

void request_interrupt(int signo) noexcept { g_signal.store(signo, std::memory_order_relaxed); }

const char* signal_name(int signo) noexcept {
  switch (signo) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

}  // namespace fxsmc
