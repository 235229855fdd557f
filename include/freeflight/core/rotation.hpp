// Vectors, rotation matrices and unit quaternions in the project's one convention
// (method.md B.1): scalar-first quaternion e = (e0, e1, e2, e3), R(e) maps body -> global,
// x_G = x_c + R_GB x_B. Angles in radians.
#pragma once

#include <Eigen/Dense>

namespace freeflight::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
/// Unit quaternion, scalar first: (e0, e1, e2, e3).
using Quat = Eigen::Vector4d;

/// Skew-symmetric matrix [a]x with [a]x b = a x b.
Mat3 skew(const Vec3& a);

/// Active rotations about the coordinate axes by `angle` (right-hand rule).
Mat3 rot_x(double angle);
Mat3 rot_y(double angle);
Mat3 rot_z(double angle);

/// Direction-cosine matrix R_GB (body -> global) of a unit quaternion (Maeda's DCM, method.md B.1).
Mat3 rotation_matrix(const Quat& e);

/// A unit quaternion of a proper rotation matrix (Shepperd's method), with e0 >= 0.
Quat quaternion_from_matrix(const Mat3& R);

/// Hamilton product a (x) b (scalar first).
Quat quat_multiply(const Quat& a, const Quat& b);

/// The 3x4 matrix S of the paper (eq. 11): e_dot = 1/2 S^T w_B and w_B = 2 S e_dot.
Eigen::Matrix<double, 3, 4> s_matrix(const Quat& e);

/// Body attitude angles in the project's flight convention (body axes x' forward, y' left, z' up):
/// R_GB = Rz(yaw) * Ry(-pitch) * Rx(roll). Pitch is the angle of the long axis x' above the horizontal
/// (nose-up positive); yaw turns the nose to the left (counter-clockwise seen from above); roll is
/// right-handed about x' (right wing down positive).
struct Attitude {
  double yaw = 0.0;
  double pitch = 0.0;
  double roll = 0.0;
};

/// R_GB of yaw, pitch, roll (convention above).
Mat3 matrix_from_attitude(const Attitude& a);
/// Yaw, pitch, roll of R_GB; pitch in [-pi/2, pi/2], yaw and roll in (-pi, pi].
Attitude attitude_from_matrix(const Mat3& R);

}  // namespace freeflight::core
