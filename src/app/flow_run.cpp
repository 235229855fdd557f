#include "freeflight/app/flow_run.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <memory>

#include "freeflight/core/error.hpp"
#include "freeflight/core/files.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/core/progress.hpp"
#include "freeflight/core/signals.hpp"
#include "freeflight/app/snapshots.hpp"
#include "freeflight/io/snapshot.hpp"
#include "freeflight/flow/solver.hpp"
#include "freeflight/grid/locate.hpp"
#include "freeflight/io/timeseries.hpp"
#include "freeflight/parallel/decomposition.hpp"
#include "freeflight/parallel/environment.hpp"

namespace freeflight::app {
namespace {

flow::FaceBc face_bc(const config::BoundaryConfig& b, const std::string& where) {
  flow::FaceBc f;
  const std::string& t = b.type;
  if (t == "wall") f.type = flow::BcType::kWall;
  else if (t == "farfield") f.type = flow::BcType::kFarfield;
  else if (t == "inlet") f.type = flow::BcType::kInlet;
  else if (t == "outlet") f.type = flow::BcType::kOutlet;
  else if (t == "slip" || t == "symmetry") f.type = flow::BcType::kSlip;
  else if (t == "periodic") f.type = flow::BcType::kPeriodic;
  else
    throw core::InputError(fmt::format("{}: boundary type '{}' is not implemented yet in the flow solver", where, t));
  f.velocity = flow::Vec3(b.velocity[0], b.velocity[1], b.velocity[2]);
  f.pressure = b.pressure;
  f.angular_frequency = b.angular_frequency;
  return f;
}

/// Interpolation of the solution at fixed points. In a decomposed run each point is taken from the
/// lowest rank whose part (with one ghost cell towards its upper neighbours) holds it.
class Sampler {
 public:
  /// Located in `block` as it is at t = 0 (a moving block's probes follow it).
  Sampler(const grid::Block& block, std::vector<flow::Vec3> points, const std::array<int, 3>& extra,
          const std::string& what)
      : m_points(std::move(points)), m_cells(m_points.size()), m_owner(m_points.size()) {
    for (std::size_t m = 0; m < m_points.size(); ++m) {
      m_cells[m] = grid::locate(block, m_points[m], extra);
      m_owner[m] = m_cells[m] ? -static_cast<double>(parallel::world_rank()) : -1e9;
    }
    parallel::max_all(m_owner.data(), static_cast<int>(m_owner.size()));
    for (std::size_t m = 0; m < m_points.size(); ++m) {
      if (m_owner[m] <= -1e9) {
        throw core::InputError(fmt::format("{}: point ({}, {}, {}) lies outside the grid", what, m_points[m].x(),
                                           m_points[m].y(), m_points[m].z()));
      }
    }
  }
  /// (p, u, v, w) at every point, on every rank.
  std::vector<flow::State> sample(const flow::BlockSolver& s) const {
    std::vector<double> values(4 * m_points.size(), 0.0);
    for (std::size_t m = 0; m < m_points.size(); ++m) {
      if (-m_owner[m] != parallel::world_rank() || !m_cells[m]) continue;
      const auto& cp = *m_cells[m];
      const auto w = cp.weights();
      flow::State q = flow::State::Zero();
      for (int k = 0; k < 8; ++k) q += w[k] * s.q(cp.cell[0] + (k & 1), cp.cell[1] + ((k >> 1) & 1), cp.cell[2] + ((k >> 2) & 1));
      for (int v = 0; v < 4; ++v) values[4 * m + v] = q[v];
    }
    parallel::sum_all(values.data(), static_cast<int>(values.size()));
    std::vector<flow::State> out(m_points.size());
    for (std::size_t m = 0; m < m_points.size(); ++m) out[m] = flow::State(values[4 * m], values[4 * m + 1], values[4 * m + 2], values[4 * m + 3]);
    return out;
  }
  const std::vector<flow::Vec3>& points() const { return m_points; }

