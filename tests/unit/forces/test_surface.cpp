// Surface integration against exact integrals on a sphere O-grid: a uniform pressure gives no net
// force, a linear pressure p = g.x the buoyancy-like force -V g (V = 4/3 pi R^3), a rigid rotation no
// viscous force, a linear shear flow the exact viscous force, and the area converges to 4 pi R^2.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "freeflight/forces/surface.hpp"
#include "freeflight/grid/generators.hpp"

using namespace freeflight;
using flow::State;
using flow::Vec3;

namespace {

constexpr double kR = 0.5;

/// A sphere O-grid of 2n x n points on the surface and n/2 + 1 evenly spaced shells to r = 2R (so
/// that the one-sided radial differences are exact for quadratic fields and refinement is uniform).
forces::Wrench integrate_field(int n, const std::function<State(const Vec3&)>& f, double nu = 0.01) {
  grid::Block b = grid::make_sphere("sphere", {2 * n + 1, n + 1, n / 2 + 1}, 2, kR, 2 * kR, kR / (n / 2));
  b.compute_metrics();
  std::array<flow::FaceBc, 6> faces;
  faces[0].type = faces[1].type = flow::BcType::kPeriodic;
  faces[2].type = faces[3].type = flow::BcType::kAxis;
  faces[4].type = flow::BcType::kFarfield;  // keep the field as set (no wall condition applied on top)
  faces[5].type = flow::BcType::kFarfield;
  flow::FlowParams p;
  p.nu = nu;
  flow::BlockSolver s(b, faces, p);
  // set_state applies the boundary conditions: farfield copies u into the face from inside and holds
  // p, so set the field through set_point afterwards, ghosts included.
  s.set_state(f, 0.0);
  const auto nn = b.dims();
  for (int k = -2; k < nn.nk + 2; ++k)
    for (int j = -2; j < nn.nj + 2; ++j)
      for (int i = -2; i < nn.ni + 2; ++i) s.set_point(i, j, k, f(b.point(i, j, k)));
  return forces::integrate(s, 4, nu, Vec3::Zero());
}

}  // namespace

TEST(Forces, PressureOnASphere) {
  const auto uniform = integrate_field(16, [](const Vec3&) { return State(2.5, 0, 0, 0); });
  EXPECT_LT(uniform.pressure.norm(), 1e-12);
  const double area = 4 * std::numbers::pi * kR * kR, volume = 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
  double last = 1.0;
  for (int n : {16, 32}) {
    const Vec3 g(0.3, -1.0, 2.0);
    const auto w = integrate_field(n, [&](const Vec3& x) { return State(g.dot(x), 0, 0, 0); });
    // -int p n dA = -int grad p dV = -V g.
    const double err = (w.pressure + volume * g).norm() / (volume * g.norm());
    const double area_err = std::abs(w.area / area - 1.0);
    std::printf("sphere %d x %d: linear pressure force error %.2e, area error %.2e\n", 2 * n, n, err,
                area_err);
    EXPECT_LT(err, n == 16 ? 3e-2 : 8e-3);
    EXPECT_LT(area_err, n == 16 ? 3e-2 : 8e-3);
    if (n == 32) EXPECT_GT(last / err, 3.0);  // second order
    last = err;
  }
}

TEST(Forces, ViscousStressOnASphere) {
  // Rigid rotation u = w x x: no strain, no viscous force or torque.
  const Vec3 om(0.2, -0.4, 0.7);
  const auto rot = integrate_field(16, [&](const Vec3& x) {
    const Vec3 u = om.cross(x);
    return State(0, u.x(), u.y(), u.z());
  });
  EXPECT_LT(rot.viscous.norm(), 1e-12);
  // Linear shear u = (a y, 0, 0): a constant symmetric stress tau = nu a (e_x e_y + e_y e_x), whose
  // force over a closed surface vanishes (to round-off: the dual areas sum to zero) and whose torque
  // int x x (tau n) dA = V eps_ijk tau_kj vanishes too (to the discretisation error of int x n dA).
  const double a = 1.5, nu = 0.02;
  const double volume = 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
  const auto shear = integrate_field(
      16, [&](const Vec3& x) { return State(0, a * x.y(), 0, 0); }, nu);
  EXPECT_LT(shear.viscous.norm(), 1e-12);
  EXPECT_LT(shear.torque.norm(), 2e-2 * nu * a * volume);
  // A stress that is not constant: u = (0, 0, b x^2) gives tau_xz = 2 nu b x, whose integral over the
  // sphere is int tau.n dA = int div tau dV = 2 nu b V e_z.
  const double bq = 0.8;
  for (int n : {16, 32}) {
    const auto w = integrate_field(
        n, [&](const Vec3& x) { return State(0, 0, 0, bq * x.x() * x.x()); }, nu);
    const double exact = 2 * nu * bq * volume;
    std::printf("sphere %d x %d: viscous force z %.6e (exact %.6e)\n", 2 * n, n, w.viscous.z(), exact);
    EXPECT_NEAR(w.viscous.z(), exact, (n == 16 ? 2e-2 : 6e-3) * exact);
    EXPECT_LT(std::hypot(w.viscous.x(), w.viscous.y()), 1e-3 * exact);
  }
}
