#include "freeflight/app/flow_run.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "freeflight/core/error.hpp"
#include "freeflight/core/files.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/core/progress.hpp"
#include "freeflight/flow/solver.hpp"
#include "freeflight/grid/locate.hpp"
#include "freeflight/io/timeseries.hpp"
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

/// Samples the solution along every output line into OUTPUT/lines/NAME.csv.
void write_lines(const config::CaseConfig& c, const flow::BlockSolver& s, const std::string& out_dir) {
  if (c.output.lines.empty()) return;
  const std::string dir = (std::filesystem::path(out_dir) / "lines").string();
  core::ensure_directory(dir);
  for (const auto& line : c.output.lines) {
    const flow::Vec3 a(line.start[0], line.start[1], line.start[2]), b(line.end[0], line.end[1], line.end[2]);
    io::CsvWriter csv((std::filesystem::path(dir) / (line.name + ".csv")).string(), {"s", "x", "y", "z", "p", "u", "v", "w"},
                      "freeflight line probe, non-dimensional (reference length, velocity, density): s = distance "
                      "along the line, x y z position, p pressure, u v w velocity");
    for (std::int64_t m = 0; m < line.points; ++m) {
      const flow::Vec3 x = a + (b - a) * (static_cast<double>(m) / static_cast<double>(line.points - 1));
      const auto cp = grid::locate(s.block(), x);
      if (!cp) {
        throw core::InputError(fmt::format("output line '{}': point ({}, {}, {}) lies outside the grid", line.name,
                                           x.x(), x.y(), x.z()));
      }
      const auto w = cp->weights();
      flow::State q = flow::State::Zero();
      for (int k = 0; k < 8; ++k) q += w[k] * s.q(cp->cell[0] + (k & 1), cp->cell[1] + ((k >> 1) & 1), cp->cell[2] + ((k >> 2) & 1));
      csv.row({(x - a).norm(), x.x(), x.y(), x.z(), q[0], q[1], q[2], q[3]});
    }
    csv.flush();
    core::logger().info("line '{}' written to {}", line.name, csv.path());
  }
}

}  // namespace

int run_flow(const config::CaseConfig& c, const config::Derived& d, const std::vector<grid::Block>& blocks,
             const std::string& out_dir) {
  auto& log = core::logger();
  if (blocks.size() != 1) {
    throw core::InputError(fmt::format("this flow case has {} blocks: several blocks need the overset coupling, which "
                                       "is not implemented yet (one block works)",
                                       blocks.size()));
  }
  if (parallel::world_size() > 1) {
    throw core::InputError("the flow solver runs on one rank in this version: MPI decomposition is not implemented yet");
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
  flow::BlockSolver solver(blocks[0], fbc, p);
  solver.initialize(flow::State(fc.initial_pressure, fc.initial_velocity[0], fc.initial_velocity[1],
                                fc.initial_velocity[2]),
                    c.time.start);
  core::PhaseTimers timers;
  const double wall0 = core::wall_seconds();
  if (c.time.mode == "steady") {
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
        line.add("res_p", s.residual[0], "{:.3e}").add("res_u", s.residual[1], "{:.3e}").add("res_v", s.residual[2], "{:.3e}");
        line.add("div", s.max_divergence, "{:.3e}");
        log.info("{}", line.str());
        if (auto pr = progress.update(s.iterations, core::wall_seconds() - wall0)) log.info("{}", *pr);
      });
    }
    solver.check_finite(st.iterations);
    log.info("steady: {} after {} iterations, relative residual {:.3e}, max |div u| {:.3e} at ({}, {}, {})",
             st.converged ? "converged" : "NOT converged (iteration limit)", st.iterations, st.relative_residual,
             st.max_divergence, st.worst[0] + 1, st.worst[1] + 1, st.worst[2] + 1);
  } else {
    core::Progress progress(d.steps, c.output.progress_interval_s);
    log.info("run: unsteady, {} steps of dt = {:.6g} (Re = {:.6g}, beta = {:.6g})", d.steps, d.dt, d.reynolds, p.beta);
    for (std::int64_t n = 1; n <= d.steps; ++n) {
      const double t = c.time.start + static_cast<double>(n) * d.dt;
      const double w0 = core::wall_seconds();
      flow::IterationStats st;
      {
        core::PhaseTimers::Scope scope(timers, "flow");
        st = solver.step(d.dt, t);
      }
      solver.check_finite(n);
      core::KeyValueLine line;
      line.add("step", n).add("t", t).add("it", static_cast<std::int64_t>(st.iterations));
      line.add("res", st.relative_residual, "{:.2e}").add("div", st.max_divergence, "{:.2e}");
      line.add("dt_wall", core::wall_seconds() - w0, "{:.3f}");
      log.info("{}", line.str());
      if (auto pr = progress.update(n, core::wall_seconds() - wall0)) log.info("{}", *pr);
    }
  }
  if (parallel::world_rank() == 0) {
    core::PhaseTimers::Scope scope(timers, "output");
    write_lines(c, solver, out_dir);
  }
  const double wall = core::wall_seconds() - wall0;
  log.info("done in {:.2f} s wall", wall);
  for (const auto& line : timers.report(wall)) log.info("{}", line);
  return 0;
}

}  // namespace freeflight::app
