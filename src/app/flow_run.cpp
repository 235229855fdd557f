#include "freeflight/app/flow_run.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>

#include "freeflight/core/error.hpp"
#include "freeflight/core/files.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/core/progress.hpp"
#include "freeflight/core/signals.hpp"
#include "freeflight/app/flow_parts.hpp"
#include "freeflight/app/snapshots.hpp"
#include "freeflight/io/snapshot.hpp"
#include "freeflight/flow/solver.hpp"
#include "freeflight/forces/surface.hpp"
#include "freeflight/grid/locate.hpp"
#include "freeflight/overset/connectivity.hpp"
#include "freeflight/io/timeseries.hpp"
#include "freeflight/parallel/decomposition.hpp"
#include "freeflight/parallel/environment.hpp"

namespace freeflight::app {
namespace {

/// Interpolation of the solution at fixed points. In a decomposed run each point is taken from the
/// lowest rank whose part (with one ghost cell towards its upper neighbours) holds it.
class Sampler {
 public:
  /// Located once (`relocate` false: where the locator's blocks are) or at every sample (the points
  /// stay fixed in space while overset blocks move).
  Sampler(const Locator& locate, std::vector<flow::Vec3> points, const std::string& what, bool relocate)
      : m_points(std::move(points)), m_cells(m_points.size()), m_owner(m_points.size()), m_what(what) {
    if (relocate) m_locate = locate;
    place(locate);
  }
  /// (p, u, v, w) at every point, on every rank.
  std::vector<flow::State> sample(const Solvers& s) {
    if (m_locate) place(m_locate);
    std::vector<double> values(4 * m_points.size(), 0.0);
    for (std::size_t m = 0; m < m_points.size(); ++m) {
      if (-m_owner[m] != parallel::world_rank() || !m_cells[m]) continue;
      const auto& [b, donor] = *m_cells[m];
      const flow::BlockSolver& bs = *s[static_cast<std::size_t>(b)];
      const flow::State q = overset::interpolate(donor, [&](int i, int j, int k) { return bs.q(i, j, k); });
      for (int v = 0; v < 4; ++v) values[4 * m + v] = q[v];
    }
    parallel::sum_all(values.data(), static_cast<int>(values.size()));
    std::vector<flow::State> out(m_points.size());
    for (std::size_t m = 0; m < m_points.size(); ++m) out[m] = flow::State(values[4 * m], values[4 * m + 1], values[4 * m + 2], values[4 * m + 3]);
    return out;
  }
  const std::vector<flow::Vec3>& points() const { return m_points; }

