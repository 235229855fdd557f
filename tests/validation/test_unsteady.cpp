// Unsteady verification of the flow solver against analytic solutions (method.md E.3): the 2-D
// Taylor-Green vortex (Taylor & Green 1937; energy decay exp(-4 nu t), BDF2 order in time, order in
// space) and Stokes' second problem (Stokes 1851, the oscillating plate; Schlichting & Gersten,
// Boundary-Layer Theory). Run on the solver directly; small grids to fit the CI budget.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "freeflight/flow/solver.hpp"
#include "freeflight/grid/generators.hpp"

using namespace freeflight;
using flow::State;
using flow::Vec3;

namespace {
constexpr double kPi = std::numbers::pi;

/// Periodic box [0, 2 pi]^2 x thin z, n points per side (seams stored twice).
grid::Block box(int n) {
  std::vector<double> x(n), z{0.0, 2 * kPi / (n - 1), 4 * kPi / (n - 1)};
  for (int i = 0; i < n; ++i) x[i] = 2 * kPi * i / (n - 1);
  grid::Block b = grid::make_cartesian("box", {x, x, z}, 2);
  b.compute_metrics();
  return b;
}

State taylor_green(const Vec3& p, double nu, double t) {
  const double F = std::exp(-2.0 * nu * t);
  return State(0.25 * (std::cos(2 * p.x()) + std::cos(2 * p.y())) * F * F, std::sin(p.x()) * std::cos(p.y()) * F,
               -std::cos(p.x()) * std::sin(p.y()) * F, 0.0);
}

struct TgResult {
  double energy_ratio, max_error;
  std::vector<double> u;  ///< u at every real point (for self-convergence in time)
};

TgResult run_taylor_green(int n, double dt, double t_end, double nu) {
  const grid::Block b = box(n);
  std::array<flow::FaceBc, 6> f;
  for (auto& q : f) q.type = flow::BcType::kPeriodic;
  flow::FlowParams p;
  p.nu = nu;
  p.beta = 10.0;
  p.cfl = 1000.0;
  p.max_subiterations = 200;
  p.residual_drop = 1e-7;  // converge the sub-iterations far below the time error
  p.divergence_tolerance = 1e-10;
  flow::BlockSolver s(b, f, p);
  s.set_state([&](const Vec3& x) { return taylor_green(x, nu, 0.0); }, 0.0);
  const double e0 = s.kinetic_energy();
  const int steps = static_cast<int>(std::lround(t_end / dt));
  for (int k = 1; k <= steps; ++k) s.step(dt, k * dt);
  TgResult r;
  r.energy_ratio = s.kinetic_energy() / e0;
  r.max_error = 0.0;
  for (int k = 0; k < 1; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const State exact = taylor_green(b.point(i, j, k), nu, t_end);
        r.max_error = std::max(r.max_error, std::abs(s.q(i, j, k)[1] - exact[1]));
        r.u.push_back(s.q(i, j, k)[1]);
      }
  return r;
}
}  // namespace

TEST(TaylorGreen, EnergyDecaysAsExpMinus4NuT) {
  const double nu = 0.05, T = 1.0;
  const TgResult r = run_taylor_green(33, 0.05, T, nu);
  const double exact = std::exp(-4.0 * nu * T);
  std::printf("Taylor-Green 33x33, dt 0.05, t 1: KE/KE0 = %.6f, exp(-4 nu t) = %.6f (rel. diff %.2e)\n",
              r.energy_ratio, exact, std::abs(r.energy_ratio - exact) / exact);
  EXPECT_NEAR(r.energy_ratio, exact, 0.005 * exact);
}

TEST(TaylorGreen, Bdf2IsSecondOrderInTime) {
  // Self-convergence on a fixed grid: the spatial error cancels in the differences.
  const double nu = 0.05, T = 1.0;
  const TgResult ref = run_taylor_green(17, 0.0125, T, nu);
  std::vector<double> err;
  for (double dt : {0.2, 0.1, 0.05}) {
    const TgResult r = run_taylor_green(17, dt, T, nu);
    double e = 0.0;
    for (std::size_t m = 0; m < r.u.size(); ++m) e = std::max(e, std::abs(r.u[m] - ref.u[m]));
    err.push_back(e);
  }
  std::printf("Taylor-Green time errors (dt 0.2, 0.1, 0.05): %.3e %.3e %.3e, ratios %.2f %.2f\n", err[0], err[1], err[2],
              err[0] / err[1], err[1] / err[2]);
  EXPECT_GT(err[0] / err[1], 3.3);
  EXPECT_GT(err[1] / err[2], 3.5);
}

