// The pseudo-compressibility Navier-Stokes solver on one structured block (method.md A): node-based
// finite differences in conservative form, Roe flux-difference splitting with MUSCL (kappa) on the
// primitive variables, Laplacian viscous terms with cross derivatives, dual time stepping (BDF2 after
// a BDF1 start, or pseudo-time only for steady problems), LU-SGS sweeps with local pseudo-time steps.
// Every point carries an iblank; only field points are solved. Non-dimensional (rho = 1, nu = 1/Re).
//
// Status: one block (or one rank's part of it, through Coupling), fixed or in rigid motion; several
// blocks coupled by the overset module through Coupling::fringe, stepped together by the caller
// (begin_step, subiteration, end_step). Boundary types wall, farfield, inlet, outlet, slip, symmetry,
// periodic, overset and axis (the constructor refuses what it cannot do).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "freeflight/flow/flux.hpp"
#include "freeflight/grid/block.hpp"

namespace freeflight::flow {

/// Boundary types of a block face. kOverset: the face plane (and the receiver layers the overset
/// coupling marks inside it) takes interpolated values, its ghosts copy the face. kAxis (jmin or jmax
/// of an O-grid, i periodic with an odd point count): the grid lines meet half a cell beyond the face
/// plane, which is solved; the ghosts are the points half a turn round in i.
enum class BcType { kWall, kFarfield, kInlet, kOutlet, kSlip, kPeriodic, kHalo, kOverset, kAxis };

/// One face's condition (non-dimensional values).
struct FaceBc {
  BcType type = BcType::kFarfield;
  Vec3 velocity = Vec3::Zero();   ///< wall or inlet velocity
  double pressure = 0.0;          ///< farfield / outlet pressure
  double angular_frequency = 0.0; ///< > 0: velocity * cos(omega t)
};

/// The MUSCL slope limiter (kNone: the unlimited kappa scheme).
enum class Limiter { kNone, kMinmod, kVanAlbada };

/// The wall pressure condition: linear extrapolation from the interior along the grid line leaving the
/// wall (d2p/ds2 = 0; the default), dp/ds = -a_wall . s (the paper's), or dp/ds = 0.
enum class WallPressure { kExtrapolate, kAcceleration, kZeroGradient };

/// Numerical parameters.
struct FlowParams {
  double beta = 10.0;
  double cfl = 50.0;
  double nu = 0.01;  ///< 1 / Re
  double kappa = 1.0 / 3.0;
  double upwind = 1.0;  ///< factor on Roe's upwind dissipation (flow.upwind_dissipation)
  Limiter limiter = Limiter::kNone;
  int max_subiterations = 50;
  double residual_drop = 1e-3;
  double divergence_tolerance = 1e-4;
  WallPressure wall_pressure = WallPressure::kExtrapolate;
  /// The viscous coefficients nu S_d.S_e / V of a face with V the mean of its two points' volumes (the
  /// scheme before 25 Dec 2026) instead of the face's own cell S_d . (x_1 - x_0) (flow.viscous_volume).
  bool viscous_volume_of_points = false;
  /// The factor on the spectral radii of the LU-SGS splitting A+- = (A +- omega rho I) / 2 and its
  /// diagonal (1: the classical scheme, which is diagonally dominant).
  double lusgs_relaxation = 1.0;
  /// Overset systems (app::FlowSystem): sub-iterations of each block with a wall face per sub-iteration
  /// of the system, the extra ones with the receivers held.
  int wall_block_subiterations = 1;
  int far_tiles_every = 1;  ///< overset: tiles away from the other blocks sweep every n-th sub-iteration (app::FlowSystem)
  int anderson_depth = 0;   ///< overset, unsteady: Anderson mixing of the last n sub-iterations (0: off; app::FlowSystem)
  /// LU-SGS with the grid lines normal to the block's first wall face solved implicitly (lines.cpp).
  bool wall_normal_lines = false;
  /// Newton-Krylov sub-iterations (app::FlowSystem): GMRES vectors per Newton step and its tolerance.
  bool newton_krylov = false;
  /// Overset blocks enclosed by Dirichlet velocities shed their mass excess through their receivers
  /// (app::FlowSystem).
  bool mass_correction = true;
  bool mass_from_receiver_flux = false;  ///< the overset mass correction's rule (app::FlowSystem)
  int krylov_vectors = 20;
  double krylov_tolerance = 0.05;
};

/// Point classes of the overset method (design.md): solved, blanked out, or set from a donor.
enum Iblank : std::int8_t { kHole = 0, kField = 1, kFringe = -1 };

/// A rigid placement of a block (grid::Block::move): x = R x0 + p; grid velocity v + w x (x - p);
/// acceleration a + alpha x r + w x (w x r).
using RigidMotion = grid::RigidMotion;

/// How a block that is one rank's part of a decomposed block talks to the others (set by the caller,
/// which owns the MPI side; the flow module stays free of MPI). Default: a whole block on one rank.
struct Coupling {
  /// Fills the ghost layers of these arrays at kHalo faces from the neighbouring parts.
  std::function<void(const std::vector<std::vector<double>*>&)> exchange;
  /// In-place sums and maxima over all parts.
  std::function<void(double*, int)> sum, max;
  /// The decomposed case: the pressure-reference point of a closed domain is given (local index, if
  /// this part owns it) instead of found from the local faces.
  bool decomposed = false;
  std::optional<std::array<int, 3>> pressure_reference;
  /// Called after every sub-iteration's update (and after initialize/set_state/restore), before the
  /// boundary conditions: the overset coupling sets the fringe receivers (iblank = -1) here with
  /// BlockSolver::set_point. Holes (iblank = 0) are never read by a field point's stencil when every
  /// hole is wrapped in two layers of fringe points, as the overset module guarantees.
  std::function<void(class BlockSolver&)> fringe;
};

/// What one pseudo-time iteration or one physical step ended with.
struct IterationStats {
  int iterations = 0;
  std::array<double, 4> residual{};  ///< RMS of R*/V per equation (p, u, v, w) at the last iteration
  double relative_residual = 0.0;    ///< L2 of R*/V at the last iteration over its largest in the step
  double max_divergence = 0.0;       ///< max |div u| (the continuity residual / beta V)
  std::array<int, 3> worst{};        ///< where the divergence is largest
  bool converged = false;
  double points = 0.0;               ///< solved points the norms are over (all ranks)
  /// The L2 of R*/V with the continuity residual over beta: the norm relative_residual compares.
  double norm(double beta) const {
    return std::sqrt(residual[0] * residual[0] / (beta * beta) + residual[1] * residual[1] +
                     residual[2] * residual[2] + residual[3] * residual[3]);
  }
};

/// The references of a step's (or a steady solve's) residual norms: its first and its largest so far.
struct ResidualScale {
  double first = 0.0, peak = 0.0;
};

/// Solver state on one block.
class BlockSolver {
 public:
  /// A solver on a block owned by the caller (the run's geometry), which moves it (grid::Block::move)
  /// and then calls update_geometry(); the block must outlive the solver. Throws core::InputError for
  /// a face type this version cannot treat.
  BlockSolver(std::shared_ptr<grid::Block> block, const std::array<FaceBc, 6>& faces, const FlowParams& params,
              Coupling coupling = {});
  /// A solver on its own copy of `block` (a stand-alone block: set_motion moves it).
  BlockSolver(const grid::Block& block, const std::array<FaceBc, 6>& faces, const FlowParams& params,
              Coupling coupling = {});

