// fxsmc command-line tool: parse -> validate -> run -> write (Drake's DoMain pattern: every error
// is caught here, printed as one line per problem, and mapped to an exit code, see commands.hpp).
#include <fmt/format.h>

#include <iostream>
#include <vector>

#include "commands.hpp"
#include "fxsmc/core/error.hpp"

int main(int argc, char** argv) {
  using namespace fxsmc::cli;
  CLI::App app{"fxsmc: fixed-time sliding-mode observer-based control (FFSMC / FTSMC / OFSMC)"};
  app.require_subcommand(1);
  const std::vector<Command> commands = {add_simulate(app), add_reproduce(app), add_bounds(app),
                                         add_validate(app), add_plot(app), add_report(app),
                                         add_sweep(app), add_settle(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  try {
    for (const Command& c : commands) {
      if (*c.sub) return c.run();
    }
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
