// A flier in the fluid: design.md's step, explicit coupling (the rigid body advances with the wrench of
// the previous flow step, held or linear over the step's RK4 sub-steps).
//
//   state(t_n)   = dynamics.advance(state(t_n-1), wrench(t_n-2), wrench(t_n-1))   free phases only
//   poses(t_n)   = kinematics at t_n in the CM frame of state(t_n)
//   grids.move(poses); connectivity rebuilt
//   flow.step(t_n-1 -> t_n)
//   wrench(t_n)  = forces on the body and wing walls (about the CM; N in body axes), SI
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include "freeflight/app/flow_parts.hpp"
#include "freeflight/app/runs.hpp"
#include "freeflight/app/setup.hpp"
#include "freeflight/app/snapshots.hpp"
#include "freeflight/core/error.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/core/progress.hpp"
#include "freeflight/core/signals.hpp"
#include "freeflight/io/timeseries.hpp"
#include "freeflight/parallel/environment.hpp"

namespace freeflight::app {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string path_in(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

/// The flier's CM frame of a rigid-body state, with the accelerations of its rate.
kinematics::FrameMotion cm_frame(const dynamics::RigidBody& body, const dynamics::RigidState& s,
                                 const dynamics::Wrench& w, bool moving) {
  kinematics::FrameMotion f;
  f.R = core::rotation_matrix(s.e);
  f.p = s.x_G;
  if (!moving) return f;  // tethered: held where it is
  f.v = s.v_G;
  f.w = f.R * s.w_B;
  const dynamics::RigidState rate = body.rate(s, w);
  f.a = rate.v_G;
  f.alpha = f.R * rate.w_B;  // d(R w_B)/dt = R dw_B/dt (the w x w term vanishes)
  return f;
}

}  // namespace

int run_flier_in_fluid(const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir,
                       const std::vector<grid::Block>& blocks, const std::string& restart) {
  auto& log = core::logger();
  if (parallel::world_size() > 1) {
    throw core::InputError(
        "a flier in the fluid runs on one rank so far (the parallel overset exchange is not built "
        "yet); run it without mpirun or with -n 1");
  }
  const std::size_t nblocks = blocks.size();
  if (nblocks < 2)
    throw core::InputError("a flier in the fluid needs a background block and the flier's blocks");
  const double cm = *c.flier->mean_chord, U = d.u_ref, tref = d.t_ref, rho = c.fluid.density;
  const double force_unit = rho * U * U * cm * cm, torque_unit = force_unit * cm;
  const config::FlowConfig fc = c.flow ? *c.flow : config::FlowConfig{};
  const flow::FlowParams p = flow_params(fc, d.reynolds);
  OversetCoupling ov(c, nblocks);
  Solvers solvers;
  make_overset_solvers(c, blocks, p, ov, solvers);
  std::vector<io::Hyperslab> parts(nblocks);
  std::vector<std::string> names;
  std::vector<std::array<int, 3>> dims;
  for (std::size_t b = 0; b < nblocks; ++b) {
    const grid::Dims gn = blocks[b].dims();
    parts[b].global = parts[b].count = {gn.ni, gn.nj, gn.nk};
    names.push_back(blocks[b].name());
    dims.push_back(parts[b].global);
  }
  const std::string blocks_text = block_list(names, dims);
  const std::vector<std::size_t> solids = solid_blocks(c, blocks);

  const dynamics::RigidBody body = make_rigid_body(c);
  const dynamics::WrenchMode mode = make_wrench_mode(c);
  const int substeps = static_cast<int>(c.dynamics->substeps);
  const kinematics::FlierPose pose = make_flier_pose(c, d);
  dynamics::RigidState state = make_initial_state(c, body);
  dynamics::Wrench wrench, wrench_before;  // at the last two flow levels
  const double dt = d.dt, t0 = c.time.start;

  // Where build_grids placed the attached blocks: the frames at the start in the initial CM frame.
  kinematics::FrameMotion cm0;
  {
    const config::InitialState& i = c.dynamics->initial;
    cm0.R = core::matrix_from_attitude({i.yaw_deg * kDeg, i.pitch_deg * kDeg, i.roll_deg * kDeg});
    cm0.p = core::Vec3(i.position[0], i.position[1], i.position[2]);
  }
  const kinematics::FlierPose::Global start = pose.global(t0, cm0);
  auto frame_of = [&](const kinematics::FlierPose::Global& g,
                      const std::string& attached) -> const kinematics::FrameMotion* {
    if (attached == "body") return &g.body;
    if (attached == "right_wing") return &g.right_wing;
    if (attached == "left_wing") return &g.left_wing;
    return nullptr;
  };
  // Moves every attached block to its frame at t (SI frames; the solver's motion is non-dimensional and
  // relative to the block's first position: x = R x0 + p).
  auto place = [&](double t, const kinematics::FrameMotion& cm_now, const std::string& when) {
    const kinematics::FlierPose::Global now = pose.global(t, cm_now);
    for (std::size_t b = 0; b < nblocks; ++b) {
      const std::string& att = c.grid->blocks[b].attached_to;
      const kinematics::FrameMotion* f0 = frame_of(start, att);
      const kinematics::FrameMotion* f = frame_of(now, att);
      if (!f0 || !f) continue;
      flow::RigidMotion m;
      m.R = f->R * f0->R.transpose();
      const core::Vec3 p_frame = f->p / cm;
      m.p = p_frame - m.R * (f0->p / cm);
      m.w = f->w * tref;
      m.alpha = f->alpha * tref * tref;
      const core::Vec3 r = m.p - p_frame;  // from the frame's origin to the point the solver calls p
      m.v = f->v / U + m.w.cross(r);
      m.a = f->a * tref / U + m.alpha.cross(r) + m.w.cross(m.w.cross(r));
      solvers[b]->set_motion(m);
    }
    ov.rebuild(when);
  };
  // The forces of each solid's wall at the current flow level (non-dimensional; torque about the CM),
  // and their sum as the rigid body's wrench (SI, torque in body axes).
  std::vector<forces::Wrench> wall_forces(solids.size());
  auto aerodynamic_wrench = [&]() {
    core::Vec3 F = core::Vec3::Zero(), N = core::Vec3::Zero();
    for (std::size_t m = 0; m < solids.size(); ++m) {
      wall_forces[m] = forces::integrate(*solvers[solids[m]], 4, p.nu, state.x_G / cm);
      F += wall_forces[m].force();
      N += wall_forces[m].torque;
    }
    dynamics::Wrench out;
    out.F_G = F * force_unit;
    out.N_B = core::rotation_matrix(state.e).transpose() * (N * torque_unit);
    return out;
  };
  auto is_free = [&](int phase) { return c.phases[static_cast<std::size_t>(phase)].mode == "free"; };

  std::int64_t first_step = 0;
  std::string earlier_dir;
  if (!restart.empty()) {
    const io::SnapshotReader r(restart);
    check_restart(r, c, d, blocks_text);
    read_rigid_body(r, state, wrench);
    wrench_before = wrench;
    if (r.has("rigid_body", "F_G_previous") && r.has("rigid_body", "N_B_previous")) {
      const auto F = r.vector("rigid_body", "F_G_previous"), N = r.vector("rigid_body", "N_B_previous");
      if (F.size() == 3 && N.size() == 3) {
        wrench_before.F_G = core::Vec3(F[0], F[1], F[2]);
        wrench_before.N_B = core::Vec3(N[0], N[1], N[2]);
      }
    }
    first_step = r.info().step;
    const double t = r.info().time;
    const int phase = phase_at(c, t - 0.5 * dt, d.period);
    place(t, cm_frame(body, state, wrench, is_free(phase)), "at the snapshot's time");
    read_blocks(r, solvers, parts);
    earlier_dir = std::filesystem::path(restart).parent_path().parent_path().string();
    log.info("restart from {}: step {}, t = {:.9g} s, t/T = {:.6g}, phase {}", restart, first_step, t,
             r.info().cycle, r.info().phase);
  } else {
    place(t0, cm_frame(body, state, wrench, false), "at the start");
    for (int pass = 0; pass < 2; ++pass)
      for (auto& s : solvers) {
        s->initialize(flow::State(fc.initial_pressure, fc.initial_velocity[0], fc.initial_velocity[1],
                                  fc.initial_velocity[2]),
                      t0 / tref);
      }
  }

  // Outputs: the rigid body's time series, the flow's history, the forces of each solid.
  const bool root = parallel::world_rank() == 0;
  std::unique_ptr<io::CsvWriter> csv, history, force_csv;
  if (root) {
    auto open = [&](const char* name, const std::vector<std::string>& columns, const std::string& units) {
      return open_series(out_dir, name, columns, units, restart.empty() ? -1 : first_step, earlier_dir);
    };
    csv = open("timeseries.csv", timeseries_columns(), timeseries_units());
    history = open(
        "flow_history.csv",
        {"step", "t", "subiterations", "relative_residual", "res_p", "res_u", "res_v", "res_w", "max_div"},
        "freeflight flow history of a flier, t [s]; the rest non-dimensional (u_ref, c_m): subiterations, "
        "relative_residual (largest over the blocks, relative to its peak in the step), res_* RMS of R/V "
        "per equation and max_div = max |div u| [u_ref/c_m] (largest over the blocks)");
    force_csv = open(
        "forces.csv", {"step", "t", "block", "Fx", "Fy", "Fz", "Fpx", "Fpy", "Fpz", "Nx", "Ny", "Nz"},
        "freeflight surface forces of each solid's wall (block = index in grid.blocks), SI, global axes: t "
        "[s]; F the fluid's force on the wall [N], Fp its pressure part [N]; N its torque about the flier's "
        "CM [N m]");
  }
  auto rows = [&](std::int64_t n, double t, const flow::IterationStats& st) {
    if (!root) return;
    csv->row(timeseries_values(n, t, d.period, state, wrench));
    if (n > 0) {
      history->row({double(n), t, double(st.iterations), st.relative_residual, st.residual[0], st.residual[1],
                    st.residual[2], st.residual[3], st.max_divergence});
    }
    for (std::size_t b : solids) {
      const forces::Wrench w = forces::integrate(*solvers[b], 4, p.nu, state.x_G / cm);
      const core::Vec3 F = w.force() * force_unit, Fp = w.pressure * force_unit, N = w.torque * torque_unit;
      force_csv->row(
          {double(n), t, double(b), F.x(), F.y(), F.z(), Fp.x(), Fp.y(), Fp.z(), N.x(), N.y(), N.z()});
    }
  };
  auto flush = [&]() {
    if (!root) return;
    csv->flush();
    history->flush();
    force_csv->flush();
  };
  if (first_step == 0) {
    wrench = aerodynamic_wrench();
    wrench_before = wrench;
    rows(0, t0, {});
  }

  SnapshotSeries series(out_dir, c.output.snapshots.keep);
  std::string last_snapshot = restart;
  auto snapshot = [&](std::int64_t n, double t, int phase) {
    const std::string path = series.path(n);
    std::vector<io::XdmfBlock> xdmf;
    {
      io::SnapshotWriter w(path);
      w.info(snapshot_info(c, n, t, dt, t / d.period, c.phases[static_cast<std::size_t>(phase)].name,
                           solvers[0]->time_levels()));
      w.attribute("/", "blocks", blocks_text);
      xdmf = write_blocks(w, solvers, parts);
      write_rigid_body(w, state, wrench);
      // The wrench one flow step earlier: the start of the next step's linear interpolation.
      w.vector("rigid_body", "F_G_previous",
               {wrench_before.F_G.x(), wrench_before.F_G.y(), wrench_before.F_G.z()},
               "N (aerodynamic force one step earlier, global axes)");
      w.vector("rigid_body", "N_B_previous",
               {wrench_before.N_B.x(), wrench_before.N_B.y(), wrench_before.N_B.z()},
               "N m (aerodynamic torque about the CM one step earlier, body axes)");
      w.commit();
    }
    series.add(n, t, xdmf);
    last_snapshot = path;
    log.info("snapshot written: {} (step {}, t/T = {:.6g}, phase {})", path, n, t / d.period,
             c.phases[static_cast<std::size_t>(phase)].name);
  };

  log.info(
      "run: flier in the fluid, {} steps of dt = {:.6g} s = {:.6g} t_ref (Re = {:.6g}), {} RK4 sub-steps",
      d.steps, dt, d.dt_nd, d.reynolds, substeps);
  core::PhaseTimers timers;
  core::Progress progress(std::max<std::int64_t>(d.steps - first_step, 1), c.output.progress_interval_s);
  const double wall0 = core::wall_seconds();
  int last_phase = -1;
  for (std::int64_t n = first_step + 1; n <= d.steps; ++n) {
    const double t_start = t0 + static_cast<double>(n - 1) * dt, t = t0 + static_cast<double>(n) * dt;
    const int phase = phase_at(c, t_start, d.period);
    const bool free = is_free(phase);
    if (phase != last_phase) {
      log.info("phase={} mode={} from t/T={:.6g}", c.phases[static_cast<std::size_t>(phase)].name,
               c.phases[static_cast<std::size_t>(phase)].mode, t_start / d.period);
      last_phase = phase;
    }
    const double step_wall0 = core::wall_seconds();
    if (free) {
      core::PhaseTimers::Scope scope(timers, "dynamics");
      state = body.advance(state, dt, substeps, wrench_before, wrench, mode);
      if (!state.x_G.allFinite() || !state.w_B.allFinite() || !state.e.allFinite()) {
        throw core::DivergedError(
            fmt::format("the rigid-body state is not finite after step {} (t = {:.6g} s)", n, t));
      }
    }
    flow::IterationStats st;
    try {
      {
        core::PhaseTimers::Scope scope(timers, "overset");
        place(t, cm_frame(body, state, wrench, free),
              fmt::format("at step {} (t/T = {:.6g})", n, t / d.period));
      }
      core::PhaseTimers::Scope scope(timers, "flow");
      st = step_blocks(solvers, d.dt_nd, t / tref, p.max_subiterations);
      for (const auto& s : solvers) s->check_finite(fmt::format("step {}", n));
    } catch (const core::DivergedError& e) {
      throw core::DivergedError(fmt::format(
          "step {} (t/T = {:.6g}): {}{}", n, t / d.period, e.what(),
          last_snapshot.empty() ? std::string() : "; the last good snapshot is kept: " + last_snapshot));
    }
    wrench_before = wrench;
    wrench = aerodynamic_wrench();
    {
      core::PhaseTimers::Scope scope(timers, "output");
      if (n % c.output.timeseries_every_steps == 0 || n == d.steps) rows(n, t, st);
    }
    core::KeyValueLine line;
    line.add("step", n)
        .add("t/T", t / d.period, "{:.5f}")
        .add("it", static_cast<std::int64_t>(st.iterations));
    line.add("res", st.relative_residual, "{:.2e}").add("div", st.max_divergence, "{:.2e}");
    line.add("Fz", wrench.F_G.z(), "{:.4e}").add("z", state.x_G.z(), "{:.4e}");
    line.add("dt_wall", core::wall_seconds() - step_wall0, "{:.3f}");
    log.info("{}", line.str());
    const int stopped = parallel::max_over_ranks(core::stop_signal());
    if (stopped || snapshot_due(c, d, n)) {
      core::PhaseTimers::Scope scope(timers, "snapshots");
      flush();
      snapshot(n, t, phase_at(c, t - 0.5 * dt, d.period));
    }
    if (stopped) {
      flush();
      log.warn("stopped by {} after step {} of {} (t/T = {:.6g}); continue with --restart {}",
               core::signal_name(stopped), n, d.steps, t / d.period, series.path(n));
      return 0;
    }
    if (auto pr = progress.update(n - first_step, core::wall_seconds() - wall0)) log.info("{}", *pr);
  }
  flush();
  const double wall = core::wall_seconds() - wall0;
  log.info("done: {} steps in {:.2f} s wall; final X = [{:.9g}, {:.9g}, {:.9g}] m; timeseries: {}", d.steps,
           wall, state.x_G.x(), state.x_G.y(), state.x_G.z(), path_in(out_dir, "timeseries.csv"));
  for (const auto& l : timers.report(wall)) log.info("{}", l);
  return 0;
}

}  // namespace freeflight::app
