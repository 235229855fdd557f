// The runs of rigid bodies and fliers: without a fluid, in the fluid, and the kinematics export.
#pragma once

#include <string>

#include "freeflight/config/case_config.hpp"
#include "freeflight/config/derived.hpp"
#include "freeflight/dynamics/rigid_body.hpp"
#include "freeflight/grid/block.hpp"
#include "freeflight/io/snapshot.hpp"

namespace freeflight::app {

/// Integrates the rigid body alone (dynamics.aerodynamics `none` or `constant`) for a rigid_body or
/// flier case, writing OUTPUT/timeseries.csv. Rank 0 writes; every rank computes the same. Returns 0.
/// With `restart`, continues from that snapshot (checked against the case and `blocks`, the grid).
/// Snapshots every output.snapshots.every_steps / every_cycles, at the end, and on a stop signal.
int run_without_fluid(const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir,
                      const std::vector<grid::Block>& blocks = {}, const std::string& restart = "");

/// Writes the scheduled wing kinematics of a flier case to OUTPUT/kinematics.csv. Returns 0.
int export_kinematics(const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir);

/// Column names of timeseries.csv, in order, its units line, and one row (period 0: not a flier).
const std::vector<std::string>& timeseries_columns();
const std::string& timeseries_units();
std::vector<double> timeseries_values(std::int64_t step, double t, double period, const dynamics::RigidState& state,
                                      const dynamics::Wrench& wrench);

/// Whether a rigid-body or flier run writes a snapshot after step n: every output.snapshots.every_steps,
/// at the end of every every_cycles cycles (fliers), and at the last step when either is set.
bool snapshot_due(const config::CaseConfig& c, const config::Derived& d, std::int64_t n);

/// Index of the phase a step starting at time t (s) belongs to (flier cases): the last one past its end.
int phase_at(const config::CaseConfig& c, double t, double period);

/// The rigid-body group of a snapshot: the state and the last step's aerodynamic wrench (SI).
void write_rigid_body(io::SnapshotWriter& out, const dynamics::RigidState& s, const dynamics::Wrench& w);
/// Reads it back; throws core::IoError for a group of the wrong shape.
void read_rigid_body(const io::SnapshotReader& r, dynamics::RigidState& state, dynamics::Wrench& w);

/// Runs a flier in the fluid (dynamics.aerodynamics cfd): the background, body and wing blocks overset,
/// the body and wing blocks moved by the kinematics and, in free phases, by the rigid body driven by the
/// surface forces. One rank so far. Writes timeseries.csv, flow_history.csv, forces.csv and snapshots
/// (flow and rigid body); `restart` continues from a snapshot (a tethered one into a free case too).
int run_flier_in_fluid(const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir,
                       const std::vector<grid::Block>& blocks, const std::string& restart = "");

}  // namespace freeflight::app
