// Base wing-angle waveforms over one wingbeat, as functions of the phase s = t/T (cycles):
// Fourier series (Maeda's fruit-fly hover set is the default) or the Berman & Wang (2007) family.
// Values and derivatives are analytic. Angles in radians; derivatives per cycle and per cycle^2.
#pragma once

#include <array>
#include <memory>
#include <vector>

namespace freeflight::kinematics {

/// A value with its first and second derivatives.
struct Sample {
  double value = 0.0;
  double d1 = 0.0;
  double d2 = 0.0;
};

/// Positional, elevation and feathering angle (conventions in docs/frames.md).
struct AngleSet {
  Sample positional, elevation, feathering;
};

/// A base waveform: the three angles at phase s (periodic with period 1).
class Waveform {
 public:
  virtual ~Waveform() = default;
  /// The angles (rad) and their derivatives with respect to the phase at phase `s` (cycles).
  virtual AngleSet at(double s) const = 0;
};

/// angle(s) = a0 + sum_{n>=1} (a_n cos 2 pi n s + b_n sin 2 pi n s).
struct FourierCoefficients {
  std::vector<double> a, b;  ///< a_0..a_N, b_0..b_N (b_0 unused)
};

/// Fourier-series waveform.
class FourierWaveform final : public Waveform {
 public:
  FourierWaveform(FourierCoefficients positional, FourierCoefficients elevation, FourierCoefficients feathering);
  AngleSet at(double s) const override;

 private:
  std::array<FourierCoefficients, 3> m_series;
};

/// Berman & Wang (2007) parameters, angles in radians (method.md C.2).
struct BermanWangParameters {
  double phi_m, phi_k, phi_0, phi_phase;        ///< positional: amplitude, shape K in (0,1), mean, phase
  double theta_m, theta_phase, theta_0;         ///< elevation: amplitude, phase, mean
  int theta_n;                                  ///< elevation harmonic (1 oval, 2 figure-8)
  double eta_m, eta_c, eta_phase, eta_0;        ///< feathering: amplitude, shape C, phase, mean
};

/// phi = phi_m asin(K sin(2 pi s + phase)) / asin K + phi_0;
/// theta = theta_m cos(2 pi N s + phase) + theta_0;
/// eta = eta_m tanh(C sin(2 pi s + phase)) / tanh C + eta_0.
class BermanWangWaveform final : public Waveform {
 public:
  explicit BermanWangWaveform(const BermanWangParameters& p) : m_p(p) {}
  AngleSet at(double s) const override;

 private:
  BermanWangParameters m_p;
};

/// Mean, extremes and peak-to-peak of one angle over a cycle.
struct AngleStats {
  double mean = 0.0, min = 0.0, max = 0.0, s_min = 0.0, s_max = 0.0;
  double peak_to_peak() const { return max - min; }
};

/// Statistics of the positional (0), elevation (1) or feathering (2) angle of `w` over one cycle:
/// mean by the trapezoidal rule on 4096 points (exact for a Fourier series of lower degree), extremes
/// refined by Newton's method on the analytic derivative.
AngleStats angle_stats(const Waveform& w, int which);

/// The angle `which` of an AngleSet (0 positional, 1 elevation, 2 feathering).
const Sample& component(const AngleSet& a, int which);

}  // namespace freeflight::kinematics
