// The rigid-body run kind: the rigid body alone, driven by gravity and a zero, constant or
// quasi-steady aerodynamic wrench (rigid_body cases; fliers with dynamics.aerodynamics none, constant
// or quasi_steady). Every rank computes the same; rank 0 writes.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>

#include "freeflight/app/body_series.hpp"
#include "freeflight/app/flier_control.hpp"
#include "freeflight/app/quasi_steady.hpp"
#include "freeflight/app/run_kinds.hpp"
#include "freeflight/app/run_state.hpp"
#include "freeflight/app/setup.hpp"
#include "freeflight/app/snapshots.hpp"
#include "freeflight/config/options.hpp"
#include "freeflight/core/error.hpp"

namespace freeflight::app {
namespace {

constexpr double kRad2Deg = 180.0 / std::numbers::pi;


class RigidBodyRun final : public RunKind {
 public:
  RigidBodyRun(const config::CaseConfig& c, const config::Derived& d, const std::vector<grid::Block>& blocks)
      : m_c(c), m_d(d), m_flier(config::case_type(c) == config::CaseType::kFlier), m_body(make_rigid_body(c)),
        m_mode(make_wrench_mode(c)), m_blocks(app::block_list(blocks)), m_phases(c, d.period) {
    if (config::aerodynamics(*c.dynamics) == config::Aerodynamics::kConstant) {
      const auto& F = c.dynamics->constant_force;
      const auto& N = c.dynamics->constant_torque;
      m_wrench = {core::Vec3(F[0], F[1], F[2]), core::Vec3(N[0], N[1], N[2])};
    }
    if (config::aerodynamics(*c.dynamics) == config::Aerodynamics::kQuasiSteady) m_qs.emplace(c, d, m_body);
    if (c.control && c.control->mode == "lqr")
      m_ctl = std::make_unique<ControlLoop>(c, d, clock().per_cycle, [this](const config::CaseConfig& with) {
        m_qs.emplace(with, m_d, m_body);  // the model's wing kinematics follow the new schedule
      });
    m_state = make_initial_state(c, m_body);
  }

  Clock clock() const override {
    Clock k = body_clock(m_c, m_d, m_flier);
    k.debug_lines = true;  // cheap steps: their lines at debug level
    return k;
  }
  std::string banner() const override {
    return fmt::format("run: rigid body without a fluid (aerodynamics: {}), {} steps of dt = {:.6g} s, {} RK4 sub-steps",
                       m_c.dynamics->aerodynamics, m_d.steps, m_d.dt_case, m_c.dynamics->substeps);
  }
  std::string block_list() const override { return m_blocks; }
  void start() override {
    if (m_qs) m_wrench = (*m_qs)(m_c.time.start, m_state, false, m_wrench);
  }
  std::int64_t restore(const io::SnapshotReader& r) override {
    // The wrench comes from the case (none, constant) or, for the quasi-steady model, from the snapshot:
    // the model's body acceleration reads the last wrench, so a restart continues bit for bit.
    read_body_state(r, RunState{nullptr, &m_state, m_qs ? &m_wrench : nullptr, nullptr});
    if (m_ctl) m_ctl->restore(r);
    return r.info().step;
  }
  void open(TimeSeries& series) override {
    m_csv = series.open("timeseries.csv", timeseries_columns(), timeseries_units());
    if (m_ctl) m_ctl->open(series.open("control.csv", FlierController::columns(), ControlLoop::units()), m_state);
  }
  void on_cycle_end(std::int64_t cycle, double) override {
    if (m_ctl) m_ctl->cycle_end(cycle, m_state);
  }
  bool advance(std::int64_t n, double t, Timers& timers) override {
    const bool free = !m_flier || config::phase_mode(m_phases.at(clock().time(n - 1))) == config::PhaseMode::kFree;
    const int substeps = static_cast<int>(m_c.dynamics->substeps);
    if (free && m_qs) {
      Timers::Scope scope(timers, "dynamics");
      auto wrench = [&](double time, const dynamics::RigidState& s) {
        return with_disturbance(m_c, time, (*m_qs)(time, s, true, m_wrench));
      };
      m_state = m_body.advance_with(m_state, clock().time(n - 1), m_d.dt_case, substeps, wrench);
    } else if (free) {
      Timers::Scope scope(timers, "dynamics");
      const dynamics::Wrench w = with_disturbance(m_c, clock().time(n - 1) + 0.5 * m_d.dt_case, m_wrench);
      m_state = m_body.advance(m_state, m_d.dt_case, substeps, w, w, m_mode);
    }
    if (m_qs) {
      Timers::Scope scope(timers, "quasi_steady");
      m_wrench = (*m_qs)(t, m_state, free, m_wrench);  // the step's end, as the CFD's rows
    }
    if (m_ctl) m_ctl->measure(m_state);
    if (!m_state.x_G.allFinite() || !m_state.w_B.allFinite() || !m_state.e.allFinite()) {
      throw core::DivergedError(fmt::format("the rigid-body state is not finite after step {} (t = {:.6g} s)", n, t));
    }
    return true;
  }
  void rows(std::int64_t n, double t) override {
    if (m_csv) m_csv->row(timeseries_values(n, t, m_flier ? m_d.period : 0.0, m_state, m_wrench));
  }
  void step_line(std::int64_t n, double t, core::KeyValueLine& line) const override {
    line.add("step", n).add("t", t);
    if (m_flier) line.add("t/T", t / m_d.period, "{:.5f}");
    line.add("x", m_state.x_G.x()).add("z", m_state.x_G.z()).add("Vz", m_state.v_G.z());
    line.add("pitch", core::attitude_from_matrix(core::rotation_matrix(m_state.e)).pitch * kRad2Deg, "{:.4f}");
  }
  std::vector<io::XdmfBlock> write_state(io::SnapshotWriter& w) override {
    auto blocks = app::write_state(w, RunState{nullptr, &m_state, &m_wrench, nullptr});
    if (m_ctl) m_ctl->write(w);
    return blocks;
  }
  SnapshotLabel label(std::int64_t, double t) const override {
    if (!m_flier) return {};
    return {t / m_d.period, m_phases.of_snapshot(t, m_d.dt_case).name, 0};
  }
  std::string finish(std::int64_t, double) override {
    return fmt::format("final X = [{:.9g}, {:.9g}, {:.9g}] m; timeseries: {}", m_state.x_G.x(), m_state.x_G.y(),
                       m_state.x_G.z(), (std::filesystem::path(m_c.output.directory) / "timeseries.csv").string());
  }

 private:
  const config::CaseConfig& m_c;
  const config::Derived& m_d;
  const bool m_flier;
  const dynamics::RigidBody m_body;
  const dynamics::WrenchMode m_mode;
  const std::string m_blocks;
  PhaseLog m_phases;
  dynamics::Wrench m_wrench;  // `none`: zero aerodynamic force and torque
  std::optional<QuasiSteadyWrench> m_qs;
  std::unique_ptr<ControlLoop> m_ctl;
  dynamics::RigidState m_state;
  io::CsvWriter* m_csv = nullptr;
};

}  // namespace

std::unique_ptr<RunKind> make_rigid_body_run(const config::CaseConfig& c, const config::Derived& d,
                                             const std::vector<grid::Block>& blocks) {
  return std::make_unique<RigidBodyRun>(c, d, blocks);
}

}  // namespace freeflight::app
