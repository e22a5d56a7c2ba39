// Sub-command registry of the fxsmc CLI. Each command lives in its own apps/cmd_*.cpp, adds its
// options to the CLI11 app and returns the function that runs it. main() owns error handling.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fxsmc/study/batch.hpp"
#include "fxsmc/study/sweep.hpp"

namespace fxsmc::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;  ///< runtime / I/O error
/// Configuration or command line breaks a rule; also a sweep / settle study with invalid runs
/// (unless --allow-invalid): their configurations break a rule.
inline constexpr int kExitBadInput = 2;
/// A run stopped before t_final: it diverged, or its g broke eq. (8) (g-failure). Its partial,
/// marked output is kept (metrics.json "status" says which). Studies (sweep, settle, tune) keep
/// such runs as rows marked partial and do not exit with it.
inline constexpr int kExitStopped = 3;
/// `fxsmc check`: a stated bound (Assumptions 1-2) is violated along the run.
inline constexpr int kExitBoundViolated = 4;
/// Interrupted by SIGINT / SIGTERM (nothing new written): 128 + signal number, as shells do.
[[nodiscard]] inline int exit_interrupted(int signo) { return 128 + signo; }

/// Lists invalid runs of a study on stderr: the first few (label, reason), then "... and N more".
/// Returns kExitBadInput unless `allow` (--allow-invalid), then kExitOk; kExitOk when none.
int report_invalid_runs(const std::string& study, long invalid, long total,
                        const std::vector<std::pair<std::string, std::string>>& first,
                        const std::string& where, bool allow);

/// ConfigError `(file) = "PATH" is a folder, not a WHAT` when `path` is a folder (an ifstream would
/// open it and read nothing).
void reject_folder_as_input(const std::string& path, const std::string& what);

/// `--engine scalar|simd` and `--simd-cap scalar|sse2|avx2|avx512` of the batched studies.
void add_engine_options(CLI::App& sub, std::string& engine, std::string& simd_cap);
/// The engine the options select; applies the cap (study/batch.hpp set_simd_cap).
[[nodiscard]] EngineKind engine_from_args(const std::string& engine, const std::string& simd_cap);
/// "engine simd (avx2, 4 lanes)" / "engine scalar": what ran, for the command's summary line.
[[nodiscard]] std::string engine_note(EngineKind e);

/// MPI for the command's lifetime when launched by mpirun (sweep, tune; study/sweep.hpp).
struct MpiScope {
  MpiScope() { (void)init_mpi_if_launched(nullptr, nullptr); }
  ~MpiScope() { finalize_mpi(); }
  MpiScope(const MpiScope&) = delete;
  MpiScope& operator=(const MpiScope&) = delete;
  MpiScope(MpiScope&&) = delete;
  MpiScope& operator=(MpiScope&&) = delete;
};

struct Command {
  CLI::App* sub{nullptr};
  std::function<int()> run;
};

/// Every command, in `fxsmc --help` order: X(name) for apps/cmd_*.cpp's `add_name`, which
/// registers the subcommand and returns its Command. Adding a command: its file and its X here.
// clang-format off
#define FXSMC_COMMANDS(X)                                                                  \
  X(simulate) X(reproduce) X(bounds) X(validate) X(plot) X(report) X(sweep) X(settle)      \
  X(tune) X(export) X(config_reference) X(check) X(version)
// clang-format on
#define FXSMC_DECLARE_COMMAND(name) Command add_##name(CLI::App& app);
FXSMC_COMMANDS(FXSMC_DECLARE_COMMAND)
#undef FXSMC_DECLARE_COMMAND
/// `fxsmc --version` / `fxsmc version`: version, build type, features compiled in, compiler.
int run_version();

}  // namespace fxsmc::cli
