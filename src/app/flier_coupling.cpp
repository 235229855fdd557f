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
    if (f0 && f1) f.move_block(b, kinematics::placement(*f0, *f1, u.length, u.time, u.speed));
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

void FluidBodySeries::open(TimeSeries& series) {
  m_history = series.open(
      "flow_history.csv", {"step", "t", "subiterations", "relative_residual", "res_p", "res_u", "res_v", "res_w", "max_div"},
      "freeflight flow history of a body in the fluid, t [s]; the rest non-dimensional (u_ref, L_ref): subiterations, "
      "relative_residual (every block's solved points in one L2, relative to its peak in the step), res_* RMS of R/V "
      "per equation and max_div = max |div u| [u_ref/L_ref] (largest over the blocks)");
  m_forces = series.open(
      "forces.csv", {"step", "t", "block", "Fx", "Fy", "Fz", "Fpx", "Fpy", "Fpz", "Nx", "Ny", "Nz"},
      "freeflight surface forces of each solid's wall (block = index in grid.blocks), SI, global axes: t "
      "[s]; F the fluid's force on the wall [N], Fp its pressure part [N]; N its torque about the moving body's "
      "CM [N m]");
}

void FluidBodySeries::rows(std::int64_t n, double t, const flow::IterationStats& st, const FlowSystem& f,
                           const std::vector<forces::Wrench>& walls, const FlierUnits& u) {
  if (!m_history) return;
  if (n > 0) {
    m_history->row({double(n), t, double(st.iterations), st.relative_residual, st.residual[0], st.residual[1],
                    st.residual[2], st.residual[3], st.max_divergence});
  }
  for (std::size_t m = 0; m < walls.size(); ++m) {
    const forces::Wrench& w = walls[m];
    const core::Vec3 F = w.force() * u.force, Fp = w.pressure * u.force, N = w.torque * u.torque();
    m_forces->row({double(n), t, double(f.solids()[m]), F.x(), F.y(), F.z(), Fp.x(), Fp.y(), Fp.z(), N.x(), N.y(), N.z()});
  }
}

}  // namespace freeflight::app
