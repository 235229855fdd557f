// A rigid frame moving relative to a parent frame: the one plain type for every rigid motion of the
// code (kinematics' body and wing frames, prescribed block motions, the placement of a grid block).
#pragma once

#include "freeflight/core/rotation.hpp"

namespace freeflight::core {

/// A frame C moving relative to a parent frame P, everything in P's components: R maps C -> P, p is
/// C's origin, v and a its velocity and acceleration, w and alpha C's angular velocity and acceleration
/// relative to P. A point fixed in C at x0 is at R x0 + p, moving with v + w x r and accelerating with
/// a + alpha x r + w x (w x r), r = R x0.
struct FrameMotion {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), a = Vec3::Zero();
  Vec3 w = Vec3::Zero(), alpha = Vec3::Zero();
};

}  // namespace freeflight::core
