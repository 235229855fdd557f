// The process-wide logger: prints on rank 0 only (errors on every rank), optionally to a file too.
#pragma once

#include <spdlog/spdlog.h>

#include <string>

namespace freeflight::core {

/// Sets up the logger once per process. `rank` is this process's MPI rank (0 when serial);
/// `level` one of trace, debug, info, warn, error, off; `quiet` lowers output to warnings.
/// Throws InputError for an unknown level name.
void init_logging(int rank, const std::string& level, bool quiet);

/// Also writes every message (rank 0 only) to `path`, appended. Throws IoError when it cannot.
void add_log_file(const std::string& path);

/// The logger; usable before init_logging (then it prints info and above to stderr).
spdlog::logger& logger();

/// Names accepted by init_logging, for the command-line help.
inline constexpr const char* kLogLevels = "trace, debug, info, warn, error, off";

}  // namespace freeflight::core
