// fxsmc command-line tool: parse -> validate -> run -> write (Drake's DoMain pattern: every error
// is caught here, printed as one line per problem, and mapped to an exit code, see commands.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/io/output.hpp"
#include "interrupt.hpp"

namespace {

/// Levenshtein distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// "fxsmc: error: filesystem error: cannot create directories: Permission denied [ro/sub]" ->
/// "fxsmc: error: ro/sub: cannot create directories: permission denied".
std::string filesystem_message(const std::filesystem::filesystem_error& e) {
  std::string what = e.what();
  const std::string prefix = "filesystem error: ";
  if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
  const std::size_t bracket = what.find(" [");
  if (bracket != std::string::npos) what.erase(bracket);
  const std::string reason = e.code().message();
  const std::size_t at = what.find(": " + reason);
  std::string op = at != std::string::npos ? what.substr(0, at) : what;
  std::string low = reason;
  if (!low.empty()) low[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(low[0])));
  const std::string path = e.path1().empty() ? std::string("(unknown path)") : e.path1().string();
  return fmt::format("{}: {}: {}", path, op, low);
}

int run_main(int argc, char** argv) {
  using namespace fxsmc::cli;
  CLI::App app{"fxsmc: fixed-time sliding-mode observer-based control (FFSMC / FTSMC / OFSMC)"};
  app.require_subcommand(0, 1);
  bool show_version = false;
  app.add_flag("--version", show_version,
               "Print the version, build type and the features compiled in, then exit");
#define FXSMC_ADD_COMMAND(name) add_##name(app),
  const std::vector<Command> commands = {FXSMC_COMMANDS(FXSMC_ADD_COMMAND)};
#undef FXSMC_ADD_COMMAND
  std::vector<std::string> names;
  names.reserve(commands.size());
  for (const Command& c : commands) names.push_back(c.sub->get_name());
  // The command word: the first argument that is not an option (the top level has only flags).
  std::string word;
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] != '-') {
      word = argv[i];
      break;
    }
  }
  if (!word.empty() && std::find(names.begin(), names.end(), word) == names.end()) {
    std::string best;
    std::size_t best_d = 3;  // suggest only close names
    for (const std::string& n : names) {
      const std::size_t d = edit_distance(word, n);
      if (d < best_d) {
        best_d = d;
        best = n;
      }
    }
    for (const std::string& n : names) {  // "config" -> "config-reference"
      if (best.empty() && n.rfind(word, 0) == 0) best = n;
    }
    std::string all;
    for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
    std::cerr << fmt::format("fxsmc: error: unknown command '{}'{} (the commands: {})\n", word,
                             best.empty() ? "" : fmt::format("; did you mean '{}'?", best), all);
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e) == 0 ? kExitOk : kExitBadInput;  // --help
    std::string msg = e.what();
    if (!msg.empty()) msg[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(msg[0])));
    std::cerr << fmt::format("fxsmc: error: {}{} (see fxsmc{} --help)\n",
                             word.empty() ? "" : word + ": ", msg, word.empty() ? "" : " " + word);
    return kExitBadInput;
  }
  if (show_version) return run_version();
  if (word.empty()) {
    std::string all;
    for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
    std::cerr << fmt::format("fxsmc: error: a command is required, one of: {} (see fxsmc --help)\n",
                             all);
    return kExitBadInput;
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
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "fxsmc: error: " << filesystem_message(e) << "\n";
    return kExitError;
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
