// The flier in the fluid: design.md's step, explicit coupling (the rigid body advances with the wrench
// of the previous flow step, held or linear over the step's RK4 sub-steps).
//
//   state(t_n)   = dynamics.advance(state(t_n-1), wrench(t_n-2), wrench(t_n-1))   free phases only
//   poses(t_n)   = kinematics at t_n in the CM frame of state(t_n)
//   blocks moved to the poses; connectivity rebuilt
//   flow.step(t_n-1 -> t_n)
//   wrench(t_n)  = forces on the body and wing walls (about the CM; N in body axes), SI
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include "freeflight/app/body_series.hpp"
#include "freeflight/app/flier_control.hpp"
#include "freeflight/app/flier_coupling.hpp"
#include "freeflight/app/flow_system.hpp"
#include "freeflight/app/junction.hpp"
#include "freeflight/app/remesh.hpp"
#include "freeflight/app/run_kinds.hpp"
#include "freeflight/app/run_state.hpp"
#include "freeflight/app/setup.hpp"
#include "freeflight/config/options.hpp"
#include "freeflight/core/error.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/parallel/environment.hpp"

namespace freeflight::app {
namespace {

using kinematics::FrameMotion;

class FlierRun final : public RunKind {
 public:
  FlierRun(const config::CaseConfig& c, const config::Derived& d, std::vector<grid::Block> blocks)
      : m_c(c), m_d(d), m_fc(c.flow ? *c.flow : config::FlowConfig{}), m_units(flier_units(c, d)),
        m_flow(c, std::move(blocks), flow_params(m_fc, d.reynolds)),
        m_body(make_rigid_body(c)), m_mode(make_wrench_mode(c)), m_pose(make_flier_pose(c, d)),
        m_start(m_pose.global(c.time.start, initial_cm_frame(c))), m_phases(c, d.period),
        m_remesh(remesh_enabled(c), m_flow) {
    for (const auto& b : c.grid->blocks) m_attached.push_back(config::attachment(b));
    m_state = make_initial_state(c, m_body);
    if (c.control && c.control->mode == "lqr")
      m_ctl = std::make_unique<ControlLoop>(c, d, clock().per_cycle, [this](const config::CaseConfig& with) {
        m_pose = make_flier_pose(with, m_d);  // the wings follow the new schedule (rows before it unchanged)
      });
  }

  Clock clock() const override { return body_clock(m_c, m_d, true); }
  std::string banner() const override {
    return fmt::format("run: flier in the fluid, {} steps of dt = {:.6g} s = {:.6g} t_ref (Re = {:.6g}), {} RK4 sub-steps",
                       m_d.steps, m_d.dt_case, m_d.dt_flow, m_d.reynolds, m_c.dynamics->substeps);
  }
  std::string block_list() const override { return m_flow.block_list(); }

  void start() override {
    place(m_c.time.start, cm_frame(m_body, m_state, m_wrench, false), "at the start");
    m_junction.record(m_flow, 0, m_c.time.start / m_d.period);
    m_remesh.set_home(m_flow, m_state.x_G / m_units.length);
    const flow::State q0(m_fc.initial_pressure, m_fc.initial_velocity[0], m_fc.initial_velocity[1],
                         m_fc.initial_velocity[2]);
    m_flow.initialize([&](flow::BlockSolver& s) { s.initialize(q0, m_c.time.start / m_d.t_ref); });
    m_walls = m_flow.wall_forces(m_state.x_G / m_units.length);
    m_wrench = flier_wrench(m_walls, m_state, m_units);
    m_wrench_before = m_wrench;
  }
  std::int64_t restore(const io::SnapshotReader& r) override {
    read_body_state(r, state());
    if (m_ctl) m_ctl->restore(r);  // the schedule before the blocks are placed
    if (m_remesh.read(r, r.attribute("/", "blocks") != m_flow.block_list())) {
      m_remesh.place(m_flow);
    } else {
      m_remesh.set_home(m_flow, m_state.x_G / m_units.length);
    }
    const double t = r.info().time;
    const bool free = is_free(m_phases.of_snapshot(t, m_d.dt_case));
    place(t, cm_frame(m_body, m_state, m_wrench, free), "at the snapshot's time");
    m_junction.record(m_flow, r.info().step, t / m_d.period);
    read_flow_state(r, state());
    return r.info().step;
  }
  void open(TimeSeries& series) override {
    m_csv = series.open("timeseries.csv", timeseries_columns(), timeseries_units());
    m_fluid_series.open(series);
    if (m_ctl) m_ctl->open(series.open("control.csv", FlierController::columns(), ControlLoop::units()), m_state);
  }
  void on_cycle_end(std::int64_t cycle, double) override {
    if (m_ctl) m_ctl->cycle_end(cycle, m_state);
  }

