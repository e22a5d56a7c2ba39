// The terminal progress line of the long commands (sweep, tune): one place for its look.
#pragma once

#include <string>

namespace fxsmc::cli {

/// "m:ss", or "h:mm:ss" from one hour, of `s` seconds (rounded).
[[nodiscard]] std::string hms(double s);

/// Redraws "\r  [######........] TEXT" on stderr for `done` of `total` (30 cells), and ends the
/// line when done == total. Callers print it only on a terminal.
void print_progress(long done, long total, const std::string& text);

}  // namespace fxsmc::cli
