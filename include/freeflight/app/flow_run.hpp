// Runs of the flow solver alone (case.type: flow): steady or unsteady, on one block, with line probes.
#pragma once

#include <string>
#include <vector>

#include "freeflight/config/case_config.hpp"
#include "freeflight/config/derived.hpp"
#include "freeflight/grid/block.hpp"

namespace freeflight::app {

/// Solves a flow case on its (single) block and writes OUTPUT/lines/NAME.csv. Returns 0; throws
/// core::InputError for what this version cannot do (several blocks, overset or axis faces) and
/// core::DivergedError when the solution diverges.
int run_flow(const config::CaseConfig& c, const config::Derived& d, const std::vector<grid::Block>& blocks,
             const std::string& out_dir, const std::string& restart = "");

}  // namespace freeflight::app
