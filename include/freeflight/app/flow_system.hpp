// The flow side of a run (app-internal): the run's blocks (its geometry, owned here and moved by the
// run kind), one solver per block, and what couples them: the decomposition of a single block over
// the ranks, or the overset connectivity of several blocks on one rank. Flow cases and fliers in the
// fluid share it.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "freeflight/config/case_config.hpp"
#include "freeflight/config/options.hpp"
#include "freeflight/flow/solver.hpp"
#include "freeflight/forces/surface.hpp"
#include "freeflight/io/snapshot.hpp"
#include "freeflight/overset/connectivity.hpp"
#include "freeflight/parallel/decomposition.hpp"

namespace freeflight::app {

/// The flow solver's condition for a case face; throws core::InputError naming `where` for a type the
/// solver cannot treat.
flow::FaceBc face_bc(const config::BoundaryConfig& b, const std::string& where);

/// The solver's parameters from the case (nu = 1 / Re).
flow::FlowParams flow_params(const config::FlowConfig& fc, double reynolds);

/// Where a sample point takes its value: a cell of one block (this rank's part of it) and weights.
using Locator = std::function<std::optional<std::pair<int, overset::Donor>>(const flow::Vec3&)>;

/// The steps that ended at the sub-iteration cap without reaching the tolerances: a warning at the
/// first (naming the keys and the values reached), and their count for the final report.
class CapWatch {
 public:
  explicit CapWatch(const flow::FlowParams& p) : m_p(p) {}
  /// After step n (`what` names it in the warning, e.g. "step 12 (t/T = 0.03)").
  void record(const flow::IterationStats& st, const std::string& what);
  /// Logs the count at warning level when any step ended at the cap; nothing otherwise.
  void report() const;
  std::int64_t capped() const { return m_capped; }

 private:
  flow::FlowParams m_p;
  std::int64_t m_steps = 0, m_capped = 0;
  double m_worst_residual = 0.0, m_worst_divergence = 0.0;
};

/// The system's stats from each block's at iteration `it`: per equation the largest RMS, the largest
/// |div u|, and the norm of every solved point of every block in one L2 relative to its peak in the
/// step, `peak` (updated).
flow::IterationStats system_stats(const std::vector<flow::IterationStats>& each, int it, double beta, double& peak);

class FlowSystem {
 public:
  /// The case's blocks as solvers: one block decomposed over the ranks, or several overset blocks on
  /// one rank (more ranks: exit 2, not built yet). Throws core::InputError for faces the solver
  /// cannot treat. Not copyable: the solvers' fringe hooks point here.
  FlowSystem(const config::CaseConfig& c, const std::vector<grid::Block>& blocks, const flow::FlowParams& p);
  FlowSystem(const FlowSystem&) = delete;
  FlowSystem& operator=(const FlowSystem&) = delete;

  std::size_t size() const { return m_solvers.size(); }
  bool overset() const { return m_overset; }
  /// Block b as this rank holds it (a decomposed block: this rank's part) and its solver.
  grid::Block& block(std::size_t b) { return *m_blocks[b]; }
  const grid::Block& block(std::size_t b) const { return *m_blocks[b]; }
  flow::BlockSolver& solver(std::size_t b) { return *m_solvers[b]; }
  const flow::BlockSolver& solver(std::size_t b) const { return *m_solvers[b]; }
  /// This rank's hyperslab of block b in the snapshot's datasets.
  const io::Hyperslab& part(std::size_t b) const { return m_parts[b]; }
  /// "NAME ni nj nk; ..." of the whole grid: what a restart must find unchanged.
  const std::string& block_list() const { return m_block_list; }
  const flow::FlowParams& params() const { return m_p; }

  /// After the run moved its blocks (grid::Block::move): the solvers take the new placement and the
  /// overset blocks are connected where they are now (`when` names the moment in messages). Throws
  /// core::InputError when the blocks cannot be connected.
  void moved(const std::string& when);
  /// Connects overset blocks where they are (the start, without motion); nothing for one block.
  void connect(const std::string& when);

