// SIGINT / SIGTERM for the CLI: the handler only records the signal in the CLI's StopSource
// (async-signal-safe); every command hands cli_stop() to the library, whose long loops poll it and
// stop cleanly, so output is either committed completely or not at all. A second signal of the
// same kind terminates at once (SA_RESETHAND): the previous complete files are still intact
// because every file is renamed into place only when complete (io/output.hpp).
#pragma once

#include "fxsmc/core/stop.hpp"

namespace fxsmc::cli {

/// The process's stop request (set by the handlers below).
[[nodiscard]] StopSource& cli_stop() noexcept;

/// Installs the SIGINT and SIGTERM handlers (idempotent).
void install_interrupt_handlers();

}  // namespace fxsmc::cli
