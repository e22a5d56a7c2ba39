// `fxsmc plot DIR [DIR...]`: re-draws the paper's Figs 3-9 from simulate/reproduce output folders,
// and a URDF run's motion (links.csv: motion.png, motion.gif; docs/robots.md).
#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "commands.hpp"
#include "data_dir.hpp"
#include "fxsmc/io/output.hpp"
#include "plot.hpp"

extern char** environ;

namespace fxsmc::cli {

namespace {

/// `name` if it holds a '/', else the first executable PATH/name; empty when there is none.
std::string on_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "";
  std::size_t pos = 0;
  while (pos <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', pos), dirs.size());
    std::string cand = end > pos ? dirs.substr(pos, end - pos) : std::string(".");
    cand += '/';
    cand += name;
    if (::access(cand.c_str(), X_OK) == 0 && !std::filesystem::is_directory(cand)) return cand;
    pos = end + 1;
  }
  return {};
}

}  // namespace

std::string plot_python() {
  const char* p = std::getenv("FXSMC_PYTHON");
  if (p != nullptr && *p != '\0') {
    const std::string found = on_path(p);
    return found.empty() ? std::string(p) : found;
  }
  // The configured interpreter first: a python3 that comes first on PATH (a virtualenv, pyenv)
  // often lacks matplotlib, and the figures must not depend on the caller's PATH order.
  std::string configured = FXSMC_DEFAULT_PYTHON;
  if (!configured.empty() && ::access(configured.c_str(), X_OK) == 0) return configured;
  std::string found = on_path("python3");
  return found.empty() ? configured : found;
}

ScriptResult run_script(const std::string& script, const std::vector<std::string>& args,
                        bool capture_err) {
  ScriptResult r;
  r.python = plot_python();
  if (std::error_code ec; !std::filesystem::is_regular_file(script, ec)) {
    r.error = fmt::format("the plotting script {} was not found", script);
    return r;
  }
  if (::access(r.python.c_str(), X_OK) != 0) {
    r.error = fmt::format("{} is not an executable Python ({})", r.python, std::strerror(errno));
    return r;
  }
  std::vector<std::string> all = {r.python, script};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(all.size() + 1);
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  std::fflush(stdout);
  pid_t pid = 0;
  const std::string err_path =
      capture_err ? (std::filesystem::temp_directory_path() /
                     fmt::format("fxsmc_plot_err_{}.txt", static_cast<long>(::getpid())))
                        .string()
                  : std::string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (capture_err) {
    posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  }
  const int err = ::posix_spawn(&pid, r.python.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  const auto collect = [&] {
    if (!capture_err) return;
    std::ifstream in(err_path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    std::remove(err_path.c_str());
  };
  if (err != 0) {
    r.error = fmt::format("cannot start {}: {}", r.python, std::strerror(err));
    collect();
    return r;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      r.error = fmt::format("waiting for {}: {}", r.python, std::strerror(errno));
      collect();
      return r;
    }
  }
  collect();
  if (!WIFEXITED(status)) {
    r.error = fmt::format("{} {} was killed (signal)", r.python, script);
    return r;
  }
  r.started = true;
  r.status = WEXITSTATUS(status);
  return r;
}

std::string find_plot_script() {
  const char* p = std::getenv("FXSMC_PLOT_SCRIPT");
  if (p != nullptr && *p != '\0') return p;
  return data_file("scripts/fxsmc_plot.py");
}

namespace {

std::string how_to(const PlotOptions& o) {
  std::string dirs;
  for (const auto& d : o.dirs) dirs += " " + d;
  return fmt::format(
      "to get the figures: install matplotlib (sudo apt-get install python3 python3-numpy "
      "python3-matplotlib python3-pil, "
      "or make deps), then run: fxsmc plot{}{}",
      dirs, o.out.empty() ? "" : " --out " + o.out);
}

}  // namespace

PlotResult run_plot(const PlotOptions& o) {
  namespace fs = std::filesystem;
  const std::string script = find_plot_script();
  if (!fs::exists(script)) {
    return {kExitError,
            fmt::format("plot script {} not found (set FXSMC_PLOT_SCRIPT); {}", script, how_to(o))};
  }
  std::vector<std::string> args = {"--dpi", std::to_string(o.dpi), "--formats", o.formats};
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
  const ScriptResult r = run_script(script, args, true);
  // The script's own lines, its errors in the CLI's format (each said once).
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);) {
    const std::string prefix = "fxsmc_plot: error: ";
    if (line.rfind(prefix, 0) == 0) line = "fxsmc: error: " + line.substr(prefix.size());
    std::cerr << line << "\n";
  }
  if (!r.started) return {kExitError, fmt::format("{}; {}", r.error, how_to(o))};
  switch (r.status) {
    case 0:
      return {kExitOk, {}};
    case 2:
      return {kExitBadInput, {}};  // the script's error line above says why
    case 4:
      return {kExitError,
              fmt::format("numpy/matplotlib (or Pillow, for a URDF run's motion.gif) missing for "
                          "{}; {}",
                          r.python, how_to(o))};
    default:
      return {kExitError, fmt::format("{} {} failed with exit status {} (see above); {}", r.python,
                                      script, r.status, how_to(o))};
  }
}

Command add_plot(CLI::App& app) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* sub = app.add_subcommand(
      "plot",
      "Draw the paper's Figs 3-9 (PNG + SVG) from run folders (simulate/reproduce output), and a "
      "URDF run's motion (motion.png, motion.svg, motion.gif)");
  sub->add_option(
         "dirs", o->dirs,
         "Run folder(s) (timeseries.csv + metrics.json) or folder(s) whose sub-folders are runs; "
         "several folders are compared in the same figures")
      ->required();
  sub->add_option("--out", o->out,
                  "Figure folder (default DIR/figures; required for several DIRs)");
  sub->add_option("--dpi", o->dpi, "Resolution: 100 gives 1200 px wide figures")
      ->check(CLI::Range(10, 600));
  sub->add_option("--formats", o->formats, "Comma-separated: png, svg, pdf, eps (default png,svg)");
  sub->add_option("--only", o->only,
                  "Comma-separated subset of fig3,...,fig9, motion (default: all)");
  sub->add_flag("--force", o->force,
                "Replace the files of a non-empty figure folder (an earlier plot included)");
  return {sub, [o] {
            namespace fs = std::filesystem;
            for (const std::string& d : o->dirs) {
              std::error_code ec;
              if (!fs::is_directory(d, ec)) {
                std::cerr << fmt::format("fxsmc: error: {}: {} (plot reads run folders)\n", d,
                                         fs::exists(d, ec) ? "is not a folder" : "does not exist");
                return kExitBadInput;
              }
            }
            if (o->dirs.size() > 1 && o->out.empty()) {
              std::cerr << "fxsmc: error: --out is required when several folders are compared\n";
              return kExitBadInput;
            }
            const std::string figdir =
                o->out.empty() ? (fs::path(o->dirs.front()) / "figures").string() : o->out;
            prepare_output_dir(figdir, o->force);  // io/output.hpp: the one output-folder policy
            const PlotResult r = run_plot(*o);
            if (r.rc != kExitOk && !r.message.empty()) {
              std::cerr << "fxsmc: error: " << r.message << "\n";
            }
            if (r.rc == kExitOk && fs::is_directory(figdir)) mark_output_dir(figdir);
            return r.rc;
          }};
}

}  // namespace fxsmc::cli
