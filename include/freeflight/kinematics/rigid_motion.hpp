// Rigid motions of grid blocks as plain frame motions (core::FrameMotion): a prescribed motion from a
// case (translation plus rotation about a fixed axis, steady or oscillating) and the placement that
// carries a block fixed in a moving frame from that frame's first pose to its pose now.
#pragma once

#include "freeflight/core/frame_motion.hpp"

namespace freeflight::kinematics {

using core::FrameMotion;
using core::Vec3;

/// A prescribed block motion: velocity V and angular velocity Omega about `center` (a fixed axis);
/// with angular_frequency omega > 0 both oscillate as cos(omega t).
struct PrescribedMotion {
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  Vec3 center = Vec3::Zero();
  double angular_frequency = 0.0;
};

/// The placement at time t relative to the position at t = 0: displacement V f(t) and rotation angle
/// Omega f(t) about `center`, f = t, or sin(omega t)/omega when oscillating; x = R (x0 - c) + c + d,
/// written as x = R x0 + p, with the velocity and acceleration of that motion.
FrameMotion prescribed_motion(const PrescribedMotion& m, double t);

/// The placement of a block fixed in a frame whose pose was `start` (where the block's reference
/// coordinates were made) and is `now`: x = R x0 + p with R = R_now R_start^T, in the block's units
/// (lengths / `length`, times / `time`, velocities / `speed`).
FrameMotion placement(const FrameMotion& start, const FrameMotion& now, double length, double time, double speed);

}  // namespace freeflight::kinematics
