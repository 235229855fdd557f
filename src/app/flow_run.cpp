// The flow run kind: the flow solver alone on a case's blocks (case.type flow).
//   unsteady step n:  blocks placed at t_n (prescribed motions) -> connectivity -> flow step
//   steady "step" n:  pseudo-time iteration n of every block
#include <fmt/format.h>

#include "freeflight/app/probes.hpp"
#include "freeflight/app/run_kinds.hpp"
#include "freeflight/app/run_state.hpp"
#include "freeflight/app/setup.hpp"
#include "freeflight/config/options.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/flow/initial_fields.hpp"
#include "freeflight/kinematics/rigid_motion.hpp"

namespace freeflight::app {
namespace {

constexpr const char* kVar[4] = {"p", "u", "v", "w"};
constexpr int kSteadyEvery = 100;  ///< a steady run's log line and history row every this many iterations

class FlowRun final : public RunKind {
 public:
  FlowRun(const config::CaseConfig& c, const config::Derived& d, std::vector<grid::Block> blocks)
      : m_c(c), m_d(d), m_fc(*c.flow), m_steady(config::time_mode(c) == config::TimeMode::kSteady),
        m_flow(c, std::move(blocks), flow_params(*c.flow, d.reynolds)) {
    for (const auto& b : c.grid->blocks) {
      m_motion.push_back(b.motion ? std::optional(make_prescribed_motion(*b.motion)) : std::nullopt);
      m_moving = m_moving || b.motion.has_value();
    }
  }

  Clock clock() const override {
    Clock k;
    k.start = m_c.time.start;
    k.dt = m_steady ? 0.0 : m_d.dt_case;
    k.steps = m_steady ? m_fc.steady_max_iterations : m_d.steps;
    k.rows_every = k.line_every = m_steady ? kSteadyEvery : 1;
    k.sample_every = m_steady ? 0 : m_c.output.sample_every_steps;
    k.row_at_start = !m_steady;
    k.snapshot_at_end = m_steady;
    return k;
  }
  std::string banner() const override {
    const auto& p = m_flow.params();
    if (m_steady) {
      return fmt::format(
          "run: steady, up to {} pseudo-time iterations to a relative residual of {:.3g} (Re = {:.6g}, beta = {:.6g})",
          m_fc.steady_max_iterations, m_fc.steady_tolerance, m_d.reynolds, p.beta);
    }
    return fmt::format("run: unsteady, {} steps of dt = {:.6g} (Re = {:.6g}, beta = {:.6g})", m_d.steps, m_d.dt_case,
                       m_d.reynolds, p.beta);
  }
  std::string block_list() const override { return m_flow.block_list(); }

  void start() override {
    place(m_c.time.start, "at the start");
    const bool tg = config::initial_condition(m_fc) == config::InitialCondition::kTaylorGreen;
    const flow::State q0(m_fc.initial_pressure, m_fc.initial_velocity[0], m_fc.initial_velocity[1],
                         m_fc.initial_velocity[2]);
    const double t0 = m_c.time.start;
    m_flow.initialize([&](flow::BlockSolver& s) {
      if (tg) s.set_state(flow::taylor_green_vortex, t0);
      else s.initialize(q0, t0);
    });
    if (m_steady) m_flow.begin_steady();
  }
  std::int64_t restore(const io::SnapshotReader& r) override {
    place(r.info().time, "at the snapshot's time");
    read_flow_state(r, state());
    if (m_steady) m_flow.begin_steady();
    return m_steady ? 0 : r.info().step;
  }
  void open(TimeSeries& series) override {
    m_probes = std::make_unique<Probes>(m_c, m_flow, series);
    m_history = series.open(
        "flow_history.csv",
        {"step", "t", "kinetic_energy", "subiterations", "relative_residual", "res_p", "res_u", "res_v", "res_w",
         "max_div"},
        "freeflight flow history, non-dimensional: t [t_ref]; kinetic_energy = 1/2 sum |u|^2 V over the solved points "
        "[rho u_ref^2 L_ref^3] (overset blocks: summed over the blocks, their overlaps counted in each); subiterations "
        "(steady: iterations); relative_residual = L2 of the residual over its largest value in the step (overset: "
        "every block's solved points in one L2); res_* RMS of R/V per equation and max_div = max |div u| [u_ref/L_ref] (overset: the "
        "largest over the blocks)");
    if (m_flow.solids().empty()) return;
    m_forces = series.open(
        "forces.csv", {"step", "t", "block", "Fx", "Fy", "Fz", "Fpx", "Fpy", "Fpz", "Mx", "My", "Mz", "area"},
        "freeflight surface forces on each solid's wall (block = index in grid.blocks), non-dimensional, global axes: "
        "t [t_ref]; F = pressure + viscous force of the fluid on the wall [rho u_ref^2 L_ref^2]; Fp its pressure part; "
        "M torque about the origin [rho u_ref^2 L_ref^3]; area [L_ref^2]; steady runs: step = iteration");
  }

