#include "freeflight/app/flow_system.hpp"

#include "freeflight/app/snapshots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "freeflight/core/error.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/core/progress.hpp"
#include "freeflight/grid/locate.hpp"
#include "freeflight/parallel/environment.hpp"

namespace freeflight::app {
namespace {

constexpr const char* kFaceNames[6] = {"imin", "imax", "jmin", "jmax", "kmin", "kmax"};

std::array<const config::BoundaryConfig*, 6> faces_of(const config::BlockConfig& b) {
  const auto& bs = b.boundaries;
  return {&bs.imin, &bs.imax, &bs.jmin, &bs.jmax, &bs.kmin, &bs.kmax};
}

overset::Face face_role(config::BoundaryType t) {
  switch (t) {
    case config::BoundaryType::kWall: return overset::Face::kWall;
    case config::BoundaryType::kOverset: return overset::Face::kOverset;
    case config::BoundaryType::kAxis: return overset::Face::kAxis;
    default: return overset::Face::kOther;
  }
}


}  // namespace

flow::FaceBc face_bc(const config::BoundaryConfig& b, const std::string& where) {
  flow::FaceBc f;
  switch (config::boundary_type(b)) {
    case config::BoundaryType::kWall: f.type = flow::BcType::kWall; break;
    case config::BoundaryType::kFarfield: f.type = flow::BcType::kFarfield; break;
    case config::BoundaryType::kInlet: f.type = flow::BcType::kInlet; break;
    case config::BoundaryType::kOutlet: f.type = flow::BcType::kOutlet; break;
    case config::BoundaryType::kSlip:
    case config::BoundaryType::kSymmetry: f.type = flow::BcType::kSlip; break;
    case config::BoundaryType::kPeriodic: f.type = flow::BcType::kPeriodic; break;
    case config::BoundaryType::kOverset: f.type = flow::BcType::kOverset; break;
    case config::BoundaryType::kAxis: f.type = flow::BcType::kAxis; break;
    default:
      throw core::InputError(
          fmt::format("{}: boundary type '{}' is not implemented yet in the flow solver", where, b.type));
  }
  f.velocity = flow::Vec3(b.velocity[0], b.velocity[1], b.velocity[2]);
  f.pressure = b.pressure;
  f.angular_frequency = b.angular_frequency;
  return f;
}

flow::FlowParams flow_params(const config::FlowConfig& fc, double reynolds) {
  flow::FlowParams p;
  p.beta = fc.beta;
  p.cfl = fc.cfl_tau;
  p.nu = 1.0 / reynolds;
  p.kappa = fc.muscl_kappa;
  p.upwind = fc.upwind_dissipation;
  switch (config::limiter(fc)) {
    case config::Limiter::kMinmod: p.limiter = flow::Limiter::kMinmod; break;
    case config::Limiter::kVanAlbada: p.limiter = flow::Limiter::kVanAlbada; break;
    default: p.limiter = flow::Limiter::kNone;
  }
  p.max_subiterations = static_cast<int>(fc.max_subiterations);
  p.residual_drop = fc.residual_drop;
  p.divergence_tolerance = fc.divergence_tolerance;
  p.newton_krylov = config::subiterations(fc) == config::SubIterations::kNewtonKrylov;
  p.krylov_vectors = static_cast<int>(fc.krylov_vectors);
  p.krylov_tolerance = fc.krylov_tolerance;
  p.mass_correction = fc.mass_correction;
  p.mass_from_receiver_flux = config::mass_correction_rule(fc) == config::MassCorrectionRule::kReceiverFlux;
  p.lusgs_relaxation = fc.lusgs_relaxation;
  p.wall_block_subiterations = static_cast<int>(fc.wall_block_subiterations);
  p.far_tiles_every = static_cast<int>(fc.far_tiles_every);
  p.anderson_depth = static_cast<int>(fc.anderson_depth);
  p.wall_normal_lines = fc.wall_normal_lines;
  p.viscous_volume_of_points = config::viscous_volume(fc) == config::ViscousVolume::kPointMean;
  switch (config::wall_pressure(fc)) {
    case config::WallPressure::kAcceleration: p.wall_pressure = flow::WallPressure::kAcceleration; break;
    case config::WallPressure::kZeroGradient: p.wall_pressure = flow::WallPressure::kZeroGradient; break;
    default: p.wall_pressure = flow::WallPressure::kExtrapolate;
  }
  return p;
}

FlowSystem::FlowSystem(const config::CaseConfig& c, std::vector<grid::Block> blocks, const flow::FlowParams& p)
    : m_p(p), m_overset(blocks.size() > 1), m_block_list(app::block_list(blocks)) {
  const std::size_t nb = blocks.size();
  if (c.flow) m_initial = {c.flow->initial_pressure, c.flow->initial_velocity[0], c.flow->initial_velocity[1],
                           c.flow->initial_velocity[2]};
  std::vector<std::array<flow::FaceBc, 6>> fbc(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const auto f = faces_of(c.grid->blocks[b]);
    std::array<overset::Face, 6> roles{};
    for (int m = 0; m < 6; ++m) {
      const std::string where = fmt::format("grid.blocks[{}].boundaries.{}", b, kFaceNames[m]);
      fbc[b][m] = face_bc(*f[m], where);
      roles[m] = face_role(config::boundary_type(*f[m]));
      if (!m_overset && fbc[b][m].type == flow::BcType::kOverset) {
        throw core::InputError(fmt::format("{}: an overset face needs another block to take its values from", where));
      }
    }
    m_roles.push_back(roles);
    m_face_types.push_back({fbc[b][0].type, fbc[b][1].type, fbc[b][2].type, fbc[b][3].type, fbc[b][4].type, fbc[b][5].type});
    const bool solid = overset::encloses_solid({&blocks[b], roles});
    if (solid) m_solids.push_back(b);
    int wall = -1;
    for (int m = 0; m < 6 && solid; ++m)
      if (roles[m] == overset::Face::kWall) wall = wall < 0 ? m : wall;
    m_wall_face.push_back(wall);
    const grid::Dims gn = blocks[b].dims();
    m_global_dims.push_back({gn.ni, gn.nj, gn.nk});
  }
  if (!m_overset) {
    decompose(std::move(blocks[0]), fbc[0]);
    return;
  }
  for (auto& b : blocks) m_blocks.push_back(std::make_shared<grid::Block>(std::move(b)));
  blocks.clear();
  make_tiles(c, fbc);
  if (p.newton_krylov && p.mass_correction) {
    core::logger().warn("flow.subiterations = newton_krylov runs these overset blocks without flow.mass_correction (the "
                        "two are not combined yet; docs/method.md, \"The fly's step\"): their sub-iterations may stall");
  }
}

/// A single block cut into parts along its non-periodic directions; the parts exchange two ghost
/// layers and their norms; LU-SGS sweeps each part with lagged halo values.
void FlowSystem::decompose(grid::Block global, std::array<flow::FaceBc, 6> faces) {
  if (global.lines_only() && parallel::world_size() == 1) {  // solved whole: with arrays
    const grid::Dims n = global.dims();
    global = grid::cut(global, {0, 0, 0}, {n.ni, n.nj, n.nk});
  }
  auto local = std::make_shared<grid::Block>(std::move(global));
  flow::Coupling coupling;
  io::Hyperslab part;
  const grid::Dims n = local->dims();
  part.global = part.count = {n.ni, n.nj, n.nk};
  if (parallel::world_size() > 1) {
    const std::array<bool, 3> splittable{faces[0].type != flow::BcType::kPeriodic,
                                         faces[2].type != flow::BcType::kPeriodic,
                                         faces[4].type != flow::BcType::kPeriodic};
    if (faces[2].type == flow::BcType::kAxis || faces[3].type == flow::BcType::kAxis) {
      throw core::InputError("a block with an axis face cannot be split over ranks yet; run it on one rank");
    }
    const auto reference = flow::BlockSolver::pressure_reference(n, faces);
    const parallel::Decomposition dec = parallel::decompose({n.ni, n.nj, n.nk}, splittable, 4);
    grid::Block mine = grid::cut(*local, dec.begin, dec.end);
    *local = std::move(mine);
    for (int f = 0; f < 6; ++f) {
      if (dec.neighbour[f] >= 0) faces[f].type = flow::BcType::kHalo;
      if (f % 2 == 1 && dec.neighbour[f] >= 0) m_locate_extra[f / 2] = 1;
    }
    const grid::Dims ln = local->dims();
    const parallel::PartExchange e =
        parallel::part_exchange(std::make_shared<parallel::Halo>(dec, std::array<int, 3>{ln.ni, ln.nj, ln.nk}, local->ghosts()));
    coupling.exchange = e.exchange;
    coupling.sum = e.sum;
    coupling.max = e.max;
    coupling.decomposed = true;
    if (reference) {
      bool mine = true;
      std::array<int, 3> l{};
      for (int a = 0; a < 3; ++a) {
        mine = mine && (*reference)[a] >= dec.begin[a] && (*reference)[a] < dec.end[a];
        l[a] = (*reference)[a] - dec.begin[a];
      }
      if (mine) coupling.pressure_reference = l;
    }
    part.count = {ln.ni, ln.nj, ln.nk};
    part.begin = {dec.begin[0], dec.begin[1], dec.begin[2]};
    core::logger().info("decomposition: {} x {} x {} ranks; this rank's part {} x {} x {} points", dec.dims[0],
                        dec.dims[1], dec.dims[2], ln.ni, ln.nj, ln.nk);
  }
  m_initial_part = std::make_shared<const grid::Block>(*local);
  m_blocks.push_back(local);
  LocalTile lt;
  lt.grid = local;
  lt.begin = part.begin;
  lt.part = part;
  lt.solver = std::make_unique<flow::BlockSolver>(local, faces, m_p, coupling);
  m_whole.assign(1, 0);
  m_local.push_back(std::move(lt));
}

std::vector<flow::BlockSolver*> FlowSystem::local_solvers() const {
  std::vector<flow::BlockSolver*> out;
  for (const auto& t : m_local) out.push_back(t.solver.get());
  return out;
}

const flow::BlockSolver& FlowSystem::block_solver(std::size_t b) const {
  if (b >= m_whole.size() || m_whole[b] < 0) {
    throw core::Error(core::ExitCode::kInternal,
                      fmt::format("block '{}' is not solved whole on this rank (a bug)", m_blocks.at(b)->name()));
  }
  return *m_local[static_cast<std::size_t>(m_whole[b])].solver;
}

flow::BlockSolver& FlowSystem::block_solver(std::size_t b) {
  return const_cast<flow::BlockSolver&>(static_cast<const FlowSystem&>(*this).block_solver(b));
}

int FlowSystem::time_levels() const {
  double levels = m_local.empty() ? 0.0 : double(m_local[0].solver->time_levels());
  parallel::max_all(&levels, 1);
  return static_cast<int>(levels);
}

void FlowSystem::move_block(std::size_t b, const grid::RigidMotion& m) {
  m_blocks[b]->move(m);  // its kept cell finder and solid follow it (overset::Placement)
  for (auto& t : m_local)
    if (t.block == b && t.grid != m_blocks[b]) t.grid->move(m);
}

void FlowSystem::moved(const std::string& when) {
  for (auto& t : m_local)
    if (t.grid->moving()) t.solver->update_geometry();
  // A moving block cut into tiles: the grid terms of a tile's halo ghosts are its neighbours' (collective).
  bool cut_moving = false;
  for (std::size_t b = 0; b < size() && m_overset; ++b)
    cut_moving = cut_moving || (m_blocks[b]->moving() && m_tiles_of_block[b].size() > 1);
  if (cut_moving) {
    std::vector<std::vector<std::vector<double>*>> arrays(m_tiles.size());
    for (auto& t : m_local) arrays[static_cast<std::size_t>(t.index)] = t.solver->grid_term_arrays();
    m_halo->exchange(arrays);
    for (auto& t : m_local)
      if (t.grid->moving()) t.solver->grid_terms_exchanged();
  }
  connect(when);
}

void FlowSystem::connect(const std::string& when) {
  if (m_overset) rebuild_connectivity(when);
}

void FlowSystem::rebuild_connectivity(const std::string& when) {
  const bool first = m_conn.iblank.empty();
  std::vector<overset::BlockView> views;
  for (std::size_t n = 0; n < size(); ++n) views.push_back({m_blocks[n].get(), m_roles[n]});
  overset::Options o;
  if (!first) o.previous = &m_conn;
  // Every rank holds every block: the searches are split over the ranks and their results shared.
  o.split = {parallel::world_rank(), parallel::world_size(), parallel::all_gather};
  o.searches = &m_searches;  // every block keeps its cell finder and solid, carried along as it moves rigidly
  overset::Connectivity next = overset::connect(views, o);
  if (!first) {
    m_change = overset::change(m_conn, next);
    core::logger().debug("overset {}: {} points changed iblank (to field {}, fringe {}, hole {}), {} receivers changed "
                         "donor block", when, m_change.to_field + m_change.to_fringe + m_change.to_hole,
                         m_change.to_field, m_change.to_fringe, m_change.to_hole, m_change.donor_block);
  }
  m_conn = std::move(next);
  ++m_generation;
  if (!m_conn.problems.empty()) {
    std::string list;
    for (std::size_t m = 0; m < std::min<std::size_t>(m_conn.problems.size(), 5); ++m) {
      const auto& pr = m_conn.problems[m];
      list += fmt::format("\n  block '{}' point ({}, {}, {}) (1-based): {}", m_blocks[pr.block]->name(),
                          pr.point[0] + 1, pr.point[1] + 1, pr.point[2] + 1, pr.what);
    }
    throw core::InputError(
        fmt::format("the overset grids cannot be connected {} ({} points):{}\nthe blocks must overlap by a "
                    "few cells of the coarser block, and a component's outer faces must lie inside another block "
                    "(docs/overset.md)",
                    when, m_conn.problems.size(), list));
  }
  // Each tile's iblank is its box of the block's (ghost layers included).
  for (auto& t : m_local) {
    const grid::Block& whole = *m_blocks[t.block];
    const grid::Block& g = *t.grid;
    std::vector<std::int8_t>& ib = t.solver->iblank();
    const int gh = g.ghosts();
    const grid::Dims n = g.dims();
    for (int k = -gh; k < n.nk + gh; ++k)
      for (int j = -gh; j < n.nj + gh; ++j)
        for (int i = -gh; i < n.ni + gh; ++i)
          ib[g.index(i, j, k)] = m_conn.iblank[t.block][whole.index(i + t.begin[0], j + t.begin[1], k + t.begin[2])];
  }
  m_routes = routes(m_conn.receivers);
  find_far_tiles(first);
  const std::vector<Route> revived = routes(m_conn.revived);
  const std::vector<flow::State> values = donor_values(revived);
  for (std::size_t r = 0; r < revived.size(); ++r) {
    const int l = m_local_of_tile[static_cast<std::size_t>(revived[r].to)];
    if (l < 0) continue;
    const auto& p = revived[r].point;
    m_local[static_cast<std::size_t>(l)].solver->set_point_all_levels(p[0], p[1], p[2], values[r]);
  }
  auto& log = core::logger();
  if (first) {
    for (const auto& line : overset::summary(views, m_conn)) log.info("overset: {}", line);
  }
  long long partial = 0, relay = 0;
  for (const auto& n : m_conn.counts) partial += n.partial, relay += n.relay;
  if (partial > 0) log.debug("overset {}: {} receivers from partial donors", when, partial);
  if (relay > 0) log.debug("overset {}: {} covered holes relay to receivers without another donor", when, relay);
  if (m_conn.stale > 0) {
    log.warn("overset {}: {} points came out of holes with no donor and keep their old values", when, m_conn.stale);
  }
}

void FlowSystem::initialize(const std::function<void(flow::BlockSolver&)>& set) {
  for (auto& t : m_local) set(*t.solver);
  // Overset: twice, so that receivers whose donor cells hold receivers see them set.
  for (int pass = 0; pass < (m_overset ? 2 : 0); ++pass) refresh_all();
}

/// One pseudo-time iteration of every tile (each reading its receivers and ghost layers as the last
/// exchange left them), then the exchange: per equation the largest RMS over the blocks, the largest
/// |div u|, and the system's norm (every solved point of every block in one L2) relative to its peak
/// `peak` (updated). Tiles do not read each other's updates within an iteration, so where they are
/// solved does not change the result.
flow::IterationStats FlowSystem::iterate_blocks(int it, std::vector<flow::ResidualScale>& scale, double& peak,
                                                std::vector<flow::IterationStats>* each) {
  std::vector<flow::IterationStats> local;
  std::string failure;
  const double start = core::wall_seconds();
  if (m_anderson_on) anderson_pack(m_anderson_x);
  m_tile_seconds.resize(m_local.size(), 0.0);
  m_tile_sweeps.resize(m_local.size(), 0);
  m_last_stats.resize(m_local.size());
  for (std::size_t t = 0; t < m_local.size() && failure.empty(); ++t) {
    if (!takes_subiteration(t, it)) {
      local.push_back(m_last_stats[t]);  // a far tile between its sub-iterations: its last norms
      continue;
    }
    const double tile_start = core::wall_seconds();
    try {
      flow::BlockSolver& s = *m_local[t].solver;
      local.push_back(s.subiteration(it, scale[t]));
      m_last_stats[t] = local.back();
      // A body-fitted block repeats its sub-iteration with its receivers held (flow.wall_block_subiterations);
      // the norms are the first one's, the blow-up check runs on each.
      const int repeats = m_overset && m_wall_face[m_local[t].block] >= 0 ? m_p.wall_block_subiterations : 1;
      for (int extra = 1; extra < repeats; ++extra) {
        flow::ResidualScale own_scale = scale[t];
        s.subiteration(it, own_scale);
      }
      m_tile_sweeps[t] += repeats;
    } catch (const core::DivergedError& e) {
      failure = e.what();
    }
    m_tile_seconds[t] += core::wall_seconds() - tile_start;
  }
  if (!m_overset) {
    if (!failure.empty()) throw core::DivergedError(failure);
    if (each) *each = local;
    return system_stats(local, it, m_p.beta, peak);
  }
  const double swept = core::wall_seconds();
  m_seconds[0] += swept - start;
  agree(failure);
  if (m_anderson_on) update_mass_correction(), anderson_mix();  // the mix includes the corrections' update
  refresh_all();
  flow::IterationStats all = gather_stats(local, it, peak, each);
  m_seconds[1] += core::wall_seconds() - swept;
  return all;
}

void CapWatch::record(const flow::IterationStats& st, const std::string& what) {
  ++m_steps;
  if (st.converged) return;
  if (m_capped++ == 0) {
    core::logger().warn(
        "{} ended at the sub-iteration cap (flow.max_subiterations = {}) with the residual at {:.2e} of its peak "
        "(flow.residual_drop = {:.2g}) and max |div u| = {:.2e} (flow.divergence_tolerance = {:.2g}); its solution and "
        "forces carry that error (docs/method.md, \"The fly's step\"); further such steps are counted in the final report",
        what, m_p.max_subiterations, st.relative_residual, m_p.residual_drop, st.max_divergence, m_p.divergence_tolerance);
  }
  m_worst_residual = std::max(m_worst_residual, st.relative_residual);
  m_worst_divergence = std::max(m_worst_divergence, st.max_divergence);
}

void CapWatch::report() const {
  if (m_capped == 0) return;
  core::logger().warn("{} of {} steps ended at the sub-iteration cap ({}) without reaching the tolerances: the largest "
                      "residual left {:.2e} of its peak, the largest max |div u| {:.2e}",
                      m_capped, m_steps, m_p.max_subiterations, m_worst_residual, m_worst_divergence);
}

flow::IterationStats system_stats(const std::vector<flow::IterationStats>& each, int it, double beta, double& peak) {
  flow::IterationStats all;
  double sq = 0.0;
  for (std::size_t b = 0; b < each.size(); ++b) {
    const flow::IterationStats& st = each[b];
    const double n = st.norm(beta);
    sq += st.points * n * n;
    all.points += st.points;
    for (int v = 0; v < 4; ++v) all.residual[v] = std::max(all.residual[v], st.residual[v]);
    if (b == 0 || st.max_divergence > all.max_divergence) all.max_divergence = st.max_divergence, all.worst = st.worst;
  }
  const double system = std::sqrt(sq / std::max(all.points, 1.0));
  peak = std::max(peak, system);
  all.relative_residual = peak > 0 ? system / peak : 0.0;
  all.iterations = it;
  return all;
}

flow::IterationStats FlowSystem::step(double dt, double t, const Watch& watch) {
  if (m_p.newton_krylov) return step_newton_krylov(dt, t, watch);
  if (!m_overset && !watch) return m_local[0].solver->step(dt, t);
  for (auto& lt : m_local) lt.solver->begin_step(dt, t);
  setup_mass_correction();  // at every step: the faces' area where the blocks are now, the correction 0
  begin_anderson();
  std::vector<flow::ResidualScale> scale(m_local.size());
  std::vector<flow::IterationStats> each;
  double peak = 0.0;
  flow::IterationStats all;
  for (int it = 1; it <= m_p.max_subiterations; ++it) {
    all = iterate_blocks(it, scale, peak, watch ? &each : nullptr);
    if (!m_anderson_on) update_mass_correction();
    all.converged = all.relative_residual < m_p.residual_drop && all.max_divergence < m_p.divergence_tolerance;
    if (watch) watch(it, each, all);
    if (all.converged) break;
  }
  for (auto& lt : m_local) lt.solver->end_step();
  m_anderson_on = false;  // steady iterations and Newton-Krylov steps are not mixed
  return all;
}

void FlowSystem::begin_steady() {
  m_anderson_on = false;  // also after a step that ended by an exception
  for (auto& lt : m_local) lt.solver->begin_steady();
  setup_mass_correction();
  m_steady_scale.assign(m_local.size(), {});
  m_steady_peak = 0.0;
}

flow::IterationStats FlowSystem::iterate(int it, double tolerance) {
  flow::IterationStats all = iterate_blocks(it, m_steady_scale, m_steady_peak);
  update_mass_correction();
  all.converged = tolerance > 0 ? all.relative_residual < tolerance
                                : all.relative_residual < m_p.residual_drop && all.max_divergence < m_p.divergence_tolerance;
  return all;
}

void FlowSystem::check_finite(const std::string& when) const {
  std::string failure;
  try {
    for (const auto& lt : m_local) lt.solver->check_finite(when);
  } catch (const core::DivergedError& e) {
    failure = e.what();
  }
  if (!m_overset) {
    if (!failure.empty()) throw core::DivergedError(failure);
    return;
  }
  agree(failure);
}

double FlowSystem::kinetic_energy() const {
  if (!m_overset) {
    double ke = m_local[0].solver->kinetic_energy();
    parallel::sum_all(&ke, 1);
    return ke;
  }
  // One slot per tile, summed in tile order: the same at any rank count.
  std::vector<double> slots(m_tiles.size(), 0.0);
  for (const auto& lt : m_local) slots[static_cast<std::size_t>(lt.index)] = lt.solver->kinetic_energy();
  parallel::sum_all(slots.data(), static_cast<int>(slots.size()));
  double ke = 0.0;
  for (double v : slots) ke += v;
  return ke;
}

std::vector<forces::Wrench> FlowSystem::wall_forces(const flow::Vec3& about) const {
  constexpr int kSlot = 10;
  // One slot per tile (a solid's block may be cut along its wall), summed in tile order.
  const std::size_t tiles = m_overset ? m_tiles.size() : 1;
  std::vector<double> slots(kSlot * tiles, 0.0);
  for (const auto& lt : m_local) {
    const int face = m_wall_face[lt.block];
    if (face < 0) continue;
    const forces::Wrench w = forces::integrate(*lt.solver, face, m_p.nu, about);
    double* s = slots.data() + kSlot * static_cast<std::size_t>(lt.index);
    for (int a = 0; a < 3; ++a) s[a] = w.pressure[a], s[3 + a] = w.viscous[a], s[6 + a] = w.torque[a];
    s[9] = w.area;
  }
  if (m_overset) parallel::sum_all(slots.data(), static_cast<int>(slots.size()));  // one rank per slot: exact
  std::vector<forces::Wrench> out(m_solids.size());
  for (std::size_t m = 0; m < m_solids.size(); ++m) {
    const std::vector<int> own = m_overset ? m_tiles_of_block[m_solids[m]] : std::vector<int>{0};
    for (int t : own) {
      const double* s = slots.data() + kSlot * static_cast<std::size_t>(t);
      out[m].pressure += flow::Vec3(s[0], s[1], s[2]);
      out[m].viscous += flow::Vec3(s[3], s[4], s[5]);
      out[m].torque += flow::Vec3(s[6], s[7], s[8]);
      out[m].area += s[9];
    }
  }
  return out;
}

Locator FlowSystem::locator() const {
  if (!m_overset) {
    const std::shared_ptr<const grid::Block> b = m_initial_part;
    const std::array<int, 3> extra = m_locate_extra;
    return [b, extra](const flow::Vec3& x) -> std::optional<std::pair<int, overset::Donor>> {
      const auto cp = grid::locate(*b, x, extra);
      if (!cp) return std::nullopt;
      overset::Donor d;
      d.weights = cp->weights();
      for (int m = 0; m < 8; ++m)
        d.nodes[m] = {cp->cell[0] + (m & 1), cp->cell[1] + ((m >> 1) & 1), cp->cell[2] + ((m >> 2) & 1)};
      return std::make_pair(0, d);
    };
  }
  // The cell finders of the blocks where they are, remade after each rebuild (the blocks moved).
  struct Cache {
    long generation = -1;
    std::vector<overset::CellFinder> finders;
  };
  auto cache = std::make_shared<Cache>();
  return [this, cache](const flow::Vec3& x) -> std::optional<std::pair<int, overset::Donor>> {
    if (cache->generation != m_generation) {
      cache->finders.clear();
      for (std::size_t n = 0; n < size(); ++n) cache->finders.emplace_back(overset::BlockView{m_blocks[n].get(), m_roles[n]});
      cache->generation = m_generation;
    }
    std::optional<overset::Receiver> best;
    for (std::size_t n = 0; n < size(); ++n) {
      auto d = cache->finders[n].find(x);
      if (!d) continue;
      const grid::Block& b = *m_blocks[n];
      bool hole = false;
      double vol = 0.0;
      for (const auto& q : d->nodes) {
        hole = hole || m_conn.iblank[n][b.index(q[0], q[1], q[2])] == overset::kHole;
        vol += b.volume(q[0], q[1], q[2]);
      }
      d->volume = vol / 8.0;
      d->block = static_cast<int>(n);
      if (!hole && (!best || d->volume < best->donor.volume)) best = overset::Receiver{0, {0, 0, 0}, *d};
    }
    if (!best) return std::nullopt;
    // This rank's tile that holds the cell, if any.
    best->block = best->donor.block;
    best->point = best->donor.nodes[0];
    const Route r = routes({*best})[0];
    const int l = m_local_of_tile[static_cast<std::size_t>(r.from)];
    if (l < 0) return std::nullopt;
    return std::make_pair(l, r.donor);
  };
}

}  // namespace freeflight::app
