// `fxsmc plot DIR [DIR...]`: re-draws the paper's Figs 3-9 from simulate/reproduce output folders.
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "plot.hpp"

extern char** environ;

namespace fxsmc::cli {

std::string plot_python() {
  const char* p = std::getenv("FXSMC_PYTHON");
  return p != nullptr && *p != '\0' ? p : "/usr/bin/python3";
}

std::string find_plot_script() {
  namespace fs = std::filesystem;
  const char* p = std::getenv("FXSMC_PLOT_SCRIPT");
  if (p != nullptr && *p != '\0') return p;
  std::string src = std::string(FXSMC_SOURCE_DIR) + "/scripts/fxsmc_plot.py";
  if (fs::exists(src)) return src;
  return "scripts/fxsmc_plot.py";
}

namespace {

std::string how_to(const PlotOptions& o) {
  std::string dirs;
  for (const auto& d : o.dirs) dirs += " " + d;
  return fmt::format(
      "to get the figures: install matplotlib (sudo apt-get install python3 python3-numpy "
      "python3-matplotlib, "
      "or make deps), then run: fxsmc plot{}{}",
      dirs, o.out.empty() ? "" : " --out " + o.out);
}

}  // namespace

PlotResult run_plot(const PlotOptions& o) {
  namespace fs = std::filesystem;
  const std::string py = plot_python();
  const std::string script = find_plot_script();
  if (!fs::exists(script)) {
    return {kExitError,
            fmt::format("plot script {} not found (set FXSMC_PLOT_SCRIPT); {}", script, how_to(o))};
  }
  if (::access(py.c_str(), X_OK) != 0) {
    return {kExitError, fmt::format("{} is not an executable Python ({}); {}", py,
                                    std::strerror(errno), how_to(o))};
  }
  std::vector<std::string> args = {py,          script,   "--dpi", std::to_string(o.dpi),
                                   "--formats", o.formats};
  if (!o.out.empty()) {
    args.emplace_back("--out");
    args.push_back(o.out);
  }
  if (!o.only.empty()) {
    args.emplace_back("--only");
    args.push_back(o.only);
  }
  args.emplace_back("--");
  for (const auto& d : o.dirs) args.push_back(d);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  std::fflush(stdout);
  pid_t pid = 0;
  const int err = ::posix_spawn(&pid, py.c_str(), nullptr, nullptr, argv.data(), environ);
  if (err != 0)
    return {kExitError, fmt::format("cannot start {}: {}; {}", py, std::strerror(err), how_to(o))};
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      return {kExitError, fmt::format("waiting for {}: {}", py, std::strerror(errno))};
  }
  if (!WIFEXITED(status)) return {kExitError, fmt::format("{} {} was killed (signal)", py, script)};
  switch (WEXITSTATUS(status)) {
    case 0:
      return {kExitOk, {}};
    case 2:
      return {kExitBadInput, fmt::format("{} rejected its input (see above)", script)};
    case 4:
      return {kExitError, fmt::format("numpy/matplotlib missing for {}; {}", py, how_to(o))};
    default:
      return {kExitError, fmt::format("{} {} failed with exit status {} (see above); {}", py,
                                      script, WEXITSTATUS(status), how_to(o))};
  }
}

Command add_plot(CLI::App& app) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* sub = app.add_subcommand(
      "plot", "Draw the paper's Figs 3-9 (PNG + SVG) from run folders (simulate/reproduce output)");
  sub->add_option(
         "dirs", o->dirs,
         "Run folder(s) (timeseries.csv + metrics.json) or folder(s) whose sub-folders are runs; "
         "several folders are compared in the same figures")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", o->out,
                  "Figure folder (default DIR/figures; required for several DIRs)");
  sub->add_option("--dpi", o->dpi, "Resolution: 100 gives 1200 px wide figures")
      ->check(CLI::Range(10, 600));
  sub->add_option("--formats", o->formats, "Comma-separated: png, svg, pdf, eps (default png,svg)");
  sub->add_option("--only", o->only, "Comma-separated subset of fig3,...,fig9 (default: all)");
  return {sub, [o] {
            if (o->dirs.size() > 1 && o->out.empty()) {
              std::cerr << "fxsmc: error: --out is required when several folders are compared\n";
              return kExitBadInput;
            }
            const PlotResult r = run_plot(*o);
            if (r.rc != kExitOk) std::cerr << "fxsmc: error: " << r.message << "\n";
            return r.rc;
          }};
}

}  // namespace fxsmc::cli
