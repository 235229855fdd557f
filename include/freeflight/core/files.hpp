// File-system helpers that never leave a half-written file under the real name.
#pragma once

#include <string>

namespace freeflight::core {

/// Creates `path` and its parents when missing; throws IoError when it cannot or when `path` is a file.
void ensure_directory(const std::string& path);

/// Writes `text` to `path` through a temporary file in the same folder and a rename, so that a crash
/// or a full disk leaves either the old file or the new one, never a mix. Throws IoError.
void write_file_atomically(const std::string& path, const std::string& text);

/// Takes the output folder `dir` for this process: an advisory lock (flock) on DIR/.freeflight.lock, which then
/// holds "pid PID on host HOST since TIME". Throws InputError naming that holder when another process has the
/// lock. The kernel drops the lock when the process ends, however it ends (kill -9, a reboot), so a file left
/// behind never blocks a later run; taking a folder this process holds already does nothing.
void lock_output_folder(const std::string& dir);

/// Fault injection for the crash-consistency tests: when the environment variable
/// FREEFLIGHT_TEST_CRASH is "STAGE:STEP" and matches, the process ends at once (std::_Exit(137), as if
/// killed with SIGKILL: nothing flushed, nothing cleaned up). The stages of a snapshot's commit are
/// named in docs/snapshots.md. Without the variable this does nothing.
void crash_point(const char* stage, long long step);

}  // namespace freeflight::core
