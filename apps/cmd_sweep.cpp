// sweep: many runs from a TOML spec (fxsmc/study/sweep.hpp), threads and optional MPI, resumable.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/study/sweep.hpp"
#include "interrupt.hpp"
#include "progress.hpp"

namespace fxsmc::cli {
namespace {

struct SweepArgs {
  std::string spec, out;
  int threads{0};
  bool resume{false}, force{false}, allow_invalid{false};
  std::string engine{"simd"};
  std::string simd_cap;
};

int cmd_sweep(const SweepArgs& a) {
  const MpiScope mpi;
  reject_folder_as_input(a.spec, "sweep spec");
  const SweepSpec spec = load_sweep_spec(a.spec);
  const EngineKind engine = engine_from_args(a.engine, a.simd_cap);  // before anything is written
  check_output_writable(a.out);  // io/output.hpp: before any run, not after the sweep
  SweepOptions o;
  o.out = a.out;
  o.threads = a.threads > 0 ? a.threads
                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  o.resume = a.resume;
  o.force = a.force;
  o.engine = engine;
  const bool tty = isatty(STDERR_FILENO) != 0;
  long first_done = -1;
  if (tty) {
    o.progress = [&first_done](long done, long total, double secs) {
      if (first_done < 0) first_done = done;
      const double rate = secs > 0 ? static_cast<double>(done - first_done) / secs : 0.0;
      const double frac = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
      const std::string eta = rate > 0 ? hms(static_cast<double>(total - done) / rate) : "?";
      print_progress(done, total,
                     fmt::format("{}/{} {:5.1f}%  {:.1f} runs/s  ETA {}", done, total, 100.0 * frac,
                                 rate, eta));
    };
  }
  // SIGINT/SIGTERM: finish the batch in flight, keep its rows, exit non-zero. A second signal
  // kills at once; even then the partial file holds only whole rows.
  const SweepSummary s = run_sweep(spec, o, &cli_stop());
  if (!s.writer) return s.interrupted ? kExitError : kExitOk;
  if (tty && s.interrupted) fmt::print(stderr, "\n");
  const std::string where = s.ranks > 1
                                ? fmt::format("{} ranks x {} threads", s.ranks, o.threads)
                                : fmt::format("{} thread{}", o.threads, o.threads == 1 ? "" : "s");
  const std::string ran = where + ", " + engine_note(o.engine);
  const double rate = s.seconds > 0 ? static_cast<double>(s.computed) / s.seconds : 0.0;
  if (s.interrupted) {
    const int sig = cli_stop().signal();
    fmt::print(stderr,
               "fxsmc: sweep interrupted by {} after {} of {} runs ({} found done before, {} now); "
               "the finished "
               "rows are in {}/results.partial.csv, results.csv was not written.\n"
               "  continue with: fxsmc sweep {} --out {} --resume\n",
               sig == SIGTERM ? "SIGTERM" : "SIGINT", s.done_before + s.computed, s.total,
               s.done_before, s.computed, a.out, a.spec, a.out);
    return 128 + (sig != 0 ? sig : SIGINT);
  }
  fmt::print(
      "sweep {}: {} runs ({} ok, {} diverged, {}{} invalid); {} computed now{} in {:.2f} s on {} "
      "({:.1f} runs/s)\n  wrote {}/results.csv\n",
      a.spec, s.total, s.ok, s.diverged,
      s.g_failure > 0 ? fmt::format("{} g-failure (eq. 8), ", s.g_failure) : "", s.invalid,
      s.computed, s.done_before > 0 ? fmt::format(", {} resumed", s.done_before) : "", s.seconds,
      ran, rate, a.out);
  std::vector<std::pair<std::string, std::string>> first;
  for (const auto& [i, why] : s.invalid_runs) first.emplace_back(fmt::format("run {}", i), why);
  return report_invalid_runs("sweep", s.invalid, s.total, first,
                             fmt::format("{}/results.csv", a.out), a.allow_invalid);
}

}  // namespace

void reject_folder_as_input(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) return;
  Validator v;
  v.fail("(file)", "\"" + path + "\"",
         fmt::format("is a folder, not a {} (name the .toml file)", what));
  v.throw_if_any();
}

