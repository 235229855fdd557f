// Quantities that follow from a validated case: reference scales, the paper's dimensionless groups
// (eqs. 1-3), the non-dimensional mass properties, run length and a memory estimate.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "freeflight/config/case_config.hpp"

namespace freeflight::config {

/// What the solver works with, derived once from the case (SI unless noted).
struct Derived {
  // Flier reference scales (paper eqs. 1-3); zero for other case types.
  double amplitude_rad = 0.0;      ///< Phi of the first cycle, rad
  double u_ref = 0.0;              ///< 2 Phi R f, m/s
  double reynolds = 0.0;           ///< c_m u_ref / nu (flow cases: fluid.reynolds)
  double reduced_frequency = 0.0;  ///< pi f c_m / u_ref
  double period = 0.0;             ///< T = 1/f, s
  double t_ref = 0.0;              ///< c_m / u_ref, s
  double mass_nd = 0.0;            ///< M / (rho c_m^3)
  double inertia_nd[3] = {0, 0, 0};  ///< J / (rho c_m^5)
  double gravity_nd = 0.0;         ///< g c_m / u_ref^2
  // Time stepping.
  double dt_case = 0.0;            ///< time step in the case's time unit: s (flier, rigid_body), t_ref (flow)
  double dt_flow = 0.0;            ///< time step of the flow solver, in t_ref (flier: dt_case / t_ref)
  std::int64_t steps = 0;          ///< steps this run will take (0 for steady cases)
  double end_time = 0.0;           ///< physical time at the end of the run
  double cycles = 0.0;             ///< wingbeat cycles at the end of the run (flier)
  // Grid.
  std::int64_t grid_points = 0;              ///< points over all blocks with known dims
  std::int64_t grid_points_with_ghosts = 0;  ///< the same including ghost layers
  double memory_bytes = 0.0;                 ///< estimate of the flow solver's memory, all ranks together
  double memory_bytes_every_rank = 0.0;      ///< overset: what every rank holds besides (all blocks' geometry, connectivity)
};

/// Doubles per grid point (ghosts included) assumed by the memory estimate: coordinates, metrics, area
/// vectors, face metrics, grid terms, three solution levels, residual, update, sweep work arrays, the
/// overset connectivity. Measured: the shipped fly peaks at 1 291-1 341 bytes per real point (VmHWM of
/// bench_fly_step), 1.25 real points per point with ghosts there: about 130 doubles; the estimate adds 5%.
inline constexpr int kDoublesPerPoint = 136;
/// Overset cases, solved in tiles (docs/parallel.md): doubles per point with ghosts of the tiles a rank
/// solves, and of every block, which every rank holds (geometry, the connectivity). Measured on the shipped
/// fly (peak RSS, 262 908 points, 337 400 with ghosts): 403 MiB on one rank, 315 and 266 MiB on two (158 519
/// and 104 389 points): about 95 + 66 doubles. Since the grid is moved into the run instead of copied and
/// fixed blocks store no grid velocities (18 Dec 2026, session 13), 12 steps from the tethered snapshot peak
/// at 427.9, 277.9, 220.6 and 201.7 MiB on the largest rank at 1-4 ranks (506.9, 348.5, 287.8, 268.3
/// before): a fit A + B/P gives A = 123 MiB held by every rank, 48 doubles per point. Since the cell finders
/// keep their cells' boxes in single precision and the blocks every rank holds for the searches keep only
/// coordinates and volumes (24 Dec 2026, session 14), 12 steps from the snapshot at step 75 peak at 410.6,
/// 252.3, 193.4 and 177.2 MiB (447.7, 287.7, 228.5, 212.1 before): A = 93 MiB, 36 doubles per point; the
/// estimate adds 5%. Since a fixed Cartesian block (the background) is held as its grid lines on every rank
/// (24 Dec 2026, session 15: grid::Block::lines_only), what every rank holds is counted in three parts: the
/// process itself (29.7 MiB for a two-block case of 3 300 points), 16 bytes per point of such a block (the
/// connectivity's iblank, solid owners and flags: 105 -> 13 bytes a point measured on a background 8x the
/// fly's) and 76 doubles per point of the other blocks (the fly at 1-4 ranks: 389.5, 230.7, 171.5, 156.1 MiB,
/// A = 71.8 MiB = 29.7 + 3.5 for its background + 72 doubles per point of its 66 859 with ghosts; +5%).
inline constexpr int kTileDoublesPerPoint = 100;
inline constexpr int kReplicatedDoublesPerPoint = 76;
inline constexpr double kEveryRankBaseBytes = 30.0 * 1024 * 1024;
inline constexpr int kLinesBytesPerPoint = 16;
/// Whether a block is held as grid lines on every rank (a fixed Cartesian block; app::build_grids).
bool held_as_lines(const BlockConfig& b);
/// flow.anderson_depth with far tiles: the share of the points that are mixed (the shipped fly's near tiles:
/// 90 753 of 262 908 points, 35%; the estimate takes 40%).
inline constexpr double kAndersonNearShare = 0.4;

/// Derives the quantities above from a case that passed validate(). Throws core::InputError, naming the keys,
/// when a derived quantity is not finite or outside what a run can take (issue 43 item 8): at most 1e9 steps
/// and a finite end time; Re in [1e-3, 1e8]; the flier's non-dimensional mass, inertia and gravity in
/// [1e-9, 1e12].
Derived derive(const CaseConfig& config);

/// Human-readable lines (with formulas and units) for the start of a run and --dry-run.
std::vector<std::string> describe(const CaseConfig& config, const Derived& derived);

}  // namespace freeflight::config
