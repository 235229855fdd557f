#include "freeflight/kinematics/wing_kinematics.hpp"

#include <cmath>

namespace freeflight::kinematics {

Schedule::Schedule(std::vector<ScheduleRow> rows, double period, double blend_width)
    : m_rows(std::move(rows)), m_period(period), m_width(blend_width) {}

std::vector<double> Schedule::boundaries() const {
  std::vector<double> t;
  for (std::size_t k = 1; k < m_rows.size(); ++k) t.push_back((m_rows[k].first - 1) * m_period);
  return t;
}

namespace {

/// Smooth step from 0 at u <= 0 to 1 at u >= 1 built on tanh: s = (1 + tanh g) / 2 with
/// g = (u - 1/2) / (u (1 - u)). Every derivative vanishes at both ends, so a change of parameters
/// leaves the motion before the boundary untouched and is C-infinity across it.
Sample smooth_step(double u) {
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  const double D = u * u * (1.0 - u) * (1.0 - u);
  const double g = (u - 0.5) / (u * (1.0 - u));
  if (std::abs(g) > 40.0) return {g > 0 ? 1.0 : 0.0, 0.0, 0.0};  // tanh is +-1 to double precision
  const double N = u * u - u + 0.5;
  const double dg = N / D;
  const double dD = 2.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
  const double d2g = ((2.0 * u - 1.0) * D - N * dD) / (D * D);
  const double th = std::tanh(g), sech2 = 1.0 - th * th;
  return {0.5 * (1.0 + th), 0.5 * sech2 * dg, 0.5 * sech2 * (d2g - 2.0 * th * dg * dg)};
}

}  // namespace

Parameters Schedule::at(double t) const {
  Parameters p;
  if (m_rows.empty()) return p;
  p.amplitude.value = m_rows[0].amplitude;
  p.mean_positional.value = m_rows[0].mean_positional;
  p.aspa.value = m_rows[0].aspa;
  for (std::size_t k = 1; k < m_rows.size(); ++k) {
    const double tk = (m_rows[k].first - 1) * m_period;
    if (t <= tk) break;  // rows start in order: nothing later has begun
    const Sample s = smooth_step((t - tk) / m_width);
    const double ds = s.d1 / m_width, d2s = s.d2 / (m_width * m_width);
    auto blend = [&](Sample& out, double prev, double next) {
      const double jump = next - prev;
      out.value += s.value * jump;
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
