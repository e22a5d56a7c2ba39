// fxsmc command-line tool: parse -> validate -> run -> write (Drake's DoMain pattern: every error
// is caught here, printed as one line per problem, and mapped to an exit code, see commands.hpp).
#include <fmt/format.h>

#include <cstdio>
#include <iostream>
#include <vector>

#include "commands.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/io/output.hpp"
#include "interrupt.hpp"

namespace {
int run_main(int argc, char** argv) {
  using namespace fxsmc::cli;
  CLI::App app{"fxsmc: fixed-time sliding-mode observer-based control (FFSMC / FTSMC / OFSMC)"};
  app.require_subcommand(1);
  const std::vector<Command> commands = {
      add_simulate(app), add_reproduce(app), add_bounds(app),
      add_validate(app), add_plot(app),      add_report(app),
      add_sweep(app),    add_settle(app),    add_config_reference(app),
      add_check(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  fxsmc::cli::install_interrupt_handlers();  // SIGINT/SIGTERM: stop cleanly, commit nothing new
  try {
    for (const Command& c : commands) {
      if (*c.sub) return c.run();
    }
  } catch (const fxsmc::Interrupted& e) {
    std::cerr << "fxsmc: " << e.what()
              << "; no new output was written (the output folder keeps its previous complete "
                 "files, if any)\n";
    return exit_interrupted(e.signal());
  } catch (const fxsmc::ConfigError& e) {
    for (const auto& v : e.violations()) std::cerr << "fxsmc: error: " << v.message() << "\n";
    std::cerr << fmt::format("fxsmc: {} problem{} found; nothing was run or written\n",
                             e.violations().size(), e.violations().size() == 1 ? "" : "s");
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "fxsmc: error: " << e.what() << "\n";
    return kExitError;
  }
  return kExitError;
}
}  // namespace

int main(int argc, char** argv) {
  try {
    return run_main(argc, argv);
  } catch (...) {  // run_main handles every error; this only guards building the CLI itself
    std::fputs("fxsmc: error: unexpected failure while starting\n", stderr);
    return fxsmc::cli::kExitError;
  }
}
