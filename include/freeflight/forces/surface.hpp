// Surface forces (design.md `forces`): the pressure and viscous stress of a flow solution integrated
// over a wall face of its block, with the torque about a given point. Non-dimensional (rho = 1,
// lengths in L_ref, velocities in u_ref): forces in rho u_ref^2 L_ref^2, torques in rho u_ref^2 L_ref^3.
// Reads the solver; writes nothing.
#pragma once

#include "freeflight/flow/solver.hpp"

namespace freeflight::forces {

using flow::Vec3;

/// The force the fluid exerts on a wall (global axes) and its torque about `about`.
struct Wrench {
  Vec3 pressure = Vec3::Zero();  ///< integral of -p n dA (n into the fluid, i.e. out of the body)
  Vec3 viscous = Vec3::Zero();   ///< integral of tau . n dA, tau = nu (grad u + grad u^T)
  Vec3 torque = Vec3::Zero();    ///< integral of (x - about) x dF
  double area = 0.0;             ///< the wall's area
  Vec3 force() const { return pressure + viscous; }
};

/// Integrates over face `face` (0..5: imin, imax, jmin, jmax, kmin, kmax) of the solver's block, node
/// by node: each real face node (a periodic seam once) carries its dual area vector (the metric of the
/// face-normal direction), its pressure and its stress, the velocity gradient from central
/// differences along the face and second-order one-sided ones into the fluid. `nu` = 1/Re.
Wrench integrate(const flow::BlockSolver& s, int face, double nu, const Vec3& about);

}  // namespace freeflight::forces
