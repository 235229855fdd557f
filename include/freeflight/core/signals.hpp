// Stop requests from batch schedulers: SIGTERM and SIGUSR1 (what Slurm, PBS and others send before the
// wall-time limit) set a flag that the time loops poll after every step; they then write a snapshot
// and end with exit code 0. A second signal of the same kind is not caught again (the default action).
#pragma once

namespace freeflight::core {

/// Installs the handlers (idempotent).
void install_stop_handlers();
/// The signal received since install_stop_handlers(), or 0.
int stop_signal();
/// Forgets a received signal and installs the handlers again (tests that signal more than once).
void clear_stop_signal();
/// "SIGTERM", "SIGUSR1" or "signal N".
const char* signal_name(int signal);

}  // namespace freeflight::core
