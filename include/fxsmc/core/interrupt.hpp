/// @file
/// Cooperative interruption (SIGINT / SIGTERM). The CLI installs the handlers; the handler only
/// records the signal (async-signal-safe); long loops poll interrupt_requested() and stop
/// cleanly, so output is either committed completely or not at all. A second signal of the same
/// kind terminates at once (default action): the previous complete files are still intact
/// because every file is renamed into place only when complete (io/output.hpp).
#pragma once

namespace fxsmc {

/// Installs the SIGINT and SIGTERM handlers (idempotent).
void install_interrupt_handlers();

/// True once SIGINT or SIGTERM arrived (or request_interrupt was called).
[[nodiscard]] bool interrupt_requested() noexcept;

/// The signal number that was received (0 when none).
[[nodiscard]] int interrupt_signal() noexcept;

/// Requests an interruption as if `signo` had arrived (tests; 0 clears the request).
void request_interrupt(int signo) noexcept;

/// "SIGINT" / "SIGTERM" / "signal N".
[[nodiscard]] const char* signal_name(int signo) noexcept;

}  // namespace fxsmc