  /// The pressure-reference point of a closed domain (no farfield or outlet face) of `dims` points:
  /// the middle of the first non-periodic face; nothing for an open domain.
  static std::optional<std::array<int, 3>> pressure_reference(const grid::Dims& dims,
                                                              const std::array<FaceBc, 6>& faces);

  /// Sets every point to q0 (and the previous time levels), then applies the boundary conditions.
  void initialize(const State& q0, double t);

  /// Sets every point (ghosts included) to f(x) at all time levels, e.g. an analytic initial field,
  /// then applies the boundary conditions.
  void set_state(const std::function<State(const Vec3&)>& f, double t);

  /// Takes the block's placement (after grid::Block::move) into the solver: the turned area vectors
  /// and the grid terms of the motion, built so that the discrete geometric conservation law holds
  /// exactly: k_t = -v.S - w.T with T_d = 1/2 [delta_d2(r^2 delta_d1 x) - delta_d1(r^2 delta_d2 x)]
  /// ~ r x S_d, r = x - p, whose divergence cancels term by term like the Thomas-Lombard metrics. In a
  /// decomposed block the halo ghosts' grid terms come from the neighbours (collective: every part
  /// calls it). Call before step().
  void update_geometry();
  /// The grid terms per direction (ghosts included), for a caller that fills the halo ghosts of a tile
  /// of a moving block from its neighbours after update_geometry(); then grid_terms_exchanged().
  std::vector<std::vector<double>*> grid_term_arrays() { return {&m_kt[0], &m_kt[1], &m_kt[2]}; }
  /// After the halo ghosts of grid_term_arrays() were filled: the face terms from them.
  void grid_terms_exchanged() { update_face_area_vectors(); }
  /// A stand-alone solver's block moved to `m` and update_geometry() (throws std::logic_error for a
  /// block the caller owns: move that block instead).
  void set_motion(const RigidMotion& m);

  /// Kinetic energy 1/2 sum |u|^2 V over the solved field points (each periodic seam point once).
  double kinetic_energy() const;

