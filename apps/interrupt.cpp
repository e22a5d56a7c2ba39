#include "interrupt.hpp"

#include <csignal>

namespace fxsmc::cli {
namespace {

StopSource g_stop;

extern "C" void on_signal(int signo) { g_stop.request(signo); }

}  // namespace

StopSource& cli_stop() noexcept { return g_stop; }

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // the next signal of this kind ends the process at once
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace fxsmc::cli
