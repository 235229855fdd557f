#include "freeflight/kinematics/wing_kinematics.hpp"

#include <cmath>

namespace freeflight::kinematics {

Schedule::Schedule(std::vector<ScheduleRow> rows, double period, double blend_time)
    : m_rows(std::move(rows)), m_period(period), m_tau(blend_time) {}

std::vector<double> Schedule::boundaries() const {
  std::vector<double> t;
  for (std::size_t k = 1; k < m_rows.size(); ++k) t.push_back((m_rows[k].first - 1) * m_period);
  return t;
}

Parameters Schedule::at(double t) const {
  Parameters p;
  if (m_rows.empty()) return p;
  p.amplitude.value = m_rows[0].amplitude;
  p.mean_positional.value = m_rows[0].mean_positional;
  p.aspa.value = m_rows[0].aspa;
  for (std::size_t k = 1; k < m_rows.size(); ++k) {
    const double tk = (m_rows[k].first - 1) * m_period;
    const double u = (t - tk) / m_tau;
    // Far from the boundary tanh is exactly +-1 in double precision; skip the work.
    if (u < -40.0) continue;
    const double th = std::tanh(u), sech2 = 1.0 - th * th;
    const double s = 0.5 * (1.0 + th), ds = 0.5 * sech2 / m_tau, d2s = -sech2 * th / (m_tau * m_tau);
    auto blend = [&](Sample& out, double prev, double next) {
      const double jump = next - prev;
      out.value += s * jump;
      out.d1 += ds * jump;
      out.d2 += d2s * jump;
    };
    blend(p.amplitude, m_rows[k - 1].amplitude, m_rows[k].amplitude);
    blend(p.mean_positional, m_rows[k - 1].mean_positional, m_rows[k].mean_positional);
    blend(p.aspa, m_rows[k - 1].aspa, m_rows[k].aspa);
  }
  return p;
}

WingKinematics::WingKinematics(std::shared_ptr<const Waveform> base, Schedule schedule, double period,
                               double phase_shift)
    : m_base(std::move(base)), m_schedule(std::move(schedule)), m_period(period), m_shift(phase_shift) {
  const AngleStats st = angle_stats(*m_base, 0);
  m_base_amplitude = st.peak_to_peak();
  m_base_mean = st.mean;
}

WingAngles WingKinematics::at(double t) const {
  const double T = m_period;
  const AngleSet b = m_base->at(t / T + m_shift);
  const Parameters p = m_schedule.at(t);
  WingAngles w;
  // positional = mean + A (base - mean_base), A = Phi / Phi_base; d/dt of the base is d/ds / T.
  const double A = p.amplitude.value / m_base_amplitude, dA = p.amplitude.d1 / m_base_amplitude,
               d2A = p.amplitude.d2 / m_base_amplitude;
  const double dev = b.positional.value - m_base_mean, ddev = b.positional.d1 / T, d2dev = b.positional.d2 / (T * T);
  w.positional.value = p.mean_positional.value + A * dev;
  w.positional.d1 = p.mean_positional.d1 + dA * dev + A * ddev;
  w.positional.d2 = p.mean_positional.d2 + d2A * dev + 2.0 * dA * ddev + A * d2dev;
  w.elevation = {b.elevation.value, b.elevation.d1 / T, b.elevation.d2 / (T * T)};
  w.feathering = {b.feathering.value, b.feathering.d1 / T, b.feathering.d2 / (T * T)};
  w.aspa = p.aspa;
  return w;
}

}  // namespace freeflight::kinematics