  /// One physical step to t_new = t + dt: sub-iterations until the residual has dropped by
  /// residual_drop and max |div u| < divergence_tolerance, or max_subiterations.
  IterationStats step(double dt, double t_new);

  /// The parts of step() for blocks stepped together (overset): begin_step sets the new time level's
  /// boundary values; subiteration(it, scale) is one pseudo-time iteration (it from 1; `scale` keeps
  /// the step's norms) with its norms, throwing core::DivergedError like step(); converged()
  /// applies step()'s test; end_step shifts the time levels. begin_steady() starts pseudo-time only.
  void begin_step(double dt, double t_new);
  void begin_steady();
  IterationStats subiteration(int it, ResidualScale& scale) { return measured_iteration(it, scale); }
  bool converged(const IterationStats& s) const {
    return s.relative_residual < m_p.residual_drop && s.max_divergence < m_p.divergence_tolerance;
  }
  void end_step();

  // The Newton-Krylov sub-iterations (app::FlowSystem runs one GMRES over every block; docs/method.md,
  // "The fly's step"). The unknowns are 4 per solved point (p, u, v, w), the solved points in index
  // order as keep_base() found them; residual vectors are scaled as the norms weigh them: R / V, the
  // continuity residual R / (beta V).
  std::size_t unknowns() const { return 4 * m_solved.size(); }
  /// Keeps the current state (every point) as the base of set_from_base, and lists the solved points.
  void keep_base();
  /// The state to base + eps dq at the solved points (dq packed; nullptr: the base) and the base's
  /// values everywhere else; then, once every block is set, refresh() fills halos, fringes and the
  /// boundary conditions.
  void set_from_base(const double* dq, double eps);
  void refresh();
  /// The residual of the step's equations at the current state (no pseudo-time term, no update) with
  /// its norms, judged like a sub-iteration's (throws core::DivergedError on a blow-up).
  IterationStats evaluate(int it, ResidualScale& scale);
  /// The last evaluated residual, scaled, packed into out[0 .. unknowns()).
  void scaled_residual(double* out) const;
  /// The LU-SGS sweeps as a preconditioner: prepare_preconditioner() linearises them at the current
  /// state; precondition(v, dq) is dq = M^-1 r for the scaled residual v (r = v unscaled).
  void prepare_preconditioner();
  void precondition(const double* v, double* dq);

  /// Primitive state at a point.
  State q(int i, int j, int k) const;
  /// Sets the state at a point of the current level (fringe receivers, from Coupling::fringe).
  void set_point(int i, int j, int k, const State& q);
  /// Sets the state at a point at every time level: a hole point the moving grids have uncovered.
  void set_point_all_levels(int i, int j, int k, const State& q);
  const grid::Block& block() const { return m_block; }
  /// The current level's arrays (p, u, v, w, ghosts included): what a halo exchange between tiles fills.
  std::vector<std::vector<double>*> state_arrays() { return {&m_q[0], &m_q[1], &m_q[2], &m_q[3]}; }
  /// The metric vector S_dir at a point where the block is now (it turns with a moving block; the
  /// block's own metrics stay those of its first position).
  Vec3 area_vector(int dir, int i, int j, int k) const {
    const std::size_t n = m_block.index(i, j, k);
    return {m_S[dir][0][n], m_S[dir][1][n], m_S[dir][2][n]};
  }
  /// The residual R (p, u, v, w; not divided by the volume) of the last iteration, before its update:
  /// what the norms measure (diagnostics).
  const std::array<std::vector<double>, 4>& residual() const { return m_res; }
  /// Whether point n (Block::index) is solved: not on a boundary face, and a field point.
  bool solved(std::size_t n) const { return m_active[n] != 0 && m_iblank[n] == kField; }
  double volume_at(std::size_t n) const { return m_vol[n]; }
  std::vector<std::int8_t>& iblank() { return m_iblank; }
  const std::vector<std::int8_t>& iblank() const { return m_iblank; }
  /// Component c (p, u, v, w) of the current (level 0) or previous (level 1) time level at the real
  /// points, i fastest: what a snapshot stores.
  std::vector<double> real_values(int level, int c) const;
  /// Previous time levels held (1: the next step is BDF1, 2: BDF2) and the time of the current level.
  int time_levels() const { return m_levels; }
  double time() const { return m_t; }
  /// Restores a stored state: `current` and `previous` as real_values() gives them (p, u, v, w), the
  /// time levels and the time; then fills the ghosts (exchange, boundary conditions) as a step does.
  /// Fringe receivers keep their stored values (Coupling::fringe is not called).
  void restore(const std::array<std::vector<double>, 4>& current, const std::array<std::vector<double>, 4>& previous,
               int levels, double t);
  /// Vorticity (x, y, z) at the real points, i fastest: central differences through the metrics
  /// (the ghosts' reflected values at boundaries).
  std::array<std::vector<double>, 3> vorticity() const;
  /// Throws core::DivergedError naming the worst point when the state at a field or fringe point is
  /// not finite (holes are not looked at).
  /// `when` names the moment in the message ("step 12").
  void check_finite(const std::string& when) const;

