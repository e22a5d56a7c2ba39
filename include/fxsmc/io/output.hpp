/// @file
/// Output files: timeseries.csv, metrics.json (and table2.json for reproduce). Every file is
/// written to a temporary name in the same folder and renamed when complete.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fxsmc/io/config.hpp"
#include "fxsmc/sim/run.hpp"

namespace fxsmc {

/// Writes `content` to `path` atomically (temporary file + rename). Throws std::runtime_error.
void atomic_write(const std::string& path, const std::string& content);

/// The CSV columns, in order.
[[nodiscard]] const std::vector<std::string>& timeseries_columns();

/// A diverged run (status.diverged()) gets one more column, `status`: "ok" on every row and
/// "diverged" on the last row, the first bad sample (always written, whatever the decimation).
[[nodiscard]] std::string timeseries_csv(const std::vector<Signals>& log, int decimation, bool oracle,
                                         const SimStatus& status = {});

[[nodiscard]] nlohmann::json metrics_json(const Metrics& m);
[[nodiscard]] nlohmann::json bounds_json(const Bounds& b);

/// metrics.json: the Table 2 keys at top level, convergence, bounds, chattering, status, run settings.
[[nodiscard]] nlohmann::json run_json(const RunConfig& cfg, const RunOutput& out);

// ---- Output folders (policy shared by every command that writes files) ----
//
// A command that writes into --out DIR:
//   1. validates its input (ConfigError -> exit 2, nothing created);
//   2. calls prepare_output_dir(DIR, force) BEFORE the work: it refuses (ConfigError on key
//      "--out", exit 2) a non-empty folder without the marker file unless force, else creates DIR
//      and writes the marker;
//   3. composes every file in memory, adds them to one FileSet and calls commit(): all files are
//      written to temporary names first and renamed only then, so an interruption leaves either
//      the previous complete files or the new complete set;
//   4. polls interrupt_requested() (core/interrupt.hpp) in long loops; commit() throws
//      Interrupted if a signal came before the renames (main() prints it, exit 128 + signo).

/// Written into every fxsmc output folder; a folder holding it may be overwritten.
inline constexpr const char* kOutputMarker = ".fxsmc-output";

/// The output-folder policy above. Throws ConfigError (refusal) or std::runtime_error (I/O).
void prepare_output_dir(const std::string& dir, bool force);

/// Writes the marker into an existing folder (idempotent).
void mark_output_dir(const std::string& dir);

/// True when `dir` holds the marker file.
[[nodiscard]] bool is_fxsmc_output_dir(const std::string& dir);

/// Thrown by FileSet::commit when SIGINT/SIGTERM arrived before anything was renamed.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signo);
  [[nodiscard]] int signal() const noexcept { return signo_; }

 private:
  int signo_;
};

/// A set of files committed together: every file is written to a temporary name, then (unless an
/// interruption was requested) all are renamed into place. Parent folders are created and marked.
class FileSet {
 public:
  void add(std::string path, std::string content);
  void commit();

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

/// Adds DIR/timeseries.csv and DIR/metrics.json to `files`.
void stage_run(FileSet& files, const std::string& dir, const RunConfig& cfg, const RunOutput& out);

/// Writes DIR/timeseries.csv and DIR/metrics.json together (creating and marking DIR).
void write_run(const std::string& dir, const RunConfig& cfg, const RunOutput& out);

}  // namespace fxsmc
