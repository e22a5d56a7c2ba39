/// @file
/// The JSON values of the study layer's outputs (table2.json, check.json), for the code in this
/// repository; not installed (see fxsmc/io/json.hpp).
#pragma once

#include <nlohmann/json.hpp>

#include "fxsmc/io/json.hpp"
#include "fxsmc/study/check.hpp"
#include "fxsmc/study/reproduce.hpp"

namespace fxsmc {

/// table2.json: per method metrics.json's indexes, t_final, derivatives, by_t_final (the same
/// indexes of each run integrated up to each t_f of s.at) and paper_as_printed.
[[nodiscard]] nlohmann::json table2_json(const ReproduceSettings& s,
                                         const std::array<RunConfig, 3>& cfgs,
                                         const std::array<RunOutput, 3>& runs);

/// check.json: the same numbers as the text report (a non-finite ratio is null).
[[nodiscard]] nlohmann::json check_json(const RunConfig& cfg, const CheckReport& r);

}  // namespace fxsmc
