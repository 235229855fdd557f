#include "freeflight/app/runs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include "freeflight/app/setup.hpp"
#include "freeflight/app/snapshots.hpp"
#include "freeflight/core/signals.hpp"
#include "freeflight/io/snapshot.hpp"
#include "freeflight/core/error.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/core/progress.hpp"
#include "freeflight/io/timeseries.hpp"
#include "freeflight/parallel/environment.hpp"

namespace freeflight::app {
namespace {

constexpr double kRad2Deg = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string path_in(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace

bool snapshot_due(const config::CaseConfig& c, const config::Derived& d, std::int64_t n) {
  const std::int64_t every_steps = c.output.snapshots.every_steps, every_cycles = c.output.snapshots.every_cycles;
  const std::int64_t per_cycle = c.case_.type == "flier" ? std::llround(d.period / d.dt) : 0;
  const bool at_cycle = every_cycles > 0 && per_cycle > 0 && n % (per_cycle * every_cycles) == 0;
  const bool at_step = every_steps > 0 && n % every_steps == 0;
  return at_cycle || at_step || (n == d.steps && (every_steps > 0 || every_cycles > 0));
}

int phase_at(const config::CaseConfig& c, double t, double period) {
  const double cycles = t / period;
  for (std::size_t i = 0; i < c.phases.size(); ++i) {
    if (cycles < static_cast<double>(c.phases[i].until_cycle) - 1e-9) return static_cast<int>(i);
  }
  return static_cast<int>(c.phases.size()) - 1;
}

const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> columns{
      "step", "t",  "t_over_T", "X",  "Y",  "Z",  "Vx",        "Vy",       "Vz",      "e0", "e1", "e2", "e3",
      "Wx",   "Wy", "Wz",       "pitch_deg", "roll_deg", "yaw_deg", "Fx", "Fy", "Fz", "Nx", "Ny", "Nz"};
  return columns;
}

namespace {

std::vector<double> values(const core::Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

void write_rigid_body(io::SnapshotWriter& out, const dynamics::RigidState& s, const dynamics::Wrench& w) {
  out.vector("rigid_body", "x_G", values(s.x_G), "m (CM position, global axes)");
  out.vector("rigid_body", "v_G", values(s.v_G), "m/s (CM velocity, global axes)");
  out.vector("rigid_body", "e", {s.e[0], s.e[1], s.e[2], s.e[3]}, "1 (unit quaternion body -> global, e0 scalar)");
  out.vector("rigid_body", "w_B", values(s.w_B), "rad/s (angular velocity, body axes)");
  out.vector("rigid_body", "F_G", values(w.F_G), "N (aerodynamic force of the last step, global axes)");
  out.vector("rigid_body", "N_B", values(w.N_B), "N m (aerodynamic torque about the CM of the last step, body axes)");
}

namespace {

/// One snapshot of a run without a fluid: the header and the rigid-body state (and the wrench).
void write_rigid_snapshot(SnapshotSeries& series, const io::SnapshotInfo& info, const std::string& blocks,
                          const dynamics::RigidState& s, const dynamics::Wrench& w) {
  const std::string path = series.path(info.step);
  {
    io::SnapshotWriter out(path);
    out.info(info);
    out.attribute("/", "blocks", blocks);
    write_rigid_body(out, s, w);
    out.commit();
  }
  series.add(info.step, info.time, {});
  core::logger().info("snapshot written: {} (step {}, t = {:.6g} s{})", path, info.step, info.time,
                      info.phase.empty() ? "" : fmt::format(", t/T = {:.6g}, phase {}", info.cycle, info.phase));
}

core::Vec3 vec3(const std::vector<double>& v, const std::string& what) {
  if (v.size() != 3) throw core::IoError(fmt::format("snapshot: {} has {} values, not 3", what, v.size()));
  return core::Vec3(v[0], v[1], v[2]);
}

}  // namespace

void read_rigid_body(const io::SnapshotReader& r, dynamics::RigidState& state, dynamics::Wrench& w) {
  state.x_G = vec3(r.vector("rigid_body", "x_G"), "x_G");
  state.v_G = vec3(r.vector("rigid_body", "v_G"), "v_G");
  state.w_B = vec3(r.vector("rigid_body", "w_B"), "w_B");
  const auto e = r.vector("rigid_body", "e");
  if (e.size() != 4) throw core::IoError(fmt::format("snapshot: the quaternion has {} values, not 4", e.size()));
  state.e = dynamics::Quat(e[0], e[1], e[2], e[3]);
  w.F_G = vec3(r.vector("rigid_body", "F_G"), "F_G");
  w.N_B = vec3(r.vector("rigid_body", "N_B"), "N_B");
}

const std::string& timeseries_units() {
  static const std::string u =
      "freeflight timeseries, SI units: t [s]; X,Y,Z [m] and Vx,Vy,Vz [m/s] of the flier CM, global axes; "
      "e0..e3 unit quaternion body->global; Wx,Wy,Wz [rad/s] body axes; pitch/roll/yaw [deg]; Fx,Fy,Fz [N] "
      "aerodynamic force, global axes; Nx,Ny,Nz [N m] aerodynamic torque about the CM, body axes";
  return u;
}

std::vector<double> timeseries_values(std::int64_t step, double t, double period, const dynamics::RigidState& state,
                                      const dynamics::Wrench& wrench) {
  const core::Attitude att = core::attitude_from_matrix(core::rotation_matrix(state.e));
  return {static_cast<double>(step), t, period > 0 ? t / period : kNaN, state.x_G.x(), state.x_G.y(), state.x_G.z(),
          state.v_G.x(), state.v_G.y(), state.v_G.z(), state.e[0], state.e[1], state.e[2], state.e[3],
          state.w_B.x(), state.w_B.y(), state.w_B.z(), att.pitch * kRad2Deg, att.roll * kRad2Deg,
          att.yaw * kRad2Deg, wrench.F_G.x(), wrench.F_G.y(), wrench.F_G.z(), wrench.N_B.x(), wrench.N_B.y(),
          wrench.N_B.z()};
}

int run_without_fluid(const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir,
                      const std::vector<grid::Block>& blocks, const std::string& restart) {
  auto& log = core::logger();
  const bool root = parallel::world_rank() == 0;
  const bool flier = c.case_.type == "flier";
  const dynamics::RigidBody body = make_rigid_body(c);
  const dynamics::WrenchMode mode = make_wrench_mode(c);
  const int substeps = static_cast<int>(c.dynamics->substeps);
  dynamics::Wrench wrench;  // `none`: zero aerodynamic force and torque
  if (c.dynamics->aerodynamics == "constant") {
    const auto& F = c.dynamics->constant_force;
    const auto& N = c.dynamics->constant_torque;
    wrench = {core::Vec3(F[0], F[1], F[2]), core::Vec3(N[0], N[1], N[2])};
  }
  dynamics::RigidState state = make_initial_state(c, body);
  const double dt = d.dt, t0 = c.time.start;
  std::vector<std::string> names;
  std::vector<std::array<int, 3>> dims;
  for (const auto& b : blocks) names.push_back(b.name()), dims.push_back({b.dims().ni, b.dims().nj, b.dims().nk});
  const std::string blocks_text = block_list(names, dims);
  std::int64_t first_step = 0;
  std::string earlier;
  if (!restart.empty()) {
    const io::SnapshotReader r(restart);
    check_restart(r, c, d, blocks_text);
    dynamics::Wrench stored;
    read_rigid_body(r, state, stored);
    first_step = r.info().step;
    earlier = (std::filesystem::path(restart).parent_path().parent_path() / "timeseries.csv").string();
    log.info("restart from {}: step {}, t = {:.9g} s{}", restart, first_step, r.info().time,
             flier ? fmt::format(", t/T = {:.6g}, phase {}", r.info().cycle, r.info().phase) : "");
  }

  std::unique_ptr<io::CsvWriter> csv;
  if (root) {
    const std::string& units = timeseries_units();
    if (restart.empty()) {
      csv = std::make_unique<io::CsvWriter>(path_in(out_dir, "timeseries.csv"), timeseries_columns(), units);
    } else {
      csv = std::make_unique<io::CsvWriter>(path_in(out_dir, "timeseries.csv"), timeseries_columns(), units, first_step,
                                            earlier);
    }
  }
  SnapshotSeries series(out_dir, c.output.snapshots.keep);
  auto write_row = [&](std::int64_t step, double t) {
    if (csv) csv->row(timeseries_values(step, t, flier ? d.period : 0.0, state, wrench));
  };

  log.info("run: rigid body without a fluid (aerodynamics: {}), {} steps of dt = {:.6g} s, {} RK4 sub-steps",
           c.dynamics->aerodynamics, d.steps, dt, substeps);
  core::PhaseTimers timers;
  core::Progress progress(std::max<std::int64_t>(d.steps - first_step, 1), c.output.progress_interval_s);
  const double wall0 = core::wall_seconds();
  if (first_step == 0) write_row(0, t0);
  int last_phase = -1;
  for (std::int64_t n = first_step + 1; n <= d.steps; ++n) {
    const double t_start = t0 + static_cast<double>(n - 1) * dt;
    const int phase = flier ? phase_at(c, t_start, d.period) : -1;
    if (flier && phase != last_phase) {
      log.info("phase={} mode={} from t/T={:.6g}", c.phases[phase].name, c.phases[phase].mode, t_start / d.period);
      last_phase = phase;
    }
    const double step_wall0 = core::wall_seconds();
    if (!flier || c.phases[phase].mode == "free") {
      core::PhaseTimers::Scope scope(timers, "dynamics");
      state = body.advance(state, dt, substeps, wrench, wrench, mode);
    }
    const double t = t0 + static_cast<double>(n) * dt;
    if (!state.x_G.allFinite() || !state.w_B.allFinite() || !state.e.allFinite()) {
      throw core::DivergedError(fmt::format("the rigid-body state is not finite after step {} (t = {:.6g} s)", n, t));
    }
    {
      core::PhaseTimers::Scope scope(timers, "output");
      if (n % c.output.timeseries_every_steps == 0 || n == d.steps) write_row(n, t);
    }
    if (log.should_log(spdlog::level::debug)) {
      core::KeyValueLine line;
      line.add("step", n).add("t", t);
      if (flier) line.add("t/T", t / d.period, "{:.5f}");
      line.add("x", state.x_G.x()).add("z", state.x_G.z()).add("Vz", state.v_G.z());
      line.add("pitch", core::attitude_from_matrix(core::rotation_matrix(state.e)).pitch * kRad2Deg, "{:.4f}");
      line.add("dt_wall", core::wall_seconds() - step_wall0, "{:.2e}");
      log.debug("{}", line.str());
    }
    const int stopped = parallel::max_over_ranks(core::stop_signal());
    if (stopped || snapshot_due(c, d, n)) {
      core::PhaseTimers::Scope scope(timers, "snapshots");
      if (csv) csv->flush();
      const int ph = flier ? phase_at(c, t - 0.5 * dt, d.period) : -1;
      write_rigid_snapshot(series,
                           snapshot_info(c, n, t, dt, flier ? t / d.period : 0.0, flier ? c.phases[ph].name : "", 0),
                           blocks_text, state, wrench);
    }
    if (stopped) {
      if (csv) csv->flush();
      log.warn("stopped by {} after step {} of {} (t = {:.6g} s); continue with --restart {}",
               core::signal_name(stopped), n, d.steps, t, series.path(n));
      return 0;
    }
    if (auto p = progress.update(n - first_step, core::wall_seconds() - wall0)) log.info("{}", *p);
  }
  if (csv) csv->flush();
  const double wall = core::wall_seconds() - wall0;
  log.info("done: {} steps in {:.3f} s wall; final X = [{:.9g}, {:.9g}, {:.9g}] m; timeseries: {}", d.steps, wall,
           state.x_G.x(), state.x_G.y(), state.x_G.z(), path_in(out_dir, "timeseries.csv"));
  for (const auto& line : timers.report(wall)) log.info("{}", line);
  return 0;
}

int export_kinematics(const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir) {
  auto& log = core::logger();
  const kinematics::FlierPose pose = make_flier_pose(c, d);
  const int cycles = pose.kinematics().schedule().last_cycle();
  const std::int64_t per_cycle = c.time.steps_per_cycle.value_or(200);
  const std::int64_t samples = per_cycle * cycles;
  if (parallel::world_rank() != 0) return 0;
  io::CsvWriter csv(
      path_in(out_dir, "kinematics.csv"),
      {"t", "t_over_T", "cycle", "right_positional_deg", "right_elevation_deg", "right_feathering_deg",
       "left_positional_deg", "left_elevation_deg", "left_feathering_deg", "positional_rate_deg_s",
       "elevation_rate_deg_s", "feathering_rate_deg_s", "aspa_deg", "aspa_rate_deg_s", "amplitude_deg",
       "mean_positional_deg", "body_offset_x", "body_offset_z", "body_offset_vx", "body_offset_vz"},
      "freeflight wing kinematics: t [s]; angles [deg] and rates [deg/s] (the left wing mirrors the right, so "
      "its angles are equal); aspa = anatomical stroke plane angle; amplitude and mean_positional = the blended "
      "schedule parameters; body_offset = body reference point relative to the flier CM, body axes x' and z' [m], "
      "its velocity [m/s]");
  for (std::int64_t i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(per_cycle) * d.period;
    const kinematics::FlierLocalPose l = pose.local(t);
    const auto& a = l.angles;
    const kinematics::Parameters p = pose.kinematics().schedule().at(t);
    const double r = kRad2Deg;
    csv.row({t, t / d.period, std::floor(t / d.period + 1e-9) + 1.0, a.positional.value * r, a.elevation.value * r,
             a.feathering.value * r, a.positional.value * r, a.elevation.value * r, a.feathering.value * r,
             a.positional.d1 * r, a.elevation.d1 * r, a.feathering.d1 * r, a.aspa.value * r, a.aspa.d1 * r,
             p.amplitude.value * r, p.mean_positional.value * r, l.body.p.x(), l.body.p.z(), l.body.v.x(),
             l.body.v.z()});
  }
  csv.flush();
  log.info("kinematics: {} cycles, {} samples per cycle, wing mass fraction 2 m_w / M = {:.4g}; written to {}", cycles,
           per_cycle, pose.geometry().wing_mass_fraction, csv.path());
  return 0;
}

}  // namespace freeflight::app
