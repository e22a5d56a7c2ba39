/// @file
/// A request to stop, handed into long computations. The library polls no global state: whoever
/// owns the work (the CLI's signal handler, a test, a Python caller) owns a StopSource and passes
/// a pointer to it; nullptr means "never stops".
#pragma once

#include <atomic>

namespace fxsmc {

class StopSource {
 public:
  /// Requests a stop, naming the reason as a signal number (SIGINT, SIGTERM; any non-zero value).
  /// Async-signal-safe: one relaxed store of a lock-free int.
  void request(int signo) noexcept { signo_.store(signo, std::memory_order_relaxed); }
  void reset() noexcept { signo_.store(0, std::memory_order_relaxed); }
  [[nodiscard]] bool requested() const noexcept {
    return signo_.load(std::memory_order_relaxed) != 0;
  }
  [[nodiscard]] int signal() const noexcept { return signo_.load(std::memory_order_relaxed); }

 private:
  std::atomic<int> signo_{0};
  static_assert(std::atomic<int>::is_always_lock_free);
};

/// True when `s` is set and a stop was requested.
[[nodiscard]] inline bool stop_requested(const StopSource* s) noexcept {
  return s != nullptr && s->requested();
}

/// "SIGINT" / "SIGTERM" / "a signal".
[[nodiscard]] const char* signal_name(int signo) noexcept;

}  // namespace fxsmc
