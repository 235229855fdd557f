// The run kinds (one file each, each a RunKind of the time loop) and the choice among them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "freeflight/app/time_loop.hpp"
#include "freeflight/config/case_config.hpp"
#include "freeflight/config/derived.hpp"
#include "freeflight/grid/block.hpp"

namespace freeflight::app {

/// The rigid body alone (rigid_body cases; fliers with dynamics.aerodynamics none or constant):
/// OUTPUT/timeseries.csv. `blocks` only name the grid a restart must match.
std::unique_ptr<RunKind> make_rigid_body_run(const config::CaseConfig& c, const config::Derived& d,
                                             const std::vector<grid::Block>& blocks);

/// A flow case (case.type flow): steady or unsteady, one block decomposed over the ranks or overset
/// blocks on one rank, prescribed block motions, probes and lines; flow_history.csv, forces.csv.
std::unique_ptr<RunKind> make_flow_run(const config::CaseConfig& c, const config::Derived& d,
                                       std::vector<grid::Block> blocks);

/// A flier in the fluid (dynamics.aerodynamics cfd): background, body and wing blocks overset, moved
/// by the kinematics and, in free phases, by the rigid body driven by the surface forces.
std::unique_ptr<RunKind> make_flier_run(const config::CaseConfig& c, const config::Derived& d,
                                        std::vector<grid::Block> blocks);

/// A rigid solid moving freely in the fluid (case.type solid): its body-fitted blocks move with the rigid
/// body, which the wall forces, buoyancy and gravity drive; timeseries.csv, flow_history.csv, forces.csv.
std::unique_ptr<RunKind> make_solid_run(const config::CaseConfig& c, const config::Derived& d,
                                        std::vector<grid::Block> blocks);

/// The run kind of a case. The blocks are moved into the run's flow system (one copy of the geometry).
std::unique_ptr<RunKind> make_run_kind(const config::CaseConfig& c, const config::Derived& d,
                                       std::vector<grid::Block> blocks);

}  // namespace freeflight::app
