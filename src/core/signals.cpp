#include "freeflight/core/signals.hpp"

#include <csignal>

namespace freeflight::core {
namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int s) {
  g_signal = s;
  std::signal(s, SIG_DFL);  // a second one ends the process
}

}  // namespace

void install_stop_handlers() {
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGUSR1, on_stop_signal);
  std::signal(SIGINT, on_stop_signal);  // Ctrl-C: the same; a second one ends the process at once
}

int stop_signal() { return g_signal; }

void clear_stop_signal() {
  g_signal = 0;
  install_stop_handlers();
}

const char* signal_name(int s) {
  switch (s) {
    case SIGTERM:
      return "SIGTERM";
    case SIGUSR1:
      return "SIGUSR1";
    case SIGINT:
      return "SIGINT";
    default:
      return "a signal";
  }
}

}  // namespace freeflight::core
