// The dry run's forecast: how long the run will take (from a short measurement of the flow kernel on
// this machine) and, for a flier released from a tethered phase, how the paper's workflow starts it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "freeflight/config/case_config.hpp"
#include "freeflight/config/derived.hpp"

namespace freeflight::app {

/// Point-sub-iterations per second of the flow kernel on one rank, measured on a small curvilinear
/// block (48 x 48 x 16, all terms on) in about 0.3 s. Collective: every rank measures at once, as the
/// ranks of the run would share the machine, and the slowest rate counts.
double calibrate_flow_rate();

/// The forecast lines of a case run on `ranks` ranks from step `first_step` (a restart's step; 0 from
/// the start), with the kernel at `rate` point-sub-iterations per second per rank. Empty when the run
/// has no flow to solve.
std::vector<std::string> wall_time_forecast(const config::CaseConfig& c, const config::Derived& d, double rate,
                                            int ranks, std::int64_t first_step);

/// For a flier whose phases release it from a tethered phase and a run that starts from scratch: the
/// paper's workflow, restarting from the tethered run's snapshot at the release (empty otherwise).
std::string release_workflow(const config::CaseConfig& c, const std::string& case_file);

}  // namespace freeflight::app
