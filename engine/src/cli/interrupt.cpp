#include "interrupt.h"

#include <csignal>

namespace jammap {

namespace {

volatile std::sig_atomic_t received = 0;

extern "C" void record_signal(int signal_number) { received = signal_number; }

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = record_signal;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: a write in progress finishes rather than failing with EINTR.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  for (int s : {SIGTERM, SIGINT, SIGHUP}) {
    // A signal ignored at start stays ignored: `nohup jamsim ...` must survive a hang-up,
    // and a shell's background job its terminal's Ctrl-C.
    struct sigaction current {};
    if (sigaction(s, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) continue;
    sigaction(s, &action, nullptr);
  }
}

int pending_signal() { return received; }

std::string signal_name(int signal_number) {
  switch (signal_number) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    default: return "signal " + std::to_string(signal_number);
  }
}

}  // namespace jammap
