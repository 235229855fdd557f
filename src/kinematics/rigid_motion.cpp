#include "freeflight/kinematics/rigid_motion.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace freeflight::kinematics {

FrameMotion prescribed_motion(const PrescribedMotion& m, double t) {
  const Vec3 &V = m.velocity, &W = m.angular_velocity, &c = m.center;
  const double om = m.angular_frequency;
  const double f = om > 0 ? std::sin(om * t) / om : t, f1 = om > 0 ? std::cos(om * t) : 1.0,
               f2 = om > 0 ? -om * std::sin(om * t) : 0.0;
  const Vec3 theta = W * f;
  FrameMotion r;
  r.R = theta.norm() > 0 ? core::Mat3(Eigen::AngleAxisd(theta.norm(), theta.normalized())) : core::Mat3::Identity();
  r.w = W * f1;
  r.alpha = W * f2;
  const Vec3 Rc = r.R * c;
  r.p = c + V * f - Rc;
  r.v = V * f1 - r.w.cross(Rc);
  r.a = V * f2 - r.alpha.cross(Rc) - r.w.cross(r.w.cross(Rc));
  return r;
}

FrameMotion placement(const FrameMotion& start, const FrameMotion& now, double length, double time, double speed) {
  FrameMotion m;
  m.R = now.R * start.R.transpose();
  const Vec3 p_frame = now.p / length;
  m.p = p_frame - m.R * (start.p / length);
  m.w = now.w * time;
  m.alpha = now.alpha * time * time;
  const Vec3 r = m.p - p_frame;  // from the frame's origin to the point the placement calls p
  m.v = now.v / speed + m.w.cross(r);
  m.a = now.a * time / speed + m.alpha.cross(r) + m.w.cross(m.w.cross(r));
  return m;
}

}  // namespace freeflight::kinematics
