// The pieces flow cases and fliers in a fluid share (app-internal): the case's faces as solver and
// overset conditions, the blocks' solvers stepped together, the overset coupling on one rank, the
// blocks' snapshot datasets and the solid walls' forces.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "freeflight/config/case_config.hpp"
#include "freeflight/flow/solver.hpp"
#include "freeflight/forces/surface.hpp"
#include "freeflight/io/snapshot.hpp"
#include "freeflight/io/timeseries.hpp"
#include "freeflight/overset/connectivity.hpp"

namespace freeflight::app {

/// The flow solver's condition for a case face; throws core::InputError naming `where` for a type the
/// solver cannot treat.
flow::FaceBc face_bc(const config::BoundaryConfig& b, const std::string& where);

/// The overset module's role of a face type.
overset::Face face_role(const std::string& type);

/// The six faces of grid.blocks[b] as overset roles.
std::array<overset::Face, 6> face_roles(const config::CaseConfig& c, std::size_t b);

/// The solver's parameters from the case (nu = 1 / Re).
flow::FlowParams flow_params(const config::FlowConfig& fc, double reynolds);

using Solvers = std::vector<std::unique_ptr<flow::BlockSolver>>;

/// Where a sample point takes its value: a cell of one block (this rank's part of it) and weights.
using Locator = std::function<std::optional<std::pair<int, overset::Donor>>(const flow::Vec3&)>;

/// Names and units of the solution datasets (p, u, v, w).
inline constexpr const char* kVar[4] = {"p", "u", "v", "w"};
inline constexpr const char* kVarUnits[4] = {"rho u_ref^2 (non-dimensional pressure)", "u_ref", "u_ref",
                                             "u_ref"};

/// The overset coupling of several blocks on one rank: the connectivity of the blocks as they are
/// now, and the fringe values it interpolates into each block's receivers.
class OversetCoupling {
 public:
  OversetCoupling(const config::CaseConfig& c, std::size_t blocks);
  void attach(Solvers* s) { m_solvers = s; }
  /// Connects the blocks where they are now and hands each solver its iblank; a hole the motion has
  /// uncovered starts from its donor's values. Throws core::InputError when the system cannot be
  /// connected, naming the first points. `when` names the moment ("at the start", "at step 12").
  void rebuild(const std::string& when);
  /// Sets block b's receivers from their donors' current values (Coupling::fringe).
  void fill(std::size_t b, flow::BlockSolver& self) const;
  /// Where a sample point is read: the finest cell without a hole corner of any block.
  Locator locator() const;

 private:
  std::vector<overset::BlockView> m_views;
  overset::Connectivity m_conn;
  long m_generation = 0;  ///< counts the rebuilds
  Solvers* m_solvers = nullptr;
};

/// Fills `solvers` with the case's blocks on one rank, coupled through `ov` (which keeps a pointer to
/// `solvers`: both must stay where they are while the run lasts).
void make_overset_solvers(const config::CaseConfig& c, const std::vector<grid::Block>& blocks,
                          const flow::FlowParams& p, OversetCoupling& ov, Solvers& solvers);

/// One physical step of every block to t (overset: block after block in each sub-iteration, each
/// reading its donors' latest values), with the norms combined (the largest per quantity).
flow::IterationStats step_blocks(Solvers& s, double dt, double t, int max_subiterations);

/// Writes every block's coordinates, solution at both time levels, iblank and vorticity into `w`
/// (`parts[b]`: this rank's hyperslab of block b); returns the XDMF description.
std::vector<io::XdmfBlock> write_blocks(io::SnapshotWriter& w, const Solvers& s,
                                        const std::vector<io::Hyperslab>& parts);

/// Restores every block from a snapshot, receivers included as they were stored (so that a restart
/// continues bit for bit).
void read_blocks(const io::SnapshotReader& r, Solvers& s, const std::vector<io::Hyperslab>& parts);

/// A time-series CSV of the run: new (resume_after < 0) or continued after a restart, keeping the rows
/// up to that step from this folder's file or else from `earlier_dir`'s (the run that wrote the snapshot).
std::unique_ptr<io::CsvWriter> open_series(const std::string& out_dir, const std::string& name,
                                           const std::vector<std::string>& columns, const std::string& units,
                                           std::int64_t resume_after, const std::string& earlier_dir);

/// The blocks that enclose a solid (an O-grid's kmin wall): the walls whose forces are integrated.
std::vector<std::size_t> solid_blocks(const config::CaseConfig& c, const std::vector<grid::Block>& blocks);

}  // namespace freeflight::app
