// Wing angles over time: the base waveform, scaled per wingbeat by the schedule of stroke amplitude
// Phi, mean positional angle and anatomical stroke plane angle (paper Table 3), with the parameters of
// consecutive cycles blended by a hyperbolic-tangent step at the start of the cycle that changes them
// (method.md C.3, docs/frames.md). Everything analytic.
// Times in seconds, angles in radians, rates in rad/s and rad/s^2.
#pragma once

#include <memory>
#include <vector>

#include "freeflight/kinematics/waveform.hpp"

namespace freeflight::kinematics {

/// One schedule row: cycles first..last (1-based, inclusive), angles in radians.
struct ScheduleRow {
  int first = 1, last = 1;
  double amplitude = 0.0;        ///< Phi: peak-to-peak positional angle
  double mean_positional = 0.0;  ///< mean positional angle
  double aspa = 0.0;             ///< anatomical stroke plane angle
};

/// The blended per-cycle parameters at a time, with time derivatives.
struct Parameters {
  Sample amplitude, mean_positional, aspa;
};

/// Per-cycle parameters as smooth functions of time: p(t) = p_1 + sum_k s_k(t) (p_k - p_{k-1}), with
/// t_k the start of row k's first cycle, u = (t - t_k) / w and the tanh step
/// s_k = (1 + tanh((u - 1/2) / (u (1 - u)))) / 2 on 0 < u < 1 (0 before, 1 after): the change happens
/// within the first w of the new row's cycle, leaves everything before t_k exactly as it was, and is
/// smooth (all derivatives continuous) at both ends.
class Schedule {
 public:
  /// `rows` tile cycles 1..N in order; `period` T (s); `blend_width` w (s), at most T.
  Schedule(std::vector<ScheduleRow> rows, double period, double blend_width);
  Parameters at(double t) const;
  /// Times (s) at which the parameters change: the starts of rows 2..N.
  std::vector<double> boundaries() const;
  /// Last scheduled cycle.
  int last_cycle() const { return m_rows.empty() ? 0 : m_rows.back().last; }
  const std::vector<ScheduleRow>& rows() const { return m_rows; }

 private:
  std::vector<ScheduleRow> m_rows;
  double m_period, m_width;
};

/// Wing angles at a time, with rates and accelerations (rad, rad/s, rad/s^2).
struct WingAngles {
  Sample positional, elevation, feathering;
  Sample aspa;  ///< anatomical stroke plane angle of this instant
};

/// The scheduled kinematics of the right wing (the left mirrors it).
class WingKinematics {
 public:
  /// `base` waveform; `period` T (s); `phase_shift` (cycles): the base waveform is evaluated at
  /// phase t/T + phase_shift.
  WingKinematics(std::shared_ptr<const Waveform> base, Schedule schedule, double period, double phase_shift);
  WingAngles at(double t) const;
  double period() const { return m_period; }
  const Schedule& schedule() const { return m_schedule; }
  /// Peak-to-peak and mean of the base positional angle, the reference of the amplitude scaling
  /// positional = mean + (Phi / Phi_base) (base - mean_base).
  double base_amplitude() const { return m_base_amplitude; }
  double base_mean() const { return m_base_mean; }

 private:
  std::shared_ptr<const Waveform> m_base;
  Schedule m_schedule;
  double m_period, m_shift;
  double m_base_amplitude, m_base_mean;
};

}  // namespace freeflight::kinematics