  /// The paper's step: rigid body -> kinematics and placement -> connectivity -> flow -> forces.
  bool advance(std::int64_t n, double t, Timers& timers) override {
    const bool free = is_free(m_phases.at(clock().time(n - 1)));
    if (free) {
      Timers::Scope scope(timers, "dynamics");
      advance_body(n, t);
    }
    if (const auto cells = m_remesh.cells_for(m_state.x_G / m_units.length); cells != std::array<int, 3>{0, 0, 0}) {
      Timers::Scope scope(timers, "remesh");
      m_remesh.shift(m_flow, cells, m_state.x_G / m_units.length, fmt::format("at step {} (t/T = {:.6g})", n, t / m_d.period));
    }
    {
      Timers::Scope scope(timers, "overset");
      place(t, cm_frame(m_body, m_state, m_wrench, free), fmt::format("at step {} (t/T = {:.6g})", n, t / m_d.period));
      m_junction.record(m_flow, n, t / m_d.period);
    }
    {
      Timers::Scope scope(timers, "flow");
      m_stats = m_flow.step(m_d.dt_flow, t / m_d.t_ref);
      m_flow.check_finite(fmt::format("step {}", n));
      m_cap.record(m_stats, fmt::format("step {} (t/T = {:.6g})", n, t / m_d.period));
    }
    m_wrench_before = m_wrench;
    m_walls = m_flow.wall_forces(m_state.x_G / m_units.length);  // once per step, on every rank
    m_wrench = flier_wrench(m_walls, m_state, m_units);
    if (m_ctl) m_ctl->measure(m_state);
    return true;
  }
  void rows(std::int64_t n, double t) override {
    if (!m_csv) return;
    m_csv->row(timeseries_values(n, t, m_d.period, m_state, m_wrench));
    m_fluid_series.rows(n, t, m_stats, m_flow, m_walls, m_units);
  }
  void step_line(std::int64_t n, double t, core::KeyValueLine& line) const override {
    line.add("step", n).add("t/T", t / m_d.period, "{:.5f}").add("it", static_cast<std::int64_t>(m_stats.iterations));
    line.add("res", m_stats.relative_residual, "{:.2e}").add("div", m_stats.max_divergence, "{:.2e}");
    line.add("Fz", m_wrench.F_G.z(), "{:.4e}").add("z", m_state.x_G.z(), "{:.4e}");
  }
  std::vector<io::XdmfBlock> write_state(io::SnapshotWriter& w) override {
    auto xdmf = app::write_state(w, state());
    m_remesh.write(w);
    if (m_ctl) m_ctl->write(w);
    return xdmf;
  }
  SnapshotLabel label(std::int64_t, double t) const override {
    return {t / m_d.period, m_phases.of_snapshot(t, m_d.dt_case).name, m_flow.time_levels()};
  }
  std::string finish(std::int64_t, double) override {
    m_cap.report();
    for (const auto& l : m_flow.load_report()) core::logger().info("{}", l);
    for (const auto& l : m_junction.report(m_flow)) core::logger().info("{}", l);
    if (m_remesh.enabled()) {
      const auto& o = m_remesh.offset_cells();
      core::logger().info("remesh: {} shifts of the background; its offset [{}, {}, {}] cells", m_remesh.shifts(), o[0], o[1], o[2]);
    }
    return fmt::format("final X = [{:.9g}, {:.9g}, {:.9g}] m; timeseries: {}", m_state.x_G.x(), m_state.x_G.y(),
                       m_state.x_G.z(), (std::filesystem::path(m_c.output.directory) / "timeseries.csv").string());
  }

 private:
  RunState state() { return RunState{&m_flow, &m_state, &m_wrench, &m_wrench_before, m_d.dt_case}; }
  static bool is_free(const config::PhaseConfig& p) { return config::phase_mode(p) == config::PhaseMode::kFree; }
  /// grid.remesh applies to runs with a free phase; it needs a Cartesian background.
  static bool remesh_enabled(const config::CaseConfig& c) {
    if (!c.grid->remesh || std::none_of(c.phases.begin(), c.phases.end(), is_free)) return false;
    const auto& bg = c.grid->blocks.front();
    if (bg.generator != "cartesian") {
      throw core::InputError(fmt::format("grid.remesh: the background '{}' is a `{}` block; remeshing moves a `cartesian` "
                                         "one (set grid.remesh: false)", bg.name, bg.generator));
    }
    return true;
  }

  void advance_body(std::int64_t n, double t) {
    m_state = m_body.advance(m_state, m_d.dt_case, static_cast<int>(m_c.dynamics->substeps), m_wrench_before, m_wrench, m_mode);
    if (!m_state.x_G.allFinite() || !m_state.w_B.allFinite() || !m_state.e.allFinite()) {
      throw core::DivergedError(fmt::format("the rigid-body state is not finite after step {} (t = {:.6g} s)", n, t));
    }
  }
  /// Moves the attached blocks to their parts' frames at t and connects the blocks there.
  void place(double t, const FrameMotion& cm_now, const std::string& when) {
    place_flier_blocks(m_flow, m_pose, m_start, m_attached, t, cm_now, m_units);
    m_flow.moved(when);
  }

  const config::CaseConfig& m_c;
  const config::Derived& m_d;
  const config::FlowConfig m_fc;
  const FlierUnits m_units;
  FlowSystem m_flow;
  const dynamics::RigidBody m_body;
  const dynamics::WrenchMode m_mode;
  kinematics::FlierPose m_pose;  ///< rebuilt when the controller sets a new schedule
  const kinematics::FlierPose::Global m_start;  ///< the parts' frames where the grid placed the blocks
  std::vector<config::Attachment> m_attached;
  PhaseLog m_phases;
  Remesher m_remesh;
  dynamics::RigidState m_state;
  dynamics::Wrench m_wrench, m_wrench_before;  ///< at the last two flow levels
  std::vector<forces::Wrench> m_walls;          ///< each solid's, at the last flow level (about the CM then)
  flow::IterationStats m_stats;
  CapWatch m_cap{m_flow.params()};
  JunctionWatch m_junction{m_flow};
  io::CsvWriter* m_csv = nullptr;
  FluidBodySeries m_fluid_series;
  std::unique_ptr<ControlLoop> m_ctl;
};

}  // namespace

std::unique_ptr<RunKind> make_flier_run(const config::CaseConfig& c, const config::Derived& d,
                                        std::vector<grid::Block> blocks) {
  if (blocks.size() < 2) throw core::InputError("a flier in the fluid needs a background block and the flier's blocks");
  return std::make_unique<FlierRun>(c, d, std::move(blocks));
}

}  // namespace freeflight::app
