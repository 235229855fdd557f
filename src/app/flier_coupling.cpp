#include "freeflight/app/flier_coupling.hpp"

#include "freeflight/kinematics/rigid_motion.hpp"

namespace freeflight::app {
namespace {

using kinematics::FrameMotion;

/// The frame of a flier's part that a block is attached to (nullptr: the block stays put).
const FrameMotion* frame_of(const kinematics::FlierPose::Global& g, config::Attachment a) {
  switch (a) {
    case config::Attachment::kBody: return &g.body;
    case config::Attachment::kRightWing: return &g.right_wing;
    case config::Attachment::kLeftWing: return &g.left_wing;
    default: return nullptr;
  }
}

}  // namespace

FlierUnits flier_units(const config::CaseConfig& c, const config::Derived& d) {
  const double cm = *c.flier->mean_chord;
  return {cm, d.t_ref, d.u_ref, c.fluid.density * d.u_ref * d.u_ref * cm * cm};
}

FrameMotion cm_frame(const dynamics::RigidBody& body, const dynamics::RigidState& s, const dynamics::Wrench& w,
                     bool moving) {
  FrameMotion f;
  f.R = core::rotation_matrix(s.e);
  f.p = s.x_G;
  if (!moving) return f;
  f.v = s.v_G;
  f.w = f.R * s.w_B;
  const dynamics::RigidState rate = body.rate(s, w);
  f.a = rate.v_G;
  f.alpha = f.R * rate.w_B;  // d(R w_B)/dt = R dw_B/dt (the w x w term vanishes)
  return f;
}

void place_flier_blocks(FlowSystem& f, const kinematics::FlierPose& pose, const kinematics::FlierPose::Global& start,
                        const std::vector<config::Attachment>& attached, double t, const FrameMotion& cm_now,
                        const FlierUnits& u) {
  const kinematics::FlierPose::Global now = pose.global(t, cm_now);
  for (std::size_t b = 0; b < f.size(); ++b) {
    const FrameMotion *f0 = frame_of(start, attached[b]), *f1 = frame_of(now, attached[b]);
    if (f0 && f1) f.block(b).move(kinematics::placement(*f0, *f1, u.length, u.time, u.speed));
  }
}

dynamics::Wrench flier_wrench(const std::vector<forces::Wrench>& walls, const dynamics::RigidState& state,
                              const FlierUnits& u) {
  core::Vec3 F = core::Vec3::Zero(), N = core::Vec3::Zero();
  for (const forces::Wrench& w : walls) {
    F += w.force();
    N += w.torque;
  }
  dynamics::Wrench out;
  out.F_G = F * u.force;
  out.N_B = core::rotation_matrix(state.e).transpose() * (N * u.torque());
  return out;
}

}  // namespace freeflight::app
