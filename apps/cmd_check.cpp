// check: does the run of a configuration respect the bounds it states (eta, delta1, delta2)?
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/study/check.hpp"
#include "fxsmc/study/json.hpp"
#include "fxsmc/study/run.hpp"
#include "interrupt.hpp"

namespace fxsmc::cli {
Command add_check(CLI::App& app) {
  auto config = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "check",
      "Run a configuration and report where its stated bounds eta, delta1, delta2 "
      "(Assumptions 1-2) were violated (a diagnostic that reads the true state)");
  sub->add_option("config", *config, "TOML configuration")->required();
  sub->add_option("--set", *sets,
                  "Override a key: --set simulation.t_final=20 (TOML value syntax)");
  sub->add_option("--out", *out, "Also write check.json into this folder");
  sub->add_flag("--force", *force,
                "Write into a non-empty folder that is not an fxsmc output folder");
  return {sub, [config, sets, out, force] {
            const RunConfig cfg = load_config(*config, *sets);
            if (!out->empty()) prepare_output_dir(*out, *force);
            const CheckReport r = check_assumptions(cfg, &cli_stop());
            if (r.status.interrupted()) throw Interrupted(cli_stop().signal());
            if (!out->empty()) {
              FileSet files;
              files.add(*out + "/check.json", check_json(cfg, r).dump(2) + "\n");
              files.commit(&cli_stop());
            }
            fmt::print("{}", format_check(cfg, r));
            if (!out->empty()) fmt::print("  wrote {}/check.json\n", *out);
            std::string bad;
            std::size_t n_bad = 0;
            for (const BoundCheck& c : r.checks) {
              if (!c.violated()) continue;
              bad += (n_bad++ == 0 ? "" : ", ") +
                     (is_multi_joint(cfg) ? fmt::format("joint {} {}", c.joint, c.name) : c.name);
            }
            if (!r.status.ok()) {
              std::cerr << fmt::format(
                  "fxsmc: check: {}; only the samples before it were checked\n",
                  stop_message(cfg, r.status));
            }
            if (n_bad > 0) {
              std::cerr << fmt::format(
                  "fxsmc: check: {} of {} stated bounds violated along the run: {}\n", n_bad,
                  r.checks.size(), bad);
              return kExitBoundViolated;
            }
            if (!r.status.ok()) return kExitStopped;
            return kExitOk;
          }};
}

}  // namespace fxsmc::cli
