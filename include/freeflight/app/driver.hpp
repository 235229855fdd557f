// The run driver: from parsed command-line options to an exit code.
#pragma once

#include "freeflight/app/cli.hpp"

namespace freeflight::app {

/// Loads, validates and runs (or dry-runs) the case; every rank calls it. Returns the exit code;
/// throws core::Error (with its exit code) for problems the user can fix.
int run(const CliOptions& options);

}  // namespace freeflight::app
