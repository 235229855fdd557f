// Quaternion <-> rotation matrix <-> yaw/pitch/roll, in the convention of method.md B.1.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "freeflight/core/rotation.hpp"

using namespace freeflight::core;

namespace {
Quat random_unit_quaternion(std::mt19937& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(g), n(g), n(g), n(g));
  return q.normalized();
}
}  // namespace

TEST(Rotation, MatrixOfQuaternionIsProperOrthogonal) {
  std::mt19937 g(1);
  for (int i = 0; i < 100; ++i) {
    const Mat3 R = rotation_matrix(random_unit_quaternion(g));
    EXPECT_LT((R * R.transpose() - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  }
}

TEST(Rotation, QuaternionMatrixRoundTrip) {
  std::mt19937 g(2);
  for (int i = 0; i < 1000; ++i) {
    Quat q = random_unit_quaternion(g);
    if (q[0] < 0) q = -q;
    const Quat back = quaternion_from_matrix(rotation_matrix(q));
    EXPECT_LT((back - q).norm(), 1e-13) << q.transpose();
  }
}

TEST(Rotation, AxisRotationsMatchQuaternions) {
  // e = (cos t/2, sin t/2 * axis) is the rotation by t about the axis.
  const double t = 0.7;
  EXPECT_LT((rotation_matrix(Quat(std::cos(t / 2), std::sin(t / 2), 0, 0)) - rot_x(t)).norm(), 1e-15);
  EXPECT_LT((rotation_matrix(Quat(std::cos(t / 2), 0, std::sin(t / 2), 0)) - rot_y(t)).norm(), 1e-15);
  EXPECT_LT((rotation_matrix(Quat(std::cos(t / 2), 0, 0, std::sin(t / 2))) - rot_z(t)).norm(), 1e-15);
}

TEST(Rotation, HamiltonProductComposesRotations) {
  std::mt19937 g(3);
  const Quat a = random_unit_quaternion(g), b = random_unit_quaternion(g);
  EXPECT_LT((rotation_matrix(quat_multiply(a, b)) - rotation_matrix(a) * rotation_matrix(b)).norm(), 1e-14);
}

TEST(Rotation, SMatrixMapsQuaternionRateToBodyRate) {
  // e_dot = 1/2 S^T w and w = 2 S e_dot (S S^T = I for a unit quaternion).
  std::mt19937 g(4);
  const Quat e = random_unit_quaternion(g);
  const Vec3 w(0.3, -1.2, 0.5);
  const Quat e_dot = 0.5 * s_matrix(e).transpose() * w;
  EXPECT_LT((2.0 * s_matrix(e) * e_dot - w).norm(), 1e-14);
  // And R_dot = R [w]x: the body-frame form, not [w]x R (method.md B.1 pitfall).
  const double h = 1e-6;
  const Mat3 R_dot = (rotation_matrix((e + h * e_dot).normalized()) - rotation_matrix((e - h * e_dot).normalized())) /
                     (2 * h);
  EXPECT_LT((R_dot - rotation_matrix(e) * skew(w)).norm(), 1e-8);
}

TEST(Rotation, AttitudeRoundTripAndMeaning) {
  const double deg = std::numbers::pi / 180.0;
  for (double yaw : {-170.0, -30.0, 0.0, 45.0, 179.0})
    for (double pitch : {-80.0, -10.0, 0.0, 50.0, 89.0})
      for (double roll : {-120.0, 0.0, 33.0, 175.0}) {
        const Attitude a{yaw * deg, pitch * deg, roll * deg};
        const Attitude b = attitude_from_matrix(matrix_from_attitude(a));
        EXPECT_NEAR(b.yaw, a.yaw, 1e-12);
        EXPECT_NEAR(b.pitch, a.pitch, 1e-12);
        EXPECT_NEAR(b.roll, a.roll, 1e-12);
        // Through the quaternion too.
        const Attitude c = attitude_from_matrix(rotation_matrix(quaternion_from_matrix(matrix_from_attitude(a))));
        EXPECT_NEAR(c.pitch, a.pitch, 1e-12);
      }
  // Pitch is nose-up positive: the long axis x' rises above the horizontal.
  const Vec3 nose = matrix_from_attitude({0.0, 30 * deg, 0.0}) * Vec3::UnitX();
  EXPECT_NEAR(nose.z(), std::sin(30 * deg), 1e-15);
  // Positive roll lowers the right wing (-y').
  const Vec3 right = matrix_from_attitude({0.0, 0.0, 20 * deg}) * (-Vec3::UnitY());
  EXPECT_LT(right.z(), 0.0);
  // Positive yaw turns the nose to the left (+y).
  EXPECT_GT((matrix_from_attitude({10 * deg, 0.0, 0.0}) * Vec3::UnitX()).y(), 0.0);
}