TEST(TaylorGreen, AtLeastSecondOrderInSpace) {
  const double nu = 0.05, T = 0.5, dt = 0.01;
  std::vector<double> err;
  for (int n : {9, 17, 33}) err.push_back(run_taylor_green(n, dt, T, nu).max_error);
  std::printf("Taylor-Green space errors (9, 17, 33 points): %.3e %.3e %.3e, ratios %.2f %.2f\n", err[0], err[1], err[2],
              err[0] / err[1], err[1] / err[2]);
  EXPECT_GT(err[0] / err[1], 3.5);
  EXPECT_GT(err[1] / err[2], 3.5);
}

TEST(StokesPlate, AmplitudeAndPhaseAtThreeDepths) {
  // u(y, t) = U0 exp(-y/delta) cos(omega t - y/delta), delta = sqrt(2 nu / omega) (method.md E.3).
  const double nu = 0.01, omega = 1.0, delta = std::sqrt(2.0 * nu / omega), H = 25.0 * delta;
  const int ny = 61;
  const std::vector<double> y = grid::clustered_distances(ny, delta / 15.0, H);
  const std::vector<double> x{0.0, 0.1, 0.2}, z{0.0, 0.1, 0.2};
  grid::Block b = grid::make_cartesian("plate", {x, y, z}, 2);
  b.compute_metrics();
  std::array<flow::FaceBc, 6> f;
  f[0].type = f[1].type = f[4].type = f[5].type = flow::BcType::kPeriodic;
  f[2].type = flow::BcType::kWall;  // y = 0: the plate, u = cos(omega t)
  f[2].velocity = Vec3(1.0, 0.0, 0.0);
  f[2].angular_frequency = omega;
  f[3].type = flow::BcType::kSlip;  // far above: no stress
  flow::FlowParams p;
  p.nu = nu;
  p.beta = 10.0;
  p.cfl = 1000.0;
  p.max_subiterations = 30;
  p.residual_drop = 1e-5;
  p.divergence_tolerance = 1e-6;
  flow::BlockSolver s(b, f, p);
  s.initialize(State::Zero(), 0.0);
  const double period = 2.0 * kPi / omega, dt = period / 200.0;
  const int periods = 6, per = 200;
  // Least-squares fit of A cos(omega t - phi) = a cos(omega t) + c sin(omega t) over the last period.
  const double depths[3] = {0.5 * delta, delta, 2.0 * delta};
  double a[3] = {0, 0, 0}, c[3] = {0, 0, 0};
  for (int n = 1; n <= periods * per; ++n) {
    const double t = n * dt;
    s.step(dt, t);
    if (n > (periods - 1) * per) {
      for (int m = 0; m < 3; ++m) {
        // Linear interpolation in y at the depth.
        int j = 0;
        while (y[j + 1] < depths[m]) ++j;
        const double fr = (depths[m] - y[j]) / (y[j + 1] - y[j]);
        const double u = (1 - fr) * s.q(0, j, 0)[1] + fr * s.q(0, j + 1, 0)[1];
        a[m] += 2.0 / per * u * std::cos(omega * t);
        c[m] += 2.0 / per * u * std::sin(omega * t);
      }
    }
  }
  for (int m = 0; m < 3; ++m) {
    const double A = std::hypot(a[m], c[m]), phi = std::atan2(c[m], a[m]);
    const double A_exact = std::exp(-depths[m] / delta), phi_exact = depths[m] / delta;
    std::printf("Stokes plate at y = %.1f delta: amplitude %.5f (exact %.5f, rel. %.2e), phase %.5f rad (exact %.5f, "
                "rel. %.2e)\n",
                depths[m] / delta, A, A_exact, std::abs(A - A_exact) / A_exact, phi, phi_exact,
                std::abs(phi - phi_exact) / phi_exact);
    // Measured: amplitude 0.14/0.22/0.47%, phase 0.14/0.14/0.20% low; limits about twice that.
    EXPECT_NEAR(A, A_exact, 0.01 * A_exact);
    EXPECT_NEAR(phi, phi_exact, 0.004 * phi_exact);
  }
}
