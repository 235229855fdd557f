// What the rigid-body runs share (with and without the fluid): OUTPUT/timeseries.csv's columns and
// rows, and the flier's phases.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "freeflight/app/time_loop.hpp"
#include "freeflight/config/case_config.hpp"
#include "freeflight/config/derived.hpp"
#include "freeflight/dynamics/rigid_body.hpp"

namespace freeflight::app {

/// Column names of timeseries.csv, in order, its units line, and one row (period 0: not a flier).
const std::vector<std::string>& timeseries_columns();
const std::string& timeseries_units();
std::vector<double> timeseries_values(std::int64_t step, double t, double period, const dynamics::RigidState& state,
                                      const dynamics::Wrench& wrench);

/// The steps of a rigid-body or flier run: dt_case from time.start to the run's end, rows every
/// output.timeseries_every_steps, wingbeat cycles when `cycles` (fliers).
Clock body_clock(const config::CaseConfig& c, const config::Derived& d, bool cycles);

/// Index of the phase a step starting at time t (s) belongs to (flier cases): the last one past its end.
int phase_at(const config::CaseConfig& c, double t, double period);

/// The flier's phase of each step, logged when it changes ("phase=free mode=free from t/T=5").
class PhaseLog {
 public:
  PhaseLog(const config::CaseConfig& c, double period) : m_c(c), m_period(period) {}
  /// The phase of the step that starts at t_start; logs it when it differs from the last step's.
  const config::PhaseConfig& at(double t_start);
  /// The phase a snapshot at time t (the end of a step) belongs to.
  const config::PhaseConfig& of_snapshot(double t, double dt) const;

 private:
  const config::CaseConfig& m_c;
  double m_period;
  int m_last = -1;
};

}  // namespace freeflight::app
