// SIGTERM, SIGINT and SIGHUP (a batch system's time limit, Ctrl-C, a closed terminal)
// end a jamsim command cleanly: the handler only records the signal; the run loop
// polls it between steps, writes a final checkpoint when checkpoints are on, and
// throws Interrupted, so destructors remove what is half done and main() exits with
// 128 + the signal's number (docs/engine.md, "Exit codes"). The handler is installed
// with SA_RESETHAND: a second signal of the same kind kills at once, as usual. A signal
// ignored when jamsim starts (nohup, a non-interactive shell's background job) stays
// ignored.
#pragma once

#include <stdexcept>
#include <string>

namespace jammap {

struct Interrupted : std::runtime_error {
  Interrupted(int signal_number, const std::string& what) : std::runtime_error(what), signal(signal_number) {}
  int signal;
};

void install_interrupt_handlers();
// The signal received so far (0 if none).
int pending_signal();
// "SIGTERM", "SIGINT", "SIGHUP" (or "signal N").
std::string signal_name(int signal_number);

}  // namespace jammap