 private:
  void apply_bcs(double t);
  void compute_residual();
  void add_time_terms();
  IterationStats iterate();
  /// One iteration with its norms relative to the first (`first`, set at it = 1); throws
  /// core::DivergedError on a non-finite residual or a blow-up.
  IterationStats measured_iteration(int it, ResidualScale& scale);
  /// `s` relative to the step's peak (scale updated), with the blow-up and finiteness checks.
  IterationStats judged(int it, ResidualScale& scale, IterationStats s) const;
  /// RMS of R/V per equation and max |div u| over the solved points (all parts of a decomposed block).
  IterationStats residual_norms() const;
  void lusgs();
  /// The LU-SGS forward and backward sweeps of rhs_sign * rhs into m_dq (prepare_preconditioner first).
  void sweeps(const std::array<std::vector<double>, 4>& rhs, double rhs_sign);
  /// flow.wall_normal_lines: the block-tridiagonal factors of the lines along m_line_dir (from
  /// prepare_preconditioner) and the sweeps that solve those lines whole (lines.cpp).
  void factor_lines();
  void line_sweeps(const std::array<std::vector<double>, 4>& rhs, double rhs_sign);
  bool active(int i, int j, int k) const { return m_active[m_block.index(i, j, k)] != 0; }

  std::shared_ptr<grid::Block> m_shared;
  const grid::Block& m_block;  ///< *m_shared: read only here (its owner moves it)
  bool m_owns_block = false;
  std::array<FaceBc, 6> m_faces;
  FlowParams m_p;
  std::array<std::vector<double>, 4> m_q, m_qn, m_qnm1, m_res, m_dq;
  std::array<std::array<std::vector<double>, 3>, 3> m_S;  ///< area vectors per direction, ghosts filled
  std::array<std::vector<double>, 3> m_kt;                ///< grid terms per direction
  std::array<std::array<std::vector<double>, 3>, 3> m_face_S;  ///< [d][c]: mean area vector of the face p, p+e_d
  std::array<std::array<std::vector<double>, 3>, 3> m_face_g;  ///< [d][e]: nu S_d.S_e / V at that face
  std::array<std::vector<double>, 3> m_face_kt;                ///< [d]: the mean grid term of that face
  std::array<std::vector<double>, 4> m_work_flux;              ///< one row of face fluxes (compute_residual)
  std::vector<double> m_vol;
  std::vector<std::int8_t> m_iblank, m_active;
  std::array<bool, 3> m_periodic{false, false, false};
  double m_t = 0.0, m_dt = 0.0;
  int m_levels = 0;  ///< previous time levels available (BDF1 with one, BDF2 with two)
  Coupling m_coupling;
  void fill_ghost_band(std::vector<double>& a) const;
  void mirror_axis_ghosts(std::vector<double>& a, double sign) const;  ///< axis ghosts = sign * source
  void update_face_area_vectors();  ///< m_face_S from the node area vectors
  void exchange_q();
  void exchange_q_and_fringes();
  std::string nonfinite_residual_point() const;  ///< where the residual first is not finite, for messages
  std::vector<double> m_work_rho_sum, m_work_diag_p, m_work_diag_u;
  /// nu |S_d|^2 / V per direction and point, and 2 sum_d of it: the viscous spectral radii, which change
  /// only with the placement (update_viscous_radii).
  std::array<std::vector<double>, 3> m_visc;
  std::vector<double> m_visc_sum;
  void update_viscous_radii();
  std::array<std::vector<double>, 3> m_work_rho;
  std::vector<std::int8_t> m_work_solved;              ///< solved(p), as prepare_preconditioner found it
  std::array<std::vector<double>, 8> m_work_terms;     ///< a row's neighbour terms across rows and planes
  int m_line_dir = -1;  ///< the direction of the implicit lines (the first wall face's), -1: point sweeps
  /// Per point along the lines (4x4, column-major): the inverse pivot S^-1 of the block Thomas algorithm.
  std::vector<std::array<double, 16>> m_line_sinv;
  std::vector<std::size_t> m_solved;                    ///< Newton-Krylov: the solved points (keep_base)
  std::array<std::vector<double>, 4> m_base, m_work_rhs;  ///< Newton-Krylov: the base state, a sweep's rhs
  std::size_t m_pressure_reference = static_cast<std::size_t>(-1);  ///< point where p = 0 in a closed domain
};

}  // namespace freeflight::flow
