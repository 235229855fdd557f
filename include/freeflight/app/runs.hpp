// The runs this version can do: the rigid body without a fluid, and the kinematics export.
#pragma once

#include <string>

#include "freeflight/config/case_config.hpp"
#include "freeflight/config/derived.hpp"
#include "freeflight/grid/block.hpp"

namespace freeflight::app {

/// Integrates the rigid body alone (dynamics.aerodynamics `none` or `constant`) for a rigid_body or
/// flier case, writing OUTPUT/timeseries.csv. Rank 0 writes; every rank computes the same. Returns 0.
/// With `restart`, continues from that snapshot (checked against the case and `blocks`, the grid).
/// Snapshots every output.snapshots.every_steps / every_cycles, at the end, and on a stop signal.
int run_without_fluid(const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir,
                      const std::vector<grid::Block>& blocks = {}, const std::string& restart = "");

/// Writes the scheduled wing kinematics of a flier case to OUTPUT/kinematics.csv. Returns 0.
int export_kinematics(const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir);

/// Column names of timeseries.csv, in order.
const std::vector<std::string>& timeseries_columns();

}  // namespace freeflight::app