 private:
  void place(const Locator& locate) {
    for (std::size_t m = 0; m < m_points.size(); ++m) {
      m_cells[m] = locate(m_points[m]);
      m_owner[m] = m_cells[m] ? -static_cast<double>(parallel::world_rank()) : -1e9;
    }
    parallel::max_all(m_owner.data(), static_cast<int>(m_owner.size()));
    for (std::size_t m = 0; m < m_points.size(); ++m) {
      if (m_owner[m] <= -1e9) {
        throw core::InputError(fmt::format("{}: point ({}, {}, {}) lies outside the grid (or only in holes)", m_what,
                                           m_points[m].x(), m_points[m].y(), m_points[m].z()));
      }
    }
  }
  std::vector<flow::Vec3> m_points;
  std::vector<std::optional<std::pair<int, overset::Donor>>> m_cells;
  std::vector<double> m_owner;
  std::string m_what;
  Locator m_locate;  ///< set: locate again at every sample
};

/// The locator of one block (or this rank's part, searched `extra` cells into the upper ghosts).
Locator single_block_locator(const grid::Block& b, const std::array<int, 3>& extra) {
  return [&b, extra](const flow::Vec3& x) -> std::optional<std::pair<int, overset::Donor>> {
    const auto cp = grid::locate(b, x, extra);
    if (!cp) return std::nullopt;
    overset::Donor d;
    d.weights = cp->weights();
    for (int m = 0; m < 8; ++m) d.nodes[m] = {cp->cell[0] + (m & 1), cp->cell[1] + ((m >> 1) & 1), cp->cell[2] + ((m >> 2) & 1)};
    return std::make_pair(0, d);
  };
}

constexpr const char* kSampleUnits =
    "non-dimensional (reference length, velocity, density): s = distance along the line (0 for a point probe), "
    "x y z position, p pressure, u v w velocity";

/// The case's line and point probes, sampled at the end of a run and every output.sample_every_steps.
class Probes {
 public:
  /// `resume_after` >= 0: a restarted run, whose probes.csv keeps the rows up to that step (from this
  /// folder's file, or else from `earlier_dir`'s, the run that wrote the snapshot).
  Probes(const config::CaseConfig& c, const Locator& s, bool relocate, const std::string& out_dir,
         std::int64_t resume_after, const std::string& earlier_dir)
      : m_c(c), m_dir(out_dir) {
    for (const auto& line : c.output.lines) {
      const flow::Vec3 a(line.start[0], line.start[1], line.start[2]), b(line.end[0], line.end[1], line.end[2]);
      std::vector<flow::Vec3> pts;
      for (std::int64_t m = 0; m < line.points; ++m) pts.push_back(a + (b - a) * (double(m) / double(line.points - 1)));
      m_lines.emplace_back(s, pts, fmt::format("output line '{}'", line.name), relocate);
    }
    std::vector<flow::Vec3> pts;
    for (const auto& p : c.output.probes) pts.emplace_back(p.point[0], p.point[1], p.point[2]);
    if (!pts.empty()) {
      m_probes = std::make_unique<Sampler>(s, pts, "output.probes", relocate);
      if (parallel::world_rank() == 0) {
        const std::string path = (std::filesystem::path(out_dir) / "probes.csv").string();
        const std::vector<std::string> columns{"step", "t", "probe", "s", "x", "y", "z", "p", "u", "v", "w"};
        const std::string units = std::string("freeflight point probes (probe = index in output.probes), ") + kSampleUnits;
        if (resume_after >= 0) {
          const std::string earlier =
              earlier_dir.empty() ? std::string() : (std::filesystem::path(earlier_dir) / "probes.csv").string();
          m_probe_csv = std::make_unique<io::CsvWriter>(path, columns, units, resume_after, earlier);
        } else {
          m_probe_csv = std::make_unique<io::CsvWriter>(path, columns, units);
        }
      }
    }
  }
  void flush() {
    if (m_probe_csv) m_probe_csv->flush();
  }
  /// Samples the probes (every call) and writes the lines as NAME.csv, or NAME_stepN.csv when `tag`.
  void write(const Solvers& s, std::int64_t step, double t, bool tag) {
    const bool root = parallel::world_rank() == 0;
    if (m_probes) {
      const auto q = m_probes->sample(s);
      if (root) {
        for (std::size_t m = 0; m < q.size(); ++m) {
          const auto& x = m_probes->points()[m];
          m_probe_csv->row({double(step), t, double(m), 0.0, x.x(), x.y(), x.z(), q[m][0], q[m][1], q[m][2], q[m][3]});
        }
        m_probe_csv->flush();
      }
    }
    if (m_lines.empty()) return;
    const std::string dir = (std::filesystem::path(m_dir) / "lines").string();
    if (root) core::ensure_directory(dir);
    for (std::size_t l = 0; l < m_lines.size(); ++l) {
      const auto q = m_lines[l].sample(s);
      if (!root) continue;
      const std::string name = tag ? fmt::format("{}_step{:06}", m_c.output.lines[l].name, step) : m_c.output.lines[l].name;
      io::CsvWriter csv((std::filesystem::path(dir) / (name + ".csv")).string(), {"s", "x", "y", "z", "p", "u", "v", "w"},
                        std::string("freeflight line probe, ") + kSampleUnits);
      const auto& pts = m_lines[l].points();
      for (std::size_t m = 0; m < pts.size(); ++m) {
        csv.row({(pts[m] - pts.front()).norm(), pts[m].x(), pts[m].y(), pts[m].z(), q[m][0], q[m][1], q[m][2], q[m][3]});
      }
      csv.flush();
      if (!tag) core::logger().info("line '{}' written to {}", m_c.output.lines[l].name, csv.path());
    }
  }

