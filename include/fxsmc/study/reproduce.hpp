/// @file
/// The paper's Section 5, composed once: the three runs (FFSMC, FTSMC, OFSMC) of configs/paper at
/// one t_f, Table 2 (table2.json: ours, ours at other t_f, the paper's printed numbers labelled as
/// the paper's) and the text tables of `fxsmc reproduce`. Used by the CLI and Python
/// (fxsmc.reproduce).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "fxsmc/core/stop.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/run_result.hpp"

namespace fxsmc {

/// The three methods of Section 5, in Table 2's column order (also the file and folder names).
inline constexpr std::array<const char*, 3> kPaperMethods = {"ffsmc", "ftsmc", "ofsmc"};

struct ReproduceSettings {
  std::string config_dir;                 ///< holds ffsmc.toml, ftsmc.toml, ofsmc.toml
  double t_final{10.0};                   ///< s: the paper does not state t_f
  std::vector<double> at{1.0, 2.0, 5.0};  ///< also Table 2 at these t_f (those in (0, t_final])
  std::vector<std::string> sets;          ///< overrides applied to all three configurations
};

/// config_dir/METHOD.toml of method i.
[[nodiscard]] std::string paper_config_path(const ReproduceSettings& s, std::size_t i);

/// s.sets, then simulation.t_final = s.t_final.
[[nodiscard]] std::vector<std::string> reproduce_overrides(const ReproduceSettings& s);

/// The three configurations (throws ConfigError).
[[nodiscard]] std::array<RunConfig, 3> reproduce_configs(const ReproduceSettings& s);

/// Runs the three configurations in order; stops after a run that was interrupted (the
/// remaining outputs stay empty, `interrupted` is set).
struct ReproduceRuns {
  std::array<RunOutput, 3> runs;
  bool interrupted{false};
};
[[nodiscard]] ReproduceRuns run_reproduce(const std::array<RunConfig, 3>& cfgs,
                                          const StopSource* stop = nullptr);

/// table2.json as text (indented by 2); the JSON value is table2_json (fxsmc/study/json.hpp).
[[nodiscard]] std::string table2_json_text(const ReproduceSettings& s,
                                           const std::array<RunConfig, 3>& cfgs,
                                           const std::array<RunOutput, 3>& runs);

/// The text `fxsmc reproduce` prints: Table 2 beside the paper, the convergence times beside the
/// section-5 bullets, chattering and the bounds.
[[nodiscard]] std::string reproduce_text(const ReproduceSettings& s,
                                         const std::array<RunConfig, 3>& cfgs,
                                         const std::array<RunOutput, 3>& runs);

}  // namespace fxsmc
