/// @file
/// Output files: timeseries.csv, metrics.json, optionally timeseries.mat (and table2.json for
/// reproduce). Every file is written to a temporary name in the same folder and renamed when
/// complete.
#pragma once

#include <array>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fxsmc/core/stop.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/metrics/run_result.hpp"

namespace fxsmc {

/// Writes `content` to `path` atomically (temporary file + rename). Throws std::runtime_error.
void atomic_write(const std::string& path, const std::string& content);

/// The CSV columns, in order.
[[nodiscard]] const std::vector<std::string>& timeseries_columns();

/// A diverged run (status.diverged()) gets one more column, `status`: "ok" on every row and
/// "diverged" on the last row, the first bad sample (always written, whatever the decimation).
[[nodiscard]] std::string timeseries_csv(const std::vector<Signals>& log, int decimation,
                                         bool oracle, const SimStatus& status = {});

/// metrics.json as text (indented by 2): the Table 2 keys at top level, convergence, bounds,
/// chattering, status, run settings. The JSON values themselves are in-tree API
/// (fxsmc/io/json.hpp, not installed: the installed headers name no JSON library).
[[nodiscard]] std::string run_json_text(const RunConfig& cfg, const RunOutput& out);

/// timeseries.mat (MAT v5, libmatio): one double column vector named after each CSV column, the
/// same samples as timeseries.csv (every `decimation`-th); ORACLE_DIAGNOSTIC = 1s when oracle.
void write_timeseries_mat(const std::string& path, const std::vector<Signals>& log, int decimation,
                          bool oracle);
/// The bytes of that file (written through a temporary file), for a FileSet.
[[nodiscard]] std::string timeseries_mat_bytes(const std::vector<Signals>& log, int decimation,
                                               bool oracle);

// ---- Output folders (one policy for every command that writes files; docs/robustness-of-input.md
// "Output folders") ----
//
// A command that writes into --out DIR:
//   1. validates its input (ConfigError -> exit 2, nothing created);
//   2. calls prepare_output_dir(DIR, force) BEFORE the work: DIR must be missing or empty; a
//      non-empty folder (an earlier fxsmc output included) is refused (ConfigError on key "--out",
//      exit 2) unless force, which replaces fxsmc's files there and leaves other files alone. A
//      folder that cannot be created or written is an error (exit 1) before anything runs. It
//      creates nothing (FileSet::commit creates DIR and writes the marker with the files);
//      `sweep` keeps its own folder state (sweep.json) and adds --resume (study/sweep.hpp);
//   3. composes every file in memory, adds them to one FileSet and calls commit(): all files are
//      written to temporary names first and renamed only then, so an interruption leaves either
//      the previous complete files or the new complete set;
//   4. passes its StopSource (core/stop.hpp) to long loops; commit(stop) throws
//      Interrupted if a stop was requested before the renames (main() prints it, exit 128 + signo).

/// Written into every fxsmc output folder; a folder holding it may be overwritten.
inline constexpr const char* kOutputMarker = ".fxsmc-output";

/// The output-folder policy above. Throws ConfigError (refusal) or std::runtime_error (I/O).
void prepare_output_dir(const std::string& dir, bool force);

/// Throws std::runtime_error "DIR: cannot create the output folder: REASON" (or "cannot write
/// into") when DIR, or the nearest existing folder above it, is not writable or is a file.
void check_output_writable(const std::string& dir);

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
  FileSet() = default;
  FileSet(const FileSet&) = delete;
  FileSet& operator=(const FileSet&) = delete;
  /// Removes the temporary files handed over by add_file that were never committed.
  ~FileSet();
  void add(std::string path, std::string content);
  /// A file already written (streamed) to `temporary`, in the folder of `path`: renamed to `path`
  /// with the others; removed if the set is never committed.
  void add_file(std::string path, std::string temporary);
  void commit(const StopSource* stop = nullptr);

 private:
  std::vector<std::pair<std::string, std::string>> files_;
  std::vector<std::pair<std::string, std::string>> written_;  // (path, temporary)
};

/// An engine sink (sim/engine.hpp) streaming timeseries.csv: every `every`-th sample, and the bad
/// last sample of a diverged run whatever `every` is, is formatted and appended to a temporary
/// file next to `path` as the run goes (a buffer of 64 KiB; memory does not grow with the run).
/// The folder of `path` is created at construction; the temporary file (and the folders this
/// sink created, when left empty) is removed unless stage() handed it to a FileSet.
/// A diverged run's file gets the `status` column (one streaming pass over the temporary file).
class CsvStreamSink {
 public:
  CsvStreamSink(std::string path, int every, bool oracle);
  CsvStreamSink(const CsvStreamSink&) = delete;
  CsvStreamSink& operator=(const CsvStreamSink&) = delete;
  ~CsvStreamSink();
  void add(int lane, const std::array<Signals, 1>& s, bool good);
  void end(int lane, const SimStatus& status);
  /// Completes the file and adds it to `files` (which renames it into place on commit).
  void stage(FileSet& files);

 private:
  void flush();
  std::string path_, tmp_;
  std::vector<std::string> created_;  // folders made here, innermost last
  std::FILE* file_{nullptr};
  std::string buf_;
  long every_;
  bool oracle_;
  long k_{0};
  bool diverged_{false};
};

/// An engine sink keeping the rows timeseries.mat holds (every `every`-th sample), column by
/// column: MAT 5 cannot be appended to, so --mat costs 8 bytes per column and kept row in memory
/// (208 B per row; a 2000 s run at h = 1 ms keeps 2e6 rows = 416 MB unless output.every thins it).
class MatColumnsSink {
 public:
  /// every = 0: keeps nothing (no --mat).
  MatColumnsSink(int every, std::size_t reserve_rows);
  void add(int lane, const std::array<Signals, 1>& s, bool good);
  void end(int /*lane*/, const SimStatus& /*status*/) noexcept {}
  /// The bytes of timeseries.mat.
  [[nodiscard]] std::string bytes(bool oracle) const;

 private:
  long every_;
  long k_{0};
  std::vector<Signals> rows_;
};

/// Adds DIR/timeseries.csv, DIR/metrics.json (and DIR/timeseries.mat when cfg.output.mat).
void stage_run(FileSet& files, const std::string& dir, const RunConfig& cfg, const RunOutput& out);

/// Writes DIR/timeseries.csv and DIR/metrics.json (and .mat) together (creating and marking DIR).
void write_run(const std::string& dir, const RunConfig& cfg, const RunOutput& out,
               const StopSource* stop = nullptr);

/// Multi-joint output: DIR/timeseries.csv (t, then every single-joint column with suffix _1, _2,
/// ...), DIR/metrics.json ("joints": one metrics object per joint), and DIR/jointN/ holding
/// timeseries.csv + metrics.json in exactly the single-joint format. Everything is formatted
/// before the first file is written.
void write_multi_run(const std::string& dir, const RunConfig& cfg, const MultiRunOutput& out,
                     const StopSource* stop = nullptr);

/// The single-joint RunOutput of joint i (0-based) of a multi-joint run.
[[nodiscard]] RunOutput joint_output(const MultiRunOutput& out, int i);

}  // namespace fxsmc
