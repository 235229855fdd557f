// Stop requests: SIGTERM and SIGUSR1 (what Slurm, PBS and others send before the wall-time limit) and
// SIGINT (Ctrl-C) set a flag that the time loops poll after every step; they then write a snapshot and
// end with exit code 0. During start-up (grid, restart file, connectivity) and in dry runs the driver
// polls it between the stages and ends with 128 + the signal's number, nothing run. A second signal of
// the same kind is not caught again (the default action: the process ends at once).
#pragma once

namespace freeflight::core {

/// Installs the handlers (idempotent).
void install_stop_handlers();
/// The signal received since install_stop_handlers(), or 0.
int stop_signal();
/// Forgets a received signal and installs the handlers again (tests that signal more than once).
void clear_stop_signal();
/// "SIGTERM", "SIGUSR1", "SIGINT" or "a signal".
const char* signal_name(int signal);

}  // namespace freeflight::core
