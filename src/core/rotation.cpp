#include "freeflight/core/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace freeflight::core {

Mat3 skew(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

Mat3 rot_x(double t) {
  const double c = std::cos(t), s = std::sin(t);
  Mat3 m;
  m << 1, 0, 0, 0, c, -s, 0, s, c;
  return m;
}

Mat3 rot_y(double t) {
  const double c = std::cos(t), s = std::sin(t);
  Mat3 m;
  m << c, 0, s, 0, 1, 0, -s, 0, c;
  return m;
}

Mat3 rot_z(double t) {
  const double c = std::cos(t), s = std::sin(t);
  Mat3 m;
  m << c, -s, 0, s, c, 0, 0, 0, 1;
  return m;
}

Mat3 rotation_matrix(const Quat& e) {
  const double e0 = e[0], e1 = e[1], e2 = e[2], e3 = e[3];
  Mat3 R;
  R << e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3, 2 * (e1 * e2 - e0 * e3), 2 * (e1 * e3 + e0 * e2),
      2 * (e1 * e2 + e0 * e3), e0 * e0 - e1 * e1 + e2 * e2 - e3 * e3, 2 * (e2 * e3 - e0 * e1),
      2 * (e1 * e3 - e0 * e2), 2 * (e2 * e3 + e0 * e1), e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3;
  return R;
}

Quat quaternion_from_matrix(const Mat3& R) {
  // Shepperd: pick the largest of the four squared components for a well-conditioned division.
  const double tr = R.trace();
  const double c[4] = {1.0 + tr, 1.0 + 2.0 * R(0, 0) - tr, 1.0 + 2.0 * R(1, 1) - tr, 1.0 + 2.0 * R(2, 2) - tr};
  const int k = static_cast<int>(std::max_element(c, c + 4) - c);
  const double s = 2.0 * std::sqrt(std::max(c[k], 0.0));  // = 4 |e_k|
  Quat e;
  switch (k) {
    case 0:
      e << s / 4, (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s;
      break;
    case 1:
      e << (R(2, 1) - R(1, 2)) / s, s / 4, (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s;
      break;
    case 2:
      e << (R(0, 2) - R(2, 0)) / s, (R(0, 1) + R(1, 0)) / s, s / 4, (R(1, 2) + R(2, 1)) / s;
      break;
    default:
      e << (R(1, 0) - R(0, 1)) / s, (R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, s / 4;
      break;
  }
  if (e[0] < 0) e = -e;
  return e.normalized();
}

Quat quat_multiply(const Quat& a, const Quat& b) {
  Quat r;
  r[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  r[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  r[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  r[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
  return r;
}

Eigen::Matrix<double, 3, 4> s_matrix(const Quat& e) {
  Eigen::Matrix<double, 3, 4> S;
  S << -e[1], e[0], e[3], -e[2], -e[2], -e[3], e[0], e[1], -e[3], e[2], -e[1], e[0];
  return S;
}

Mat3 matrix_from_attitude(const Attitude& a) { return rot_z(a.yaw) * rot_y(-a.pitch) * rot_x(a.roll); }

Attitude attitude_from_matrix(const Mat3& R) {
  Attitude a;
  a.pitch = std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  a.yaw = std::atan2(R(1, 0), R(0, 0));
  a.roll = std::atan2(R(2, 1), R(2, 2));
  return a;
}

}  // namespace freeflight::core