 private:
  std::vector<flow::Vec3> m_points;
  std::vector<std::optional<grid::CellPoint>> m_cells;
  std::vector<double> m_owner;
};

constexpr const char* kSampleUnits =
    "non-dimensional (reference length, velocity, density): s = distance along the line (0 for a point probe), "
    "x y z position, p pressure, u v w velocity";

/// The case's line and point probes, sampled at the end of a run and every output.sample_every_steps.
class Probes {
 public:
  /// `resume_after` >= 0: a restarted run, whose probes.csv keeps the rows up to that step (from this
  /// folder's file, or else from `earlier_dir`'s, the run that wrote the snapshot).
  Probes(const config::CaseConfig& c, const grid::Block& s, const std::array<int, 3>& extra,
         const std::string& out_dir, std::int64_t resume_after, const std::string& earlier_dir)
      : m_c(c), m_dir(out_dir) {
    for (const auto& line : c.output.lines) {
      const flow::Vec3 a(line.start[0], line.start[1], line.start[2]), b(line.end[0], line.end[1], line.end[2]);
      std::vector<flow::Vec3> pts;
      for (std::int64_t m = 0; m < line.points; ++m) pts.push_back(a + (b - a) * (double(m) / double(line.points - 1)));
      m_lines.emplace_back(s, pts, extra, fmt::format("output line '{}'", line.name));
    }
    std::vector<flow::Vec3> pts;
    for (const auto& p : c.output.probes) pts.emplace_back(p.point[0], p.point[1], p.point[2]);
    if (!pts.empty()) {
      m_probes = std::make_unique<Sampler>(s, pts, extra, "output.probes");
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
  void write(const flow::BlockSolver& s, std::int64_t step, double t, bool tag) {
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

constexpr const char* kVar[4] = {"p", "u", "v", "w"};
constexpr const char* kVarUnits[4] = {"rho u_ref^2 (non-dimensional pressure)", "u_ref", "u_ref", "u_ref"};

/// One snapshot of a flow run: the header, the block's coordinates, the solution at both time levels,
/// iblank and the vorticity (for ParaView).
void write_flow_snapshot(SnapshotSeries& series, const flow::BlockSolver& s, const io::Hyperslab& part,
                         const io::SnapshotInfo& info, const std::string& blocks) {
  const std::string path = series.path(info.step);
  {
    io::SnapshotWriter w(path);
    w.info(info);
    w.attribute("/", "blocks", blocks);
    const grid::Block& b = s.block();
    const std::string g = "blocks/" + b.name();
    w.field(g, "x", part, real_points(b, b.x()), "L_ref");
    w.field(g, "y", part, real_points(b, b.y()), "L_ref");
    w.field(g, "z", part, real_points(b, b.z()), "L_ref");
    for (int c = 0; c < 4; ++c) {
      w.field(g, kVar[c], part, s.real_values(0, c), kVarUnits[c]);
      w.field(g, std::string(kVar[c]) + "_previous", part, s.real_values(1, c), kVarUnits[c]);
    }
    std::vector<std::int8_t> ib;
    ib.reserve(part.size());
    for (int k = 0; k < b.dims().nk; ++k)
      for (int j = 0; j < b.dims().nj; ++j)
        for (int i = 0; i < b.dims().ni; ++i) ib.push_back(s.iblank()[b.index(i, j, k)]);
    w.field(g, "iblank", part, ib, "1 field point, 0 hole, -1 fringe receiver");
    const auto vort = s.vorticity();
    for (int c = 0; c < 3; ++c) w.field(g, fmt::format("vorticity_{}", "xyz"[c]), part, vort[c], "u_ref / L_ref");
    w.commit();
  }
  io::XdmfBlock xb;
  xb.name = s.block().name();
  xb.dims = part.global;
  xb.scalars = {"p", "iblank"};
  xb.vectors = {{"velocity", {"u", "v", "w"}}, {"vorticity", {"vorticity_x", "vorticity_y", "vorticity_z"}}};
  series.add(info.step, info.time, {xb});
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
  if (blocks.size() != 1) {
    throw core::InputError(fmt::format("this flow case has {} blocks: several blocks need the overset coupling, which "
                                       "is not implemented yet (one block works)",
                                       blocks.size()));
  }
  const config::BlockConfig& bc = c.grid->blocks[0];
  const config::BoundaryConfig* faces[6] = {&bc.boundaries.imin, &bc.boundaries.imax, &bc.boundaries.jmin,
                                            &bc.boundaries.jmax, &bc.boundaries.kmin, &bc.boundaries.kmax};
  const char* names[6] = {"imin", "imax", "jmin", "jmax", "kmin", "kmax"};
  std::array<flow::FaceBc, 6> fbc;
  for (int f = 0; f < 6; ++f) fbc[f] = face_bc(*faces[f], fmt::format("grid.blocks[0].boundaries.{}", names[f]));
  const config::FlowConfig& fc = *c.flow;
  flow::FlowParams p;
  p.beta = fc.beta;
  p.cfl = fc.cfl_tau;
  p.nu = 1.0 / d.reynolds;
  p.kappa = fc.muscl_kappa;
  p.limiter = fc.limiter;
  p.max_subiterations = static_cast<int>(fc.max_subiterations);
  p.residual_drop = fc.residual_drop;
  p.divergence_tolerance = fc.divergence_tolerance;
  p.wall_pressure = fc.wall_pressure == "acceleration"    ? flow::WallPressure::kAcceleration
                    : fc.wall_pressure == "zero_gradient" ? flow::WallPressure::kZeroGradient
                                                          : flow::WallPressure::kExtrapolate;
  // Decomposition over the ranks: the block is cut into parts along its non-periodic directions; the
  // parts exchange two ghost layers and their norms; LU-SGS sweeps each part with lagged halo values.
  const grid::Block& global = blocks[0];
  grid::Block local = global;
  std::array<flow::FaceBc, 6> local_bc = fbc;
  flow::Coupling coupling;
  std::array<int, 3> extra{0, 0, 0};
  std::unique_ptr<parallel::Halo> halo;
  std::array<int, 3> part_begin{0, 0, 0};
  if (parallel::world_size() > 1) {
    const grid::Dims n = global.dims();
    const std::array<bool, 3> splittable{fbc[0].type != flow::BcType::kPeriodic, fbc[2].type != flow::BcType::kPeriodic,
                                         fbc[4].type != flow::BcType::kPeriodic};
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
    if (const auto ref = flow::BlockSolver::pressure_reference(n, fbc)) {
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
  flow::BlockSolver solver(local, local_bc, p, coupling);
  core::PhaseTimers timers;
  const grid::Dims gn = global.dims();
  io::Hyperslab part;
  part.global = {gn.ni, gn.nj, gn.nk};
  part.count = {local.dims().ni, local.dims().nj, local.dims().nk};
  part.begin = part_begin;
  const std::string blocks_text = block_list({global.name()}, {part.global});
  const bool steady = c.time.mode == "steady";
  std::int64_t first_step = 0;
  std::string earlier_dir;
  const config::BlockMotion* motion = bc.motion ? &*bc.motion : nullptr;
  if (!restart.empty()) {
    const io::SnapshotReader r(restart);
    check_restart(r, c, d, blocks_text);
    if (motion) solver.set_motion(motion_at(*motion, r.info().time));
    const std::string g = "blocks/" + global.name();
    std::array<std::vector<double>, 4> current, previous;
    for (int v = 0; v < 4; ++v) {
      current[v] = r.field(g, kVar[v], part);
      previous[v] = r.field(g, std::string(kVar[v]) + "_previous", part);
    }
    solver.restore(current, previous, r.info().time_levels, r.info().time);
    first_step = steady ? 0 : r.info().step;
    earlier_dir = std::filesystem::path(restart).parent_path().parent_path().string();
    log.info("restart from {}: step {}, t = {:.6g}, written by {} on {} rank{}", restart, r.info().step, r.info().time,
             r.info().code_version, r.info().ranks, r.info().ranks == 1 ? "" : "s");
  } else {
    if (motion) solver.set_motion(motion_at(*motion, c.time.start));
    if (fc.initial_condition == "taylor_green") {
      solver.set_state(
          [](const flow::Vec3& x) {
            return flow::State(0.25 * (std::cos(2 * x.x()) + std::cos(2 * x.y())), std::sin(x.x()) * std::cos(x.y()),
                               -std::cos(x.x()) * std::sin(x.y()), 0.0);
          },
          c.time.start);
    } else {
      solver.initialize(flow::State(fc.initial_pressure, fc.initial_velocity[0], fc.initial_velocity[1],
                                    fc.initial_velocity[2]),
                        c.time.start);
    }
  }
  Probes probes(c, local, extra, out_dir, restart.empty() ? -1 : first_step, earlier_dir);
  // The run's history, one row per step (or per 100 pseudo-time iterations in steady mode).
  std::unique_ptr<io::CsvWriter> history;
  if (parallel::world_rank() == 0) {
    const std::string path = (std::filesystem::path(out_dir) / "flow_history.csv").string();
    const std::vector<std::string> columns{"step", "t", "kinetic_energy", "subiterations", "relative_residual",
                                           "res_p", "res_u", "res_v", "res_w", "max_div"};
    const std::string units =
        "freeflight flow history, non-dimensional: t [t_ref]; kinetic_energy = 1/2 sum |u|^2 V over the solved points "
        "[rho u_ref^2 L_ref^3]; subiterations (steady: iterations); relative_residual = L2 of the residual over its "
        "first value in the step; res_* RMS of R/V per equation; max_div = max |div u| [u_ref/L_ref]";
    history = restart.empty() ? std::make_unique<io::CsvWriter>(path, columns, units)
                              : std::make_unique<io::CsvWriter>(
                                    path, columns, units, first_step,
                                    (std::filesystem::path(earlier_dir) / "flow_history.csv").string());
  }
  auto history_row = [&](std::int64_t step, double t, const flow::IterationStats& st) {
    double ke = solver.kinetic_energy();
    parallel::sum_all(&ke, 1);
    if (!history) return;
    history->row({double(step), t, ke, double(st.iterations), st.relative_residual, st.residual[0], st.residual[1],
                  st.residual[2], st.residual[3], st.max_divergence});
  };
  if (restart.empty() && !steady) history_row(0, c.time.start, flow::IterationStats{});
  const std::int64_t every = c.output.sample_every_steps;
  SnapshotSeries series(out_dir, c.output.snapshots.keep);
  const std::int64_t snap_every = c.output.snapshots.every_steps;
  std::string last_snapshot = restart;
  auto snapshot = [&](std::int64_t step, double t) {
    last_snapshot = series.path(step);
    core::PhaseTimers::Scope scope(timers, "snapshots");
    write_flow_snapshot(series, solver, part, snapshot_info(c, step, t, steady ? 0.0 : d.dt, 0.0, "", solver.time_levels()),
                        blocks_text);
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
      st = solver.solve_steady(max_it, fc.steady_tolerance, 100, [&](const flow::IterationStats& s) {
        core::KeyValueLine line;
        line.add("it", static_cast<std::int64_t>(s.iterations)).add("rel_res", s.relative_residual, "{:.3e}");
        for (int v = 0; v < 4; ++v) line.add(fmt::format("res_{}", kVar[v]), s.residual[v], "{:.3e}");
        line.add("div", s.max_divergence, "{:.3e}");
        log.info("{}", line.str());
        if (auto pr = progress.update(s.iterations, core::wall_seconds() - wall0)) log.info("{}", *pr);
        history_row(s.iterations, c.time.start, s);
        stopped = parallel::max_over_ranks(core::stop_signal());
        return stopped == 0;
      });
    }
    solver.check_finite(fmt::format("iteration {}", st.iterations));
    log.info("steady: {} after {} iterations, relative residual {:.3e}, max |div u| {:.3e} at ({}, {}, {})",
             st.converged ? "converged" : (stopped ? "stopped by a signal" : "NOT converged (iteration limit)"),
             st.iterations, st.relative_residual, st.max_divergence, st.worst[0] + 1, st.worst[1] + 1, st.worst[2] + 1);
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
        if (motion) solver.set_motion(motion_at(*motion, t));
        st = solver.step(d.dt, t);
        solver.check_finite(fmt::format("step {}", n));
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
      if (every > 0 && n % every == 0 && n != d.steps) probes.write(solver, n, t, true);
      stopped = parallel::max_over_ranks(core::stop_signal());
      if (stopped || (snap_every > 0 && (n % snap_every == 0 || n == d.steps))) snapshot(n, t);
      if (stopped) {
        if (history) history->flush();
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
  {
    core::PhaseTimers::Scope scope(timers, "output");
    const bool steady = c.time.mode == "steady";
    probes.write(solver, steady ? 0 : d.steps, steady ? c.time.start : c.time.start + d.steps * d.dt, false);
  }
  const double wall = core::wall_seconds() - wall0;
  log.info("done in {:.2f} s wall", wall);
  for (const auto& line : timers.report(wall)) log.info("{}", line);
  return 0;
}

}  // namespace freeflight::app
