#include "freeflight/config/options.hpp"

#include <array>
#include <stdexcept>
#include <string_view>

namespace freeflight::config {
namespace {

/// The enum of `word` in `words` (the schema's list, in the enum's order). The reader has refused
/// every other word, so a miss is a programming error.
template <class E, std::size_t N>
E pick(const std::string& word, const std::array<std::string_view, N>& words) {
  for (std::size_t i = 0; i < N; ++i)
    if (words[i] == word) return static_cast<E>(i);
  throw std::logic_error("config: the option word '" + word + "' is not in its list");
}

}  // namespace

CaseType case_type(const CaseConfig& c) {
  return pick<CaseType>(c.case_.type, std::array<std::string_view, 4>{"flier", "rigid_body", "flow", "solid"});
}
TimeMode time_mode(const CaseConfig& c) {
  return pick<TimeMode>(c.time.mode, std::array<std::string_view, 2>{"unsteady", "steady"});
}
Limiter limiter(const FlowConfig& f) {
  return pick<Limiter>(f.limiter, std::array<std::string_view, 3>{"none", "minmod", "van_albada"});
}
SubIterations subiterations(const FlowConfig& f) {
  return pick<SubIterations>(f.subiterations, std::array<std::string_view, 2>{"lusgs", "newton_krylov"});
}
WallPressure wall_pressure(const FlowConfig& f) {
  return pick<WallPressure>(f.wall_pressure,
                            std::array<std::string_view, 3>{"extrapolate", "acceleration", "zero_gradient"});
}
ViscousVolume viscous_volume(const FlowConfig& f) {
  return pick<ViscousVolume>(f.viscous_volume, std::array<std::string_view, 2>{"face", "point_mean"});
}
MassCorrectionRule mass_correction_rule(const FlowConfig& f) {
  return pick<MassCorrectionRule>(f.mass_correction_rule, std::array<std::string_view, 2>{"residual", "receiver_flux"});
}
InitialCondition initial_condition(const FlowConfig& f) {
  return pick<InitialCondition>(f.initial_condition, std::array<std::string_view, 2>{"uniform", "taylor_green"});
}
BoundaryType boundary_type(const BoundaryConfig& b) {
  return pick<BoundaryType>(b.type, std::array<std::string_view, 9>{"wall", "farfield", "inlet", "outlet", "slip",
                                                                    "symmetry", "periodic", "overset", "axis"});
}
BodyShape body_shape(const BodyGenerator& g) {
  return pick<BodyShape>(g.shape, std::array<std::string_view, 2>{"maeda", "ellipsoid"});
}
WingSide wing_side(const WingGenerator& g) {
  return pick<WingSide>(g.side, std::array<std::string_view, 2>{"right", "left"});
}
Plot3dFormat plot3d_format(const Plot3dGenerator& g) {
  return pick<Plot3dFormat>(g.format, std::array<std::string_view, 2>{"binary", "ascii"});
}
Generator generator(const BlockConfig& b) {
  return pick<Generator>(b.generator,
                         std::array<std::string_view, 5>{"cartesian", "sphere", "body", "wing", "plot3d"});
}
Attachment attachment(const BlockConfig& b) {
  return pick<Attachment>(b.attached_to, std::array<std::string_view, 4>{"none", "body", "right_wing", "left_wing"});
}
Waveform waveform(const KinematicsConfig& k) {
  return pick<Waveform>(k.waveform, std::array<std::string_view, 2>{"fourier", "berman_wang"});
}
Aerodynamics aerodynamics(const DynamicsConfig& d) {
  return pick<Aerodynamics>(d.aerodynamics, std::array<std::string_view, 4>{"cfd", "none", "constant", "quasi_steady"});
}
WrenchInterpolation wrench_interpolation(const DynamicsConfig& d) {
  return pick<WrenchInterpolation>(d.wrench_interpolation, std::array<std::string_view, 2>{"hold", "linear"});
}
PhaseMode phase_mode(const PhaseConfig& p) {
  return pick<PhaseMode>(p.mode, std::array<std::string_view, 2>{"tethered", "free"});
}
TetheredBody tethered_body(const FlierConfig& f) {
  return pick<TetheredBody>(f.tethered_body, std::array<std::string_view, 2>{"fixed", "oscillating"});
}
int frozen_dof(const std::string& name) {
  constexpr std::array<std::string_view, 6> names{"x", "y", "z", "roll", "pitch", "yaw"};
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  throw std::logic_error("config: '" + name + "' is not a degree of freedom");
}

}  // namespace freeflight::config