  bool advance(std::int64_t n, double t, Timers& timers) override {
    Timers::Scope scope(timers, "flow");
    if (m_steady) {
      m_stats = m_flow.iterate(static_cast<int>(n), m_fc.steady_tolerance);
      if (m_stats.converged || n == m_fc.steady_max_iterations) m_flow.check_finite(fmt::format("iteration {}", n));
      return !m_stats.converged;
    }
    if (m_moving) place(t, fmt::format("at step {} (t = {:.6g})", n, t));
    m_stats = m_flow.step(m_d.dt_flow, t);
    m_flow.check_finite(fmt::format("step {}", n));
    m_cap.record(m_stats, fmt::format("step {} (t = {:.6g})", n, t));
    return true;
  }
  void rows(std::int64_t n, double t) override {
    force_rows(n, t, true, false);
    const double ke = m_flow.kinetic_energy();
    if (!m_history) return;
    const flow::IterationStats& st = m_stats;
    m_history->row({double(n), t, ke, double(st.iterations), st.relative_residual, st.residual[0], st.residual[1],
                    st.residual[2], st.residual[3], st.max_divergence});
  }
  void sample(std::int64_t n, double t) override { m_probes->write(m_flow, n, t, true); }
  void step_line(std::int64_t n, double t, core::KeyValueLine& line) const override {
    const flow::IterationStats& st = m_stats;
    if (m_steady) {
      line.add("it", static_cast<std::int64_t>(st.iterations)).add("rel_res", st.relative_residual, "{:.3e}");
      for (int v = 0; v < 4; ++v) line.add(fmt::format("res_{}", kVar[v]), st.residual[v], "{:.3e}");
      line.add("div", st.max_divergence, "{:.3e}");
      return;
    }
    line.add("step", n).add("t", t).add("it", static_cast<std::int64_t>(st.iterations));
    line.add("res", st.relative_residual, "{:.2e}");
    for (int v = 0; v < 4; ++v) line.add(fmt::format("res_{}", kVar[v]), st.residual[v], "{:.2e}");
    line.add("div", st.max_divergence, "{:.2e}");
  }
  std::vector<io::XdmfBlock> write_state(io::SnapshotWriter& w) override { return app::write_state(w, state()); }
  SnapshotLabel label(std::int64_t, double) const override { return {0.0, "", m_flow.time_levels()}; }
  std::string finish(std::int64_t n, double t) override {
    if (m_steady) {
      const flow::IterationStats& st = m_stats;
      // Not converged is a warning, not an error: the run did what it was asked and its output is what
      // the iteration limit gave (exit 0; README, "Exit codes").
      core::logger().log(st.converged ? spdlog::level::info : spdlog::level::warn,
                         "steady: {} after {} iterations, relative residual {:.3e} (flow.steady_tolerance = {:.3g}), max "
                         "|div u| {:.3e} at ({}, {}, {})",
                         st.converged ? "converged" : "NOT converged (flow.steady_max_iterations reached)", st.iterations,
                         st.relative_residual, m_fc.steady_tolerance, st.max_divergence, st.worst[0] + 1,
                         st.worst[1] + 1, st.worst[2] + 1);
    } else {
      m_cap.report();
    }
    for (const auto& l : m_flow.load_report()) core::logger().info("{}", l);
    force_rows(n, t, false, true);
    m_probes->write(m_flow, m_steady ? 0 : n, t, false);
    return "";
  }

 private:
  RunState state() { return RunState{&m_flow, nullptr, nullptr, nullptr, m_d.dt_case}; }
  /// Moves the blocks with a prescribed motion to time t and connects overset blocks there.
  void place(double t, const std::string& when) {
    for (std::size_t b = 0; b < m_flow.size(); ++b)
      if (m_motion[b]) m_flow.move_block(b, kinematics::prescribed_motion(*m_motion[b], t));
    m_flow.moved(when);
  }
  /// Forces on the walls of the solids about the origin: rows of forces.csv and/or log lines.
  void force_rows(std::int64_t n, double t, bool to_csv, bool log_them) {
    const std::vector<forces::Wrench> walls = m_flow.wall_forces(flow::Vec3::Zero());
    for (std::size_t m = 0; m < walls.size(); ++m) {
      const std::size_t b = m_flow.solids()[m];
      const forces::Wrench& w = walls[m];
      const flow::Vec3 F = w.force();
      if (m_forces && to_csv) {
        m_forces->row({double(n), t, double(b), F.x(), F.y(), F.z(), w.pressure.x(), w.pressure.y(), w.pressure.z(),
                       w.torque.x(), w.torque.y(), w.torque.z(), w.area});
      }
      if (log_them) {
        core::logger().info(
            "forces on '{}': F = ({:.6g}, {:.6g}, {:.6g}), pressure part ({:.6g}, {:.6g}, {:.6g}), wall area {:.6g}",
            m_flow.block(b).name(), F.x(), F.y(), F.z(), w.pressure.x(), w.pressure.y(), w.pressure.z(), w.area);
      }
    }
  }

  const config::CaseConfig& m_c;
  const config::Derived& m_d;
  const config::FlowConfig& m_fc;
  const bool m_steady;
  FlowSystem m_flow;
  std::vector<std::optional<kinematics::PrescribedMotion>> m_motion;
  bool m_moving = false;
  flow::IterationStats m_stats;
  CapWatch m_cap{m_flow.params()};
  std::unique_ptr<Probes> m_probes;
  io::CsvWriter* m_history = nullptr;
  io::CsvWriter* m_forces = nullptr;
};

}  // namespace

std::unique_ptr<RunKind> make_flow_run(const config::CaseConfig& c, const config::Derived& d,
                                       std::vector<grid::Block> blocks) {
  return std::make_unique<FlowRun>(c, d, std::move(blocks));
}

}  // namespace freeflight::app
