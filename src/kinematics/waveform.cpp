#include "freeflight/kinematics/waveform.hpp"

#include <cmath>
#include <numbers>

namespace freeflight::kinematics {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

Sample fourier(const FourierCoefficients& c, double s) {
  Sample r{c.a.empty() ? 0.0 : c.a[0], 0.0, 0.0};
  for (std::size_t n = 1; n < c.a.size(); ++n) {
    const double w = kTwoPi * static_cast<double>(n);
    const double cs = std::cos(w * s), sn = std::sin(w * s);
    const double a = c.a[n], b = n < c.b.size() ? c.b[n] : 0.0;
    r.value += a * cs + b * sn;
    r.d1 += w * (-a * sn + b * cs);
    r.d2 += -w * w * (a * cs + b * sn);
  }
  return r;
}

}  // namespace

FourierWaveform::FourierWaveform(FourierCoefficients positional, FourierCoefficients elevation,
                                 FourierCoefficients feathering)
    : m_series{std::move(positional), std::move(elevation), std::move(feathering)} {}

AngleSet FourierWaveform::at(double s) const {
  return {fourier(m_series[0], s), fourier(m_series[1], s), fourier(m_series[2], s)};
}

AngleSet BermanWangWaveform::at(double s) const {
  AngleSet out;
  {  // positional: phi_m / asin K * asin(K sin u), u = 2 pi s + phase
    const double u = kTwoPi * s + m_p.phi_phase, K = m_p.phi_k, scale = m_p.phi_m / std::asin(K);
    const double q = K * std::sin(u), dq = K * std::cos(u) * kTwoPi, d2q = -K * std::sin(u) * kTwoPi * kTwoPi;
    const double r = 1.0 / std::sqrt(1.0 - q * q);
    out.positional.value = scale * std::asin(q) + m_p.phi_0;
    out.positional.d1 = scale * r * dq;
    out.positional.d2 = scale * (r * d2q + q * r * r * r * dq * dq);
  }
  {  // elevation: theta_m cos(2 pi N s + phase) + theta_0
    const double w = kTwoPi * m_p.theta_n, u = w * s + m_p.theta_phase;
    out.elevation.value = m_p.theta_m * std::cos(u) + m_p.theta_0;
    out.elevation.d1 = -m_p.theta_m * w * std::sin(u);
    out.elevation.d2 = -m_p.theta_m * w * w * std::cos(u);
  }
  {  // feathering: eta_m / tanh C * tanh(C sin u)
    const double u = kTwoPi * s + m_p.eta_phase, C = m_p.eta_c, scale = m_p.eta_m / std::tanh(C);
    const double q = C * std::sin(u), dq = C * std::cos(u) * kTwoPi, d2q = -C * std::sin(u) * kTwoPi * kTwoPi;
    const double th = std::tanh(q), sech2 = 1.0 - th * th;
    out.feathering.value = scale * th + m_p.eta_0;
    out.feathering.d1 = scale * sech2 * dq;
    out.feathering.d2 = scale * (sech2 * d2q - 2.0 * th * sech2 * dq * dq);
  }
  return out;
}

const Sample& component(const AngleSet& a, int which) {
  return which == 0 ? a.positional : (which == 1 ? a.elevation : a.feathering);
}

AngleStats angle_stats(const Waveform& w, int which) {
  constexpr int kN = 4096;
  AngleStats st;
  double sum = 0.0;
  int i_min = 0, i_max = 0;
  double v_min = 1e300, v_max = -1e300;
  for (int i = 0; i < kN; ++i) {
    const double v = component(w.at(static_cast<double>(i) / kN), which).value;
    sum += v;  // periodic trapezoid: every point has weight 1/N
    if (v < v_min) v_min = v, i_min = i;
    if (v > v_max) v_max = v, i_max = i;
  }
  st.mean = sum / kN;
  auto refine = [&](int i) {
    double s = static_cast<double>(i) / kN;
    for (int it = 0; it < 50; ++it) {
      const Sample x = component(w.at(s), which);
      if (x.d2 == 0.0) break;
      const double step = x.d1 / x.d2;
      if (std::abs(step) > 1.0 / kN) break;  // stay in the bracket of the sampled extreme
      s -= step;
      if (std::abs(step) < 1e-15) break;
    }
    return s;
  };
  st.s_min = refine(i_min);
  st.s_max = refine(i_max);
  st.min = std::min(v_min, component(w.at(st.s_min), which).value);
  st.max = std::max(v_max, component(w.at(st.s_max), which).value);
  return st;
}

}  // namespace freeflight::kinematics
