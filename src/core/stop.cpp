#include "fxsmc/core/stop.hpp"

#include <csignal>

namespace fxsmc {

const char* signal_name(int signo) noexcept {
  switch (signo) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

}  // namespace fxsmc
