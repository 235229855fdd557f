// The flier's cycle-by-cycle hover controller as a run uses it (control.mode: lqr; docs/control.md):
// the plant from the quasi-steady model about trim (app/modes, app/trim), a control::CycleController,
// the cycle means it measures, the schedule rows it sets, and what a snapshot must keep of it.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "freeflight/config/case_config.hpp"
#include "freeflight/config/derived.hpp"
#include "freeflight/control/cycle_controller.hpp"
#include "freeflight/dynamics/rigid_body.hpp"
#include "freeflight/io/snapshot.hpp"
#include "freeflight/io/timeseries.hpp"

namespace freeflight::app {

class FlierController {
 public:
  /// Builds the plant and the gains (trims on the model unless control.trim is given); logs both.
  FlierController(const config::CaseConfig& c, const config::Derived& d);
  /// After each step: adds the state to the current cycle's means.
  void measure(const dynamics::RigidState& s);
  /// At the end of cycle k: when the controller acts (k + 1 >= from_cycle), the schedule with cycle k + 1
  /// on set to its new parameters; otherwise nothing. Resets the means.
  std::optional<std::vector<config::ScheduleEntry>> cycle_end(std::int64_t k, const dynamics::RigidState& s);
  /// A run that starts (from a snapshot) at the end of cycle k = from_cycle - 1: the first decision from
  /// the state at that instant; the CM there is the target.
  std::vector<config::ScheduleEntry> start(std::int64_t k, const dynamics::RigidState& s);
  /// The schedule in force (the case's, then as the controller set it).
  const std::vector<config::ScheduleEntry>& schedule() const { return m_rows; }
  /// OUTPUT/control.csv's header and the row of the last decision.
  static std::vector<std::string> columns();
  const std::vector<double>& last_row() const { return m_last_row; }
  void write(io::SnapshotWriter& w) const;
  /// The controller's state from a snapshot; false when the snapshot has none (one written before the
  /// controller acted, e.g. the tethered phase's: the controller then starts afresh).
  bool read(const io::SnapshotReader& r);

 private:
  const config::CaseConfig& m_c;
  std::vector<config::ScheduleEntry> m_rows;
  std::int64_t m_per_cycle = 1;  ///< steps per cycle: control.csv's rows are keyed by the step of the decision
  std::unique_ptr<control::CycleController> m_ctl;
  double m_theta0 = 0.0, m_cm = 1.0;
  std::vector<double> m_sum;  ///< u, w, q, theta - theta0, x, z summed over the cycle's steps, then the count
  std::vector<double> m_target;  ///< x*, z* (m): the CM at the controller's first measurement's start; empty until then
  std::vector<double> m_last_row;
  std::vector<double> m_queue;  ///< decisions waiting out control.extra_delay_cycles, 3 values each

  std::vector<config::ScheduleEntry> decide(std::int64_t k, const control::Vector& x);
};

/// The controller as a run kind drives it (the rigid-body run on the quasi-steady model, the flier in
/// the fluid): OUTPUT/control.csv, the snapshot's part, the rules of a restart, and each new schedule
/// handed to the run, which rebuilds its wing kinematics from the case with that schedule.
class ControlLoop {
 public:
  using Reschedule = std::function<void(const config::CaseConfig& with_schedule)>;
  ControlLoop(const config::CaseConfig& c, const config::Derived& d, std::int64_t per_cycle, Reschedule reschedule);
  /// From a snapshot: the controller's state if it has one; a snapshot of the step ending cycle
  /// from_cycle - 1 without it starts the controller afresh in open(); a later one is refused.
  void restore(const io::SnapshotReader& r);
  /// control.csv (nullptr off rank 0 is fine) and, after a restore at the release, the first decision.
  void open(io::CsvWriter* csv, const dynamics::RigidState& s);
  static std::string units();
  void measure(const dynamics::RigidState& s) { m_ctl.measure(s); }
  void cycle_end(std::int64_t cycle, const dynamics::RigidState& s);
  void write(io::SnapshotWriter& w) const { m_ctl.write(w); }

 private:
  const config::CaseConfig& m_c;
  FlierController m_ctl;
  config::CaseConfig m_controlled;  ///< the case with the schedule the controller set
  std::int64_t m_per_cycle;
  Reschedule m_reschedule;
  io::CsvWriter* m_csv = nullptr;
  bool m_start = false;

  void apply(const std::vector<config::ScheduleEntry>& rows);
};

}  // namespace freeflight::app