int report_invalid_runs(const std::string& study, long invalid, long total,
                        const std::vector<std::pair<std::string, std::string>>& first,
                        const std::string& where, bool allow) {
  if (invalid == 0) return kExitOk;
  fmt::print(stderr,
             "fxsmc: {}: {} of {} runs are invalid (their configuration breaks a rule; {} has "
             "every row, the reason in its status column){}\n",
             allow ? "warning" : "error", invalid, total, where,
             allow ? "; accepted because of --allow-invalid" : "");
  for (const auto& [label, why] : first) {
    std::string one = why;
    std::replace(one.begin(), one.end(), '\n', ' ');
    fmt::print(stderr, "  {}: {}\n", label, one);
  }
  const long rest = invalid - static_cast<long>(first.size());
  if (rest > 0) fmt::print(stderr, "  ... and {} more\n", rest);
  if (allow) return kExitOk;
  fmt::print(stderr,
             "fxsmc: the {} exits with status {}; pass --allow-invalid to accept invalid runs\n",
             study, kExitBadInput);
  return kExitBadInput;
}

namespace {
/// The names of enum E, for CLI::IsMember (core/enum_names.hpp).
template <class E>
std::vector<std::string> choice_list() {
  const auto c = enum_choices<E>();
  return {c.begin(), c.end()};
}
}  // namespace

void add_engine_options(CLI::App& sub, std::string& engine, std::string& simd_cap) {
  sub.add_option("--engine", engine,
                 "simd: batches of runs in SIMD lanes (default); scalar: one run at a time")
      ->check(CLI::IsMember(choice_list<EngineKind>()));
  sub.add_option("--simd-cap", simd_cap,
                 "Widest instruction set the simd engine may use (default: the CPU's widest; "
                 "also FXSMC_SIMD_CAP)")
      ->check(CLI::IsMember(choice_list<SimdLevel>()));
}

EngineKind engine_from_args(const std::string& engine, const std::string& simd_cap) {
  EngineKind e = EngineKind::kSimd;
  (void)parse_enum(std::string_view(engine), e);  // checked by CLI::IsMember
  SimdLevel cap{};
  if (!simd_cap.empty() && parse_enum(std::string_view(simd_cap), cap)) set_simd_cap(cap);
  if (e == EngineKind::kSimd) (void)simd_level();  // a bad FXSMC_SIMD_CAP fails here, alone
  return e;
}

std::string engine_note(EngineKind e) {
  if (e == EngineKind::kScalar) return "engine scalar";
  const SimdLevel l = simd_level();
  return fmt::format("engine simd ({}, {} lane{})", to_string(l), simd_width(l),
                     simd_width(l) == 1 ? "" : "s");
}

Command add_sweep(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* sub =
      app.add_subcommand("sweep", "Run a sweep spec (grid / random initial conditions and keys)");
  sub->add_option("spec", a->spec, "Sweep spec (TOML), e.g. configs/sweeps/paper_ic.toml")
      ->required();
  sub->add_option("--out", a->out, "Output folder (results.csv, sweep.json)")->required();
  sub->add_option("--threads", a->threads, "Worker threads per process (default: all cores)")
      ->check(CLI::Range(1, 4096));
  sub->add_flag("--resume", a->resume,
                "Continue an interrupted sweep in --out (skips finished runs)");
  sub->add_flag("--force", a->force, "Start over in --out even if it holds other files or a sweep");
  sub->add_flag("--allow-invalid", a->allow_invalid,
                "Exit 0 even if some runs are invalid (they are still listed on stderr)");
  add_engine_options(*sub, a->engine, a->simd_cap);
  return {sub, [a] { return cmd_sweep(*a); }};
}

}  // namespace fxsmc::cli
