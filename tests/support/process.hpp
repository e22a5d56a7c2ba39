// Test helpers: run the fxsmc binary directly (no shell), capture stderr, see how it ended.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "support/compare.hpp"

extern char** environ;

namespace fxsmc::test {

struct Outcome {
  bool exited{false};  ///< false: ended by a signal (a crash)
  int code{-1};        ///< exit code when exited, else the signal number
  std::string err;     ///< stderr
  [[nodiscard]] std::string describe() const {
    return (exited ? "exit " : "signal ") + std::to_string(code) + "; stderr:\n" + err;
  }
};

/// Starts `args` (args[0] is the program) with stdout -> /dev/null and stderr -> err_path.
inline pid_t spawn(const std::vector<std::string>& args, const std::string& err_path) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

inline Outcome wait_for(pid_t pid, const std::string& err_path) {
  Outcome o;
  int status = 0;
  if (pid > 0 && waitpid(pid, &status, 0) == pid) {
    o.exited = WIFEXITED(status);
    o.code = o.exited ? WEXITSTATUS(status) : WTERMSIG(status);
  }
  o.err = slurp(err_path);
  std::filesystem::remove(err_path);
  return o;
}

/// Waits (up to `timeout`) until process `pid` has a handler for `signo` (Linux: SigCgt in
/// /proc/PID/status), so a test's signal reaches the handler, not the default action.
inline bool wait_until_catches(pid_t pid, int signo, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("SigCgt:", 0) == 0) {
        const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
        if ((mask >> (signo - 1)) & 1ULL) return true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

/// Runs to completion.
inline Outcome run_cli(const std::vector<std::string>& args) {
  const std::string err =
      std::filesystem::temp_directory_path() / ("fxsmc_err_" + std::to_string(::getpid()) + ".txt");
  return wait_for(spawn(args, err), err);
}

}  // namespace fxsmc::test
