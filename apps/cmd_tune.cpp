// tune: multi-objective gain tuning with pagmo2 (fxsmc/study/tune.hpp, docs/tuning.md).
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <memory>
#include <string>
#include <thread>

#include "commands.hpp"
#include "data_dir.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/study/tune.hpp"
#include "interrupt.hpp"
#include "plot.hpp"
#include "progress.hpp"

namespace fxsmc::cli {
namespace {

struct TuneArgs {
  std::string spec, out;
  int threads{0};
  bool resume{false}, force{false}, plot{true};
  std::string engine{"simd"};
  std::string simd_cap;
};

int cmd_tune(const TuneArgs& a) {
  const MpiScope mpi;
  reject_folder_as_input(a.spec, "tune spec");
  const TuneSpec spec = load_tune_spec(a.spec);
  check_output_writable(a.out);
  TuneOptions o;
  o.out = a.out;
  o.threads = a.threads > 0 ? a.threads
                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  o.resume = a.resume;
  o.force = a.force;
  o.engine = engine_from_args(a.engine, a.simd_cap);
  const bool tty = isatty(STDERR_FILENO) != 0;
  if (tty) {
    o.progress = [](long done, long total, std::size_t front, double secs) {
      const double per = done > 0 ? secs / static_cast<double>(done) : 0.0;
      print_progress(done, total,
                     fmt::format("generation {}/{}  front {}  ETA {}", done, total, front,
                                 hms(per * static_cast<double>(total - done))));
    };
  }
  SpecEvaluator eval(spec, o.engine, o.threads);
  const TuneSummary s = run_tune(spec, eval, o, &cli_stop());
  if (!s.writer) return s.interrupted ? kExitError : kExitOk;  // rank 0 reports
  if (s.interrupted) {
    const int sig = cli_stop().signal();
    if (tty) fmt::print(stderr, "\n");
    fmt::print(stderr,
               "fxsmc: tune interrupted by {} after generation {} of {}; the checkpoint is {}/"
               "checkpoint.json, the results were not written.\n"
               "  continue with: fxsmc tune {} --out {} --resume\n",
               sig == SIGTERM ? "SIGTERM" : "SIGINT", s.generations_done, spec.generations, a.out,
               a.spec, a.out);
    return exit_interrupted(sig != 0 ? sig : SIGINT);
  }
  fmt::print(
      "tune {}: {} x {} generations, {} evaluations x {} scenarios ({} feasible, {} infeasible, "
      "{} invalid, {} diverged){}; front {} points; {:.2f} s on {}, {}\n",
      a.spec, spec.population, spec.generations, s.evaluations, spec.scenarios.size(), s.feasible,
      s.infeasible, s.invalid, s.diverged, s.resumed ? " (resumed)" : "", s.front, s.seconds,
      s.ranks > 1 ? fmt::format("{} ranks x {} threads", s.ranks, o.threads)
                  : fmt::format("{} thread{}", o.threads, o.threads == 1 ? "" : "s"),
      engine_note(o.engine));
  for (const std::string& f : s.written) fmt::print("  wrote {}\n", f);
  if (s.front == 0) {
    fmt::print(stderr, "fxsmc: warning: no feasible candidate was found (see {}/history.csv)\n",
               a.out);
  }
  if (!a.plot || s.front == 0) return kExitOk;
  const std::string script = data_file("scripts/plot_tune.py");
  const ScriptResult r = run_script(script, {a.out});
  if (!r.started || r.status != 0) {
    fmt::print(stderr,
               "fxsmc: error: the figure could not be drawn ({} {} {}: {}); the tune's files are "
               "complete, draw it later with that command\n",
               r.python, script, a.out,
               r.started ? fmt::format("exit status {}", r.status) : r.error);
    return kExitError;
  }
  fmt::print("  wrote {}/pareto.png, {}/pareto.svg\n", a.out, a.out);
  return kExitOk;
}

}  // namespace

Command add_tune(CLI::App& app) {
  auto a = std::make_shared<TuneArgs>();
  CLI::App* sub = app.add_subcommand(
      "tune", "Multi-objective gain tuning (pagmo2): the Pareto front of a tune spec");
  sub->add_option("spec", a->spec, "Tune spec (TOML), e.g. configs/tune/paper_ffsmc.toml")
      ->required();
  sub->add_option("--out", a->out,
                  "Output folder (pareto.csv, history.csv, tune.json, best/, pareto.png/.svg)")
      ->required();
  sub->add_option("--threads", a->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 4096));
  sub->add_flag("--resume", a->resume, "Continue an interrupted tune from its checkpoint");
  sub->add_flag("--force", a->force, "Start over in --out even if it holds other files or a tune");
  sub->add_flag("!--no-plot", a->plot, "Write the files only, no figure");
  add_engine_options(*sub, a->engine, a->simd_cap);
  return {sub, [a] { return cmd_tune(*a); }};
}

}  // namespace fxsmc::cli
