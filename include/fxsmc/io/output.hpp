/// @file
/// Output files: timeseries.csv, metrics.json, optionally timeseries.mat (and table2.json for reproduce). Every file is
/// written to a temporary name in the same folder and renamed when complete.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fxsmc/io/config.hpp"
#include "fxsmc/sim/run.hpp"

namespace fxsmc {

/// Writes `content` to `path` atomically (temporary file + rename). Throws std::runtime_error.
void atomic_write(const std::string& path, const std::string& content);

/// The CSV columns, in order.
[[nodiscard]] const std::vector<std::string>& timeseries_columns();

[[nodiscard]] std::string timeseries_csv(const std::vector<Signals>& log, int decimation, bool oracle);

[[nodiscard]] nlohmann::json metrics_json(const Metrics& m);
[[nodiscard]] nlohmann::json bounds_json(const Bounds& b);

/// metrics.json: the Table 2 keys at top level, convergence, bounds, chattering, status, run settings.
[[nodiscard]] nlohmann::json run_json(const RunConfig& cfg, const RunOutput& out);

/// timeseries.mat (MAT v5, libmatio): one double column vector named after each CSV column, the
/// same samples as timeseries.csv (every `decimation`-th); ORACLE_DIAGNOSTIC = 1s when oracle.
void write_timeseries_mat(const std::string& path, const std::vector<Signals>& log, int decimation, bool oracle);

/// Writes DIR/timeseries.csv and DIR/metrics.json (creating DIR), and DIR/timeseries.mat when
/// cfg.output.mat is set.
void write_run(const std::string& dir, const RunConfig& cfg, const RunOutput& out);

/// Multi-joint output: DIR/timeseries.csv (t, then every single-joint column with suffix _1, _2,
/// ...), DIR/metrics.json ("joints": one metrics object per joint), and DIR/jointN/ holding
/// timeseries.csv + metrics.json in exactly the single-joint format. Everything is formatted
/// before the first file is written.
void write_multi_run(const std::string& dir, const RunConfig& cfg, const MultiRunOutput& out);

/// The single-joint RunOutput of joint i (0-based) of a multi-joint run.
[[nodiscard]] RunOutput joint_output(const MultiRunOutput& out, int i);

}  // namespace fxsmc
