// The case's option words as enums: the one place where a word of the case file becomes a choice
// (the reader has already refused any other word). Each enum lists its words in the schema's order.
#pragma once

#include "freeflight/config/case_config.hpp"

namespace freeflight::config {

enum class CaseType { kFlier, kRigidBody, kFlow, kSolid };
enum class TimeMode { kUnsteady, kSteady };
enum class Limiter { kNone, kMinmod, kVanAlbada };
enum class SubIterations { kLuSgs, kNewtonKrylov };
enum class WallPressure { kExtrapolate, kAcceleration, kZeroGradient };
enum class ViscousVolume { kFace, kPointMean };
enum class MassCorrectionRule { kResidual, kReceiverFlux };
enum class InitialCondition { kUniform, kTaylorGreen };
enum class BoundaryType { kWall, kFarfield, kInlet, kOutlet, kSlip, kSymmetry, kPeriodic, kOverset, kAxis };
enum class BodyShape { kMaeda, kEllipsoid };
enum class WingSide { kRight, kLeft };
enum class Plot3dFormat { kBinary, kAscii };
enum class Generator { kCartesian, kSphere, kBody, kWing, kPlot3d };
enum class Attachment { kNone, kBody, kRightWing, kLeftWing };
enum class Waveform { kFourier, kBermanWang };
enum class Aerodynamics { kCfd, kNone, kConstant, kQuasiSteady };
enum class WrenchInterpolation { kHold, kLinear };
enum class PhaseMode { kTethered, kFree };
enum class TetheredBody { kFixed, kOscillating };

CaseType case_type(const CaseConfig& c);
TimeMode time_mode(const CaseConfig& c);
Limiter limiter(const FlowConfig& f);
SubIterations subiterations(const FlowConfig& f);
WallPressure wall_pressure(const FlowConfig& f);
ViscousVolume viscous_volume(const FlowConfig& f);
MassCorrectionRule mass_correction_rule(const FlowConfig& f);
InitialCondition initial_condition(const FlowConfig& f);
BoundaryType boundary_type(const BoundaryConfig& b);
BodyShape body_shape(const BodyGenerator& g);
WingSide wing_side(const WingGenerator& g);
Plot3dFormat plot3d_format(const Plot3dGenerator& g);
Generator generator(const BlockConfig& b);
Attachment attachment(const BlockConfig& b);
Waveform waveform(const KinematicsConfig& k);
Aerodynamics aerodynamics(const DynamicsConfig& d);
WrenchInterpolation wrench_interpolation(const DynamicsConfig& d);
PhaseMode phase_mode(const PhaseConfig& p);
TetheredBody tethered_body(const FlierConfig& f);

/// A DOF name of dynamics.frozen as its index: x, y, z (0-2), roll, pitch, yaw (3-5).
int frozen_dof(const std::string& name);

}  // namespace freeflight::config
