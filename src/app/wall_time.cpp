#include "freeflight/app/wall_time.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "freeflight/config/options.hpp"
#include "freeflight/flow/solver.hpp"
#include "freeflight/parallel/decomposition.hpp"

namespace freeflight::app {
namespace {

/// The whole step of the shipped fly (overset connectivity, boundary conditions, fringes, forces, the
/// mass correction) over the kernel's share alone, measured with bench_fly_step and the calibration on
/// this machine in 2026 (3.3 s per step at 70 sub-iterations, 263k points, against 7.7e6 here).
constexpr double kOversetOverhead = 1.4;

std::string hours(double s) {
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

/// Point-sub-iterations of one sub-iteration of the system: every point once, the points of body-fitted
/// blocks (a wall face) flow.wall_block_subiterations times when the grid is overset.
double point_subiterations(const config::CaseConfig& c, const config::Derived& d) {
  double n = double(d.grid_points);
  if (!c.grid || c.grid->blocks.size() < 2 || !c.flow) return n;
  for (const auto& b : c.grid->blocks) {
    const auto& f = b.boundaries;
    bool wall = false;
    for (const auto* face : {&f.imin, &f.imax, &f.jmin, &f.jmax, &f.kmin, &f.kmax})
      wall = wall || config::boundary_type(*face) == config::BoundaryType::kWall;
    if (wall && b.dims) n += double(c.flow->wall_block_subiterations - 1) * double((*b.dims)[0] * (*b.dims)[1] * (*b.dims)[2]);
  }
  return n;
}

}  // namespace

double calibrate_flow_rate() {
  const int ni = 48, nj = 48, nk = 16, subits = 5, steps = 2;
  grid::Block b("calibration", {ni, nj, nk}, 2);
  for (int k = -2; k < nk + 2; ++k)
    for (int j = -2; j < nj + 2; ++j)
      for (int i = -2; i < ni + 2; ++i) {
        const double x = double(i) / (ni - 1), y = double(j) / (nj - 1), z = double(k) / (nk - 1);
        b.set_point(i, j, k, {x + 0.05 * std::sin(6.0 * y), y + 0.05 * std::sin(5.0 * x + z), 0.4 * z + 0.02 * std::cos(3.0 * x)});
      }
  b.compute_metrics();
  std::array<flow::FaceBc, 6> faces;
  for (auto& f : faces) f.type = flow::BcType::kFarfield;
  flow::FlowParams p;
  p.max_subiterations = subits;
  p.residual_drop = 1e-30;  // exactly `subits` sub-iterations
  flow::BlockSolver s(b, faces, p);
  s.set_state([](const flow::Vec3& x) { return flow::State(0.1 * std::sin(3 * x.x()), 1.0, 0.3 * std::sin(2 * x.z()), 0.1); },
              0.0);
  s.step(0.01, 0.01);  // first touch
  const auto t0 = std::chrono::steady_clock::now();
  for (int n = 0; n < steps; ++n) s.step(0.01, 0.02 + 0.01 * n);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  parallel::max_all(&seconds, 1);
  return double(ni) * nj * nk * subits * steps / std::max(seconds, 1e-9);
}

std::vector<std::string> wall_time_forecast(const config::CaseConfig& c, const config::Derived& d, double rate,
                                            int ranks, std::int64_t first_step) {
  const config::CaseType type = config::case_type(c);
  const bool cfd = type == config::CaseType::kFlow || type == config::CaseType::kSolid ||
                   (type == config::CaseType::kFlier && c.dynamics &&
                    config::aerodynamics(*c.dynamics) == config::Aerodynamics::kCfd);
  if (!cfd || !c.flow || d.grid_points <= 0 || rate <= 0) return {};
  const config::FlowConfig& f = *c.flow;
  const bool steady = config::time_mode(c) == config::TimeMode::kSteady;
  const bool overset = c.grid && c.grid->blocks.size() > 1;
  const std::int64_t steps = steady ? 1 : std::max<std::int64_t>(d.steps - first_step, 0);
  const std::int64_t per_step = steady ? f.steady_max_iterations : f.max_subiterations;
  const double work = double(steps) * double(per_step) * point_subiterations(c, d);
  const double seconds = work / (rate * ranks) * (overset ? kOversetOverhead : 1.0);
  const std::string what = steady ? fmt::format("a steady solve of up to {} iterations", per_step)
                                  : fmt::format("{} steps x up to {} sub-iterations", steps, per_step);
  const std::string repeats = overset && f.wall_block_subiterations > 1
                                  ? fmt::format(" (those of body-fitted blocks x {})", f.wall_block_subiterations)
                                  : "";
  std::string extra =
      overset ? fmt::format(", x {} for the overset work as measured on the shipped fly", kOversetOverhead) : "";
  if (overset && f.far_tiles_every > 1)
    extra += fmt::format("; less by the share of the far tiles, which take one sub-iteration in {}", f.far_tiles_every);
  return {fmt::format("estimated wall time: at most about {} on {} rank{} ({} x {} points{} at {:.2g} "
                      "point-sub-iterations/s per rank, measured now on a 48x48x16 block{}; steps that converge early "
                      "take less; the machine's speed varies, count on +-30%)",
                      hours(seconds), ranks, ranks == 1 ? "" : "s", what, d.grid_points, repeats, rate, extra)};
}

std::string release_workflow(const config::CaseConfig& c, const std::string& case_file) {
  if (config::case_type(c) != config::CaseType::kFlier || c.phases.size() < 2) return "";
  if (config::phase_mode(c.phases[0]) != config::PhaseMode::kTethered) return "";
  const std::int64_t release = c.phases[0].until_cycle;
  if (!c.time.steps_per_cycle) return "";
  const std::int64_t step = release * *c.time.steps_per_cycle;
  return fmt::format("this flier is released from its tethered phase at t/T = {} (step {}): the paper's workflow runs "
                     "the tethered case once and starts each free case from its snapshot there, e.g. freeflight {} "
                     "--restart <tethered output>/snapshots/snapshot_{:08d}.h5 (a run from scratch does both phases)",
                     release, step, case_file, step);
}

}  // namespace freeflight::app
