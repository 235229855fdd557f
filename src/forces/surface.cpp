#include "freeflight/forces/surface.hpp"

#include <fmt/format.h>

#include "freeflight/core/error.hpp"

namespace freeflight::forces {

Wrench integrate(const flow::BlockSolver& s, int face, double nu, const Vec3& about) {
  if (face < 0 || face > 5)
    throw core::InputError(fmt::format("forces: face {} does not exist (0..5)", face));
  const grid::Block& b = s.block();
  const grid::Dims n = b.dims();
  const int ext[3] = {n.ni, n.nj, n.nk};
  const int d = face / 2, e1 = (d + 1) % 3, e2 = (d + 2) % 3;
  const bool high = face % 2 == 1;
  const int plane = high ? ext[d] - 1 : 0, inward = high ? -1 : 1;
  if (ext[d] < 3)
    throw core::InputError(
        fmt::format("forces: block '{}' has fewer than 3 points off face {}", b.name(), face));
  Wrench w;
  // A periodic direction stores its seam twice: count it once.
  const int n1 = b.periodic()[e1] ? ext[e1] - 1 : ext[e1], n2 = b.periodic()[e2] ? ext[e2] - 1 : ext[e2];
  for (int a2 = 0; a2 < n2; ++a2)
    for (int a1 = 0; a1 < n1; ++a1) {
      auto at = [&](int off_d, int off1, int off2) {
        std::array<int, 3> idx{};
        idx[d] = plane + inward * off_d;
        idx[e1] = a1 + off1;
        idx[e2] = a2 + off2;
        return idx;
      };
      auto x = [&](const std::array<int, 3>& i) { return b.point(i[0], i[1], i[2]); };
      auto u = [&](const std::array<int, 3>& i) {
        const flow::State q = s.q(i[0], i[1], i[2]);
        return Vec3(q[1], q[2], q[3]);
      };
      // Derivatives along the three index directions (along the face: central, through the ghosts;
      // into the fluid: one-sided, second order; signed so that they are along +index).
      core::Mat3 dx, du;
      for (int m = 0; m < 3; ++m) {
        Vec3 gx, gu;
        if (m == d) {
          gx = (-3.0 * x(at(0, 0, 0)) + 4.0 * x(at(1, 0, 0)) - x(at(2, 0, 0))) * (0.5 * inward);
          gu = (-3.0 * u(at(0, 0, 0)) + 4.0 * u(at(1, 0, 0)) - u(at(2, 0, 0))) * (0.5 * inward);
        } else {
          const int o1 = m == e1 ? 1 : 0, o2 = m == e2 ? 1 : 0;
          gx = 0.5 * (x(at(0, o1, o2)) - x(at(0, -o1, -o2)));
          gu = 0.5 * (u(at(0, o1, o2)) - u(at(0, -o1, -o2)));
        }
        dx.col(m) = gx;
        du.col(m) = gu;
      }
      // grad u (rows: components of u, columns: d/dx_b) = du * dx^-1.
      const core::Mat3 G = du * dx.inverse();
      const core::Mat3 tau = nu * (G + G.transpose());
      const auto c = at(0, 0, 0);
      const Vec3 S = s.area_vector(d, c[0], c[1], c[2]) * static_cast<double>(inward);  // n dA into the fluid
      const double p = s.q(c[0], c[1], c[2])[0];
      const Vec3 fp = -p * S, fv = tau * S;
      w.pressure += fp;
      w.viscous += fv;
      w.torque += (x(c) - about).cross(fp + fv);
      w.area += S.norm();
    }
  return w;
}

}  // namespace freeflight::forces