  /// Every block to the state f (uniform q0, or a field of x) at time t, the fringes filled.
  void initialize(const std::function<void(flow::BlockSolver&)>& set);

  /// One physical step of every block to t (overset: block after block in each sub-iteration, each
  /// reading its donors' latest values). Overset blocks converge as one system: its residual norm, every
  /// solved point of every block in one L2, falls by flow.residual_drop from its peak and the largest
  /// |div u| is below flow.divergence_tolerance (a quiet block's own relative residual does not hold
  /// the step back; docs/method.md, "The fly's step").
  /// `watch`, when given, sees every sub-iteration: its number, each block's own stats and the system's.
  using Watch = std::function<void(int, const std::vector<flow::IterationStats>&, const flow::IterationStats&)>;
  flow::IterationStats step(double dt, double t, const Watch& watch = {});
  /// Starts a steady solve; then iterate(it) is one pseudo-time iteration of every block, converged
  /// when the system's relative residual is below `tolerance`.
  void begin_steady();
  flow::IterationStats iterate(int it, double tolerance);
  void check_finite(const std::string& when) const;

  /// Kinetic energy over all blocks and ranks.
  double kinetic_energy() const;
  /// The blocks that enclose a solid (an O-grid's wall face): the walls whose forces are integrated.
  const std::vector<std::size_t>& solids() const { return m_solids; }
  /// The fluid's force on solid block b's wall with its torque about `about` (non-dimensional).
  forces::Wrench wall_forces(std::size_t b, const flow::Vec3& about) const;
  /// Where a sample point is read, and whether it must be located again at every sample (overset
  /// blocks move under fixed probes; a single block's probes follow it).
  Locator locator() const;
  bool relocate_samples() const { return m_overset; }
  /// The overset connectivity as last rebuilt (empty for one block).
  const overset::Connectivity& connectivity() const { return m_conn; }

 private:
  void decompose(const grid::Block& global, std::array<flow::FaceBc, 6> faces);
  void rebuild_connectivity(const std::string& when);
  void fill_fringe(std::size_t b, flow::BlockSolver& self) const;
  flow::IterationStats iterate_blocks(int it, std::vector<flow::ResidualScale>& scale, double& peak,
                                      std::vector<flow::IterationStats>* each = nullptr);
  /// step() by Newton-Krylov sub-iterations (flow.subiterations: newton_krylov; flow_newton.cpp).
  flow::IterationStats step_newton_krylov(double dt, double t, const Watch& watch);

  flow::FlowParams m_p;
  bool m_overset = false;
  std::vector<std::shared_ptr<grid::Block>> m_blocks;
  std::vector<std::unique_ptr<flow::BlockSolver>> m_solvers;
  std::vector<io::Hyperslab> m_parts;
  std::string m_block_list;
  std::vector<std::size_t> m_solids;
  std::vector<int> m_wall_face;                 ///< per block: the face of its solid's wall (-1: none)
  std::array<int, 3> m_locate_extra{0, 0, 0};   ///< a part's search reach into its upper ghosts
  std::shared_ptr<const grid::Block> m_initial_part;  ///< one block where it starts: its probes follow it
  std::vector<std::array<overset::Face, 6>> m_roles;
  overset::Connectivity m_conn;
  long m_generation = 0;  ///< counts the connectivity rebuilds
  /// Mass correction of a block enclosed by Dirichlet velocities (flow_system.cpp): its overset faces
  /// (none: not corrected), their area, and the normal velocity taken off their receivers so that the
  /// block's continuity residuals can sum to zero (reset at every step's start).
  std::vector<std::vector<int>> m_mass_faces;
  std::vector<std::array<flow::BcType, 6>> m_face_types;
  std::vector<double> m_mass_area, m_mass_delta;
  void setup_mass_correction();
  void update_mass_correction();
  void apply_mass_correction(std::size_t b, flow::BlockSolver& self) const;
  std::vector<flow::ResidualScale> m_steady_scale;
  double m_steady_peak = 0.0;
};

}  // namespace freeflight::app