 private:
  const config::CaseConfig& m_c;
  std::string m_dir;
  std::vector<Sampler> m_lines;
  std::unique_ptr<Sampler> m_probes;
  std::unique_ptr<io::CsvWriter> m_probe_csv;
};

using grid::real_points;

/// One snapshot of a flow run: the header, each block's coordinates, the solution at both time
/// levels, iblank and the vorticity (for ParaView). `parts[b]`: this rank's hyperslab of block b.
void write_flow_snapshot(SnapshotSeries& series, const Solvers& solvers, const std::vector<io::Hyperslab>& parts,
                         const io::SnapshotInfo& info, const std::string& blocks) {
  const std::string path = series.path(info.step);
  std::vector<io::XdmfBlock> xdmf;
  {
    io::SnapshotWriter w(path);
    w.info(info);
    w.attribute("/", "blocks", blocks);
    xdmf = write_blocks(w, solvers, parts);
    w.commit();
  }
  series.add(info.step, info.time, xdmf);
  core::logger().info("snapshot written: {} (step {}, t = {:.6g})", path, info.step, info.time);
}

/// The prescribed motion of a block at time t, relative to its position at t = 0: displacement
/// d = V f(t) and rotation angle Omega f(t) about `center` (fixed axis), f = t, or sin(omega t)/omega when
/// oscillating. x = R (x0 - c) + c + d, written as the solver's x = R x0 + p.
flow::RigidMotion motion_at(const config::BlockMotion& m, double t) {
  const flow::Vec3 V(m.velocity[0], m.velocity[1], m.velocity[2]),
      W(m.angular_velocity[0], m.angular_velocity[1], m.angular_velocity[2]), c(m.center[0], m.center[1], m.center[2]);
  const double om = m.angular_frequency;
  const double f = om > 0 ? std::sin(om * t) / om : t, f1 = om > 0 ? std::cos(om * t) : 1.0,
               f2 = om > 0 ? -om * std::sin(om * t) : 0.0;
  const flow::Vec3 theta = W * f;
  flow::RigidMotion r;
  r.R = theta.norm() > 0 ? core::Mat3(Eigen::AngleAxisd(theta.norm(), theta.normalized())) : core::Mat3::Identity();
  r.w = W * f1;
  r.alpha = W * f2;
  const flow::Vec3 Rc = r.R * c;
  r.p = c + V * f - Rc;
  r.v = V * f1 - r.w.cross(Rc);
  r.a = V * f2 - r.alpha.cross(Rc) - r.w.cross(r.w.cross(Rc));
  return r;
}

}  // namespace

int run_flow(const config::CaseConfig& c, const config::Derived& d, const std::vector<grid::Block>& blocks,
             const std::string& out_dir, const std::string& restart) {
  auto& log = core::logger();
  const std::size_t nblocks = blocks.size();
  const bool overset_run = nblocks > 1;
  if (overset_run && parallel::world_size() > 1) {
    throw core::InputError(fmt::format("this flow case has {} overset blocks: overset runs work on one rank so far (the "
                                       "parallel fringe exchange is not built yet); run it without mpirun or with -n 1",
                                       nblocks));
  }
  const char* names[6] = {"imin", "imax", "jmin", "jmax", "kmin", "kmax"};
  std::vector<std::array<flow::FaceBc, 6>> fbc(nblocks);
  for (std::size_t b = 0; b < nblocks; ++b) {
    const auto& bs = c.grid->blocks[b].boundaries;
    const config::BoundaryConfig* faces[6] = {&bs.imin, &bs.imax, &bs.jmin, &bs.jmax, &bs.kmin, &bs.kmax};
    for (int f = 0; f < 6; ++f) {
      const std::string where = fmt::format("grid.blocks[{}].boundaries.{}", b, names[f]);
      fbc[b][f] = face_bc(*faces[f], where);
      if (!overset_run && fbc[b][f].type == flow::BcType::kOverset) {
        throw core::InputError(fmt::format("{}: an overset face needs another block to take its values from", where));
      }
    }
  }
  const config::FlowConfig& fc = *c.flow;
  const flow::FlowParams p = flow_params(fc, d.reynolds);
  Solvers solvers;
  std::vector<io::Hyperslab> parts(nblocks);
  std::unique_ptr<parallel::Halo> halo;
  std::unique_ptr<OversetCoupling> ov;
  std::unique_ptr<grid::Block> initial_part;  ///< a single block as it is at t = 0: its probes follow it
  Locator locate;
  if (!overset_run) {
    // Decomposition over the ranks: the block is cut into parts along its non-periodic directions; the
    // parts exchange two ghost layers and their norms; LU-SGS sweeps each part with lagged halo values.
    const grid::Block& global = blocks[0];
    grid::Block local = global;
    std::array<flow::FaceBc, 6> local_bc = fbc[0];
    flow::Coupling coupling;
    std::array<int, 3> extra{0, 0, 0};
    std::array<int, 3> part_begin{0, 0, 0};
    if (parallel::world_size() > 1) {
      const grid::Dims n = global.dims();
      const auto& f0 = fbc[0];
      const std::array<bool, 3> splittable{f0[0].type != flow::BcType::kPeriodic, f0[2].type != flow::BcType::kPeriodic,
                                           f0[4].type != flow::BcType::kPeriodic};
      if (f0[2].type == flow::BcType::kAxis || f0[3].type == flow::BcType::kAxis) {
        throw core::InputError("a block with an axis face cannot be split over ranks yet; run it on one rank");
      }
      const parallel::Decomposition dec = parallel::decompose({n.ni, n.nj, n.nk}, splittable, 4);
      local = grid::cut(global, dec.begin, dec.end);
      part_begin = {dec.begin[0], dec.begin[1], dec.begin[2]};
      for (int f = 0; f < 6; ++f) {
        if (dec.neighbour[f] >= 0) local_bc[f].type = flow::BcType::kHalo;
        if (f % 2 == 1 && dec.neighbour[f] >= 0) extra[f / 2] = 1;
      }
      halo = std::make_unique<parallel::Halo>(
          dec, std::array<int, 3>{local.dims().ni, local.dims().nj, local.dims().nk}, local.ghosts());
      coupling.exchange = [h = halo.get()](const std::vector<std::vector<double>*>& a) { h->exchange(a); };
      coupling.sum = parallel::sum_all;
      coupling.max = parallel::max_all;
      coupling.decomposed = true;
      if (const auto ref = flow::BlockSolver::pressure_reference(n, fbc[0])) {
        bool mine = true;
        std::array<int, 3> l{};
        for (int a = 0; a < 3; ++a) {
          mine = mine && (*ref)[a] >= dec.begin[a] && (*ref)[a] < dec.end[a];
          l[a] = (*ref)[a] - dec.begin[a];
        }
        if (mine) coupling.pressure_reference = l;
      }
      log.info("decomposition: {} x {} x {} ranks; this rank's part {} x {} x {} points", dec.dims[0], dec.dims[1],
               dec.dims[2], local.dims().ni, local.dims().nj, local.dims().nk);
    }
    solvers.push_back(std::make_unique<flow::BlockSolver>(local, local_bc, p, coupling));
    initial_part = std::make_unique<grid::Block>(std::move(local));
    const grid::Dims gn = global.dims();
    parts[0].global = {gn.ni, gn.nj, gn.nk};
    parts[0].count = {local.dims().ni, local.dims().nj, local.dims().nk};
    parts[0].begin = part_begin;
    locate = single_block_locator(*initial_part, extra);
  } else {
    ov = std::make_unique<OversetCoupling>(c, nblocks);
    make_overset_solvers(c, blocks, p, *ov, solvers);
    for (std::size_t b = 0; b < nblocks; ++b) {
      const grid::Dims gn = blocks[b].dims();
      parts[b].global = parts[b].count = {gn.ni, gn.nj, gn.nk};
    }
  }
  core::PhaseTimers timers;
  std::vector<std::string> block_names;
  std::vector<std::array<int, 3>> block_dims;
  for (std::size_t b = 0; b < nblocks; ++b) block_names.push_back(blocks[b].name()), block_dims.push_back(parts[b].global);
  const std::string blocks_text = block_list(block_names, block_dims);
  const bool steady = c.time.mode == "steady";
  std::int64_t first_step = 0;
  std::string earlier_dir;
  std::vector<const config::BlockMotion*> motion(nblocks, nullptr);
  bool moving = false;
  for (std::size_t b = 0; b < nblocks; ++b)
    if (c.grid->blocks[b].motion) motion[b] = &*c.grid->blocks[b].motion, moving = true;
  // Moves the blocks to time t and, with overset blocks, connects them there.
  auto place = [&](double t, const std::string& when) {
    for (std::size_t b = 0; b < nblocks; ++b)
      if (motion[b]) solvers[b]->set_motion(motion_at(*motion[b], t));
    if (ov) ov->rebuild(when);
  };
  if (!restart.empty()) {
    const io::SnapshotReader r(restart);
    check_restart(r, c, d, blocks_text);
    place(r.info().time, "at the snapshot's time");
    read_blocks(r, solvers, parts);
    first_step = steady ? 0 : r.info().step;
    earlier_dir = std::filesystem::path(restart).parent_path().parent_path().string();
    log.info("restart from {}: step {}, t = {:.6g}, written by {} on {} rank{}", restart, r.info().step, r.info().time,
             r.info().code_version, r.info().ranks, r.info().ranks == 1 ? "" : "s");
  } else {
    place(c.time.start, "at the start");
    for (int pass = 0; pass < (ov ? 2 : 1); ++pass)
      for (auto& s : solvers) {
        if (fc.initial_condition == "taylor_green") {
          s->set_state(
              [](const flow::Vec3& x) {
                return flow::State(0.25 * (std::cos(2 * x.x()) + std::cos(2 * x.y())), std::sin(x.x()) * std::cos(x.y()),
                                   -std::cos(x.x()) * std::sin(x.y()), 0.0);
              },
              c.time.start);
        } else {
          s->initialize(flow::State(fc.initial_pressure, fc.initial_velocity[0], fc.initial_velocity[1],
                                    fc.initial_velocity[2]),
                        c.time.start);
        }
      }
  }
  if (ov) locate = ov->locator();
  Probes probes(c, locate, ov != nullptr, out_dir, restart.empty() ? -1 : first_step, earlier_dir);
  // The run's history, one row per step (or per 100 pseudo-time iterations in steady mode).
  std::unique_ptr<io::CsvWriter> history;
  if (parallel::world_rank() == 0) {
    const std::vector<std::string> columns{"step", "t", "kinetic_energy", "subiterations", "relative_residual",
                                           "res_p", "res_u", "res_v", "res_w", "max_div"};
    const std::string units =
        "freeflight flow history, non-dimensional: t [t_ref]; kinetic_energy = 1/2 sum |u|^2 V over the solved points "
        "[rho u_ref^2 L_ref^3] (overset blocks: summed over the blocks, their overlaps counted in each); subiterations "
        "(steady: iterations); relative_residual = L2 of the residual over its largest value in the step (overset: the "
        "largest over the blocks); res_* RMS of R/V per equation and max_div = max |div u| [u_ref/L_ref] (overset: the "
        "largest over the blocks)";
    history = open_series(out_dir, "flow_history.csv", columns, units, restart.empty() ? -1 : first_step, earlier_dir);
  }
  // Forces on the walls of the blocks that enclose a solid (an O-grid's kmin wall), about the origin.
  const std::vector<std::size_t> solids = solid_blocks(c, blocks);
  std::unique_ptr<io::CsvWriter> force_csv;
  if (parallel::world_rank() == 0 && !solids.empty()) {
    const std::vector<std::string> columns{"step", "t", "block", "Fx", "Fy", "Fz", "Fpx", "Fpy", "Fpz",
                                           "Mx", "My", "Mz", "area"};
    const std::string units =
        "freeflight surface forces on each solid's wall (block = index in grid.blocks), non-dimensional, global axes: "
        "t [t_ref]; F = pressure + viscous force of the fluid on the wall [rho u_ref^2 L_ref^2]; Fp its pressure part; "
        "M torque about the origin [rho u_ref^2 L_ref^3]; area [L_ref^2]; steady runs: step = iteration";
    force_csv = open_series(out_dir, "forces.csv", columns, units, restart.empty() ? -1 : first_step, earlier_dir);
  }
  auto force_rows = [&](std::int64_t step, double t, bool to_csv, bool log_them) {
    for (std::size_t b : solids) {
      const forces::Wrench w = forces::integrate(*solvers[b], 4, p.nu, flow::Vec3::Zero());
      const flow::Vec3 F = w.force();
      if (force_csv && to_csv) {
        force_csv->row({double(step), t, double(b), F.x(), F.y(), F.z(), w.pressure.x(), w.pressure.y(), w.pressure.z(),
                        w.torque.x(), w.torque.y(), w.torque.z(), w.area});
      }
      if (log_them) {
        log.info("forces on '{}': F = ({:.6g}, {:.6g}, {:.6g}), pressure part ({:.6g}, {:.6g}, {:.6g}), wall area {:.6g}",
                 blocks[b].name(), F.x(), F.y(), F.z(), w.pressure.x(), w.pressure.y(), w.pressure.z(), w.area);
      }
    }
  };
  auto history_row = [&](std::int64_t step, double t, const flow::IterationStats& st) {
    force_rows(step, t, true, false);
    double ke = 0.0;
    for (const auto& s : solvers) ke += s->kinetic_energy();
    parallel::sum_all(&ke, 1);
    if (!history) return;
    history->row({double(step), t, ke, double(st.iterations), st.relative_residual, st.residual[0], st.residual[1],
                  st.residual[2], st.residual[3], st.max_divergence});
  };
  // One pseudo-time iteration of every block (overset: block after block, each reading its donors'
  // latest values), their norms combined: the largest per quantity.
  auto iterate_all = [&](int it, std::vector<flow::ResidualScale>& first, bool& all_converged, double tolerance) {
    flow::IterationStats all;
    all_converged = true;
    for (std::size_t b = 0; b < nblocks; ++b) {
      const flow::IterationStats st = solvers[b]->subiteration(it, first[b]);
      const bool conv = tolerance > 0 ? st.relative_residual < tolerance : solvers[b]->converged(st);
      all_converged = all_converged && conv;
      for (int v = 0; v < 4; ++v) all.residual[v] = std::max(all.residual[v], st.residual[v]);
      all.relative_residual = std::max(all.relative_residual, st.relative_residual);
      if (b == 0 || st.max_divergence > all.max_divergence) all.max_divergence = st.max_divergence, all.worst = st.worst;
    }
    all.iterations = it;
    all.converged = all_converged;
    return all;
  };
  auto check_finite = [&](const std::string& when) {
    for (const auto& s : solvers) s->check_finite(when);
  };
  if (restart.empty() && !steady) history_row(0, c.time.start, flow::IterationStats{});
  const std::int64_t every = c.output.sample_every_steps;
  SnapshotSeries series(out_dir, c.output.snapshots.keep);
  const std::int64_t snap_every = c.output.snapshots.every_steps;
  std::string last_snapshot = restart;
  auto snapshot = [&](std::int64_t step, double t) {
    last_snapshot = series.path(step);
    core::PhaseTimers::Scope scope(timers, "snapshots");
    write_flow_snapshot(series, solvers, parts,
                        snapshot_info(c, step, t, steady ? 0.0 : d.dt, 0.0, "", solvers[0]->time_levels()), blocks_text);
  };
  const double wall0 = core::wall_seconds();
  int stopped = 0;  // the stop signal that ended the run early, if any
  if (steady) {
    const int max_it = static_cast<int>(fc.steady_max_iterations);
    core::Progress progress(max_it, c.output.progress_interval_s);
    log.info("run: steady, up to {} pseudo-time iterations to a relative residual of {:.3g} (Re = {:.6g}, beta = {:.6g})",
             max_it, fc.steady_tolerance, d.reynolds, p.beta);
    flow::IterationStats st;
    {
      core::PhaseTimers::Scope scope(timers, "flow");
      for (auto& s : solvers) s->begin_steady();
      std::vector<flow::ResidualScale> first(nblocks);
      for (int it = 1; it <= max_it; ++it) {
        bool conv = false;
        st = iterate_all(it, first, conv, fc.steady_tolerance);
        if (it % 100 == 0 || conv) {
          core::KeyValueLine line;
          line.add("it", static_cast<std::int64_t>(st.iterations)).add("rel_res", st.relative_residual, "{:.3e}");
          for (int v = 0; v < 4; ++v) line.add(fmt::format("res_{}", kVar[v]), st.residual[v], "{:.3e}");
          line.add("div", st.max_divergence, "{:.3e}");
          log.info("{}", line.str());
          if (auto pr = progress.update(st.iterations, core::wall_seconds() - wall0)) log.info("{}", *pr);
          history_row(st.iterations, c.time.start, st);
          stopped = parallel::max_over_ranks(core::stop_signal());
          if (stopped) break;
        }
        if (conv) break;
      }
    }
    check_finite(fmt::format("iteration {}", st.iterations));
    log.info("steady: {} after {} iterations, relative residual {:.3e}, max |div u| {:.3e} at ({}, {}, {})",
             st.converged ? "converged" : (stopped ? "stopped by a signal" : "NOT converged (iteration limit)"),
             st.iterations, st.relative_residual, st.max_divergence, st.worst[0] + 1, st.worst[1] + 1, st.worst[2] + 1);
    force_rows(st.iterations, c.time.start, false, true);
    snapshot(st.iterations, c.time.start);
  } else {
    core::Progress progress(std::max<std::int64_t>(d.steps - first_step, 1), c.output.progress_interval_s);
    log.info("run: unsteady, {} steps of dt = {:.6g} (Re = {:.6g}, beta = {:.6g})", d.steps, d.dt, d.reynolds, p.beta);
    if (first_step > 0) log.info("continuing from step {} to step {}", first_step, d.steps);
    for (std::int64_t n = first_step + 1; n <= d.steps; ++n) {
      const double t = c.time.start + static_cast<double>(n) * d.dt;
      const double w0 = core::wall_seconds();
      flow::IterationStats st;
      try {
        core::PhaseTimers::Scope scope(timers, "flow");
        if (moving) place(t, fmt::format("at step {} (t = {:.6g})", n, t));
        st = step_blocks(solvers, d.dt, t, p.max_subiterations);
        check_finite(fmt::format("step {}", n));
      } catch (const core::DivergedError& e) {
        throw core::DivergedError(fmt::format("step {} (t = {:.6g}): {}{}", n, t, e.what(),
                                              last_snapshot.empty() ? std::string()
                                                                    : "; the last good snapshot is kept: " + last_snapshot));
      }
      core::KeyValueLine line;
      line.add("step", n).add("t", t).add("it", static_cast<std::int64_t>(st.iterations));
      line.add("res", st.relative_residual, "{:.2e}");
      for (int v = 0; v < 4; ++v) line.add(fmt::format("res_{}", kVar[v]), st.residual[v], "{:.2e}");
      line.add("div", st.max_divergence, "{:.2e}");
      line.add("dt_wall", core::wall_seconds() - w0, "{:.3f}");
      log.info("{}", line.str());
      history_row(n, t, st);
      if (every > 0 && n % every == 0 && n != d.steps) probes.write(solvers, n, t, true);
      stopped = parallel::max_over_ranks(core::stop_signal());
      if (stopped || (snap_every > 0 && (n % snap_every == 0 || n == d.steps))) snapshot(n, t);
      if (stopped) {
        if (history) history->flush();
        if (force_csv) force_csv->flush();
        probes.flush();
        log.warn("stopped by {} after step {} of {} (t = {:.6g}); continue with --restart {}", core::signal_name(stopped),
                 n, d.steps, t, series.path(n));
        const double wall = core::wall_seconds() - wall0;
        for (const auto& l : timers.report(wall)) log.info("{}", l);
        return 0;
      }
      if (auto pr = progress.update(n - first_step, core::wall_seconds() - wall0)) log.info("{}", *pr);
    }
  }
  if (history) history->flush();
  if (force_csv) force_csv->flush();
  if (!steady) force_rows(d.steps, c.time.start + d.steps * d.dt, false, true);
  {
    core::PhaseTimers::Scope scope(timers, "output");
    probes.write(solvers, steady ? 0 : d.steps, steady ? c.time.start : c.time.start + d.steps * d.dt, false);
  }
  const double wall = core::wall_seconds() - wall0;
  log.info("done in {:.2f} s wall", wall);
  for (const auto& line : timers.report(wall)) log.info("{}", line);
  return 0;
}

}  // namespace freeflight::app
