// The overset mass correction (app::FlowSystem, docs/method.md "The fly's step"): a sphere O-grid whose
// wall and overset faces fix its velocities all round cannot shed the mass excess its interpolated
// receivers bring, so its continuity residuals all take one sign (on the fly's grids the sub-iterations
// stall there: docs/method.md); with the correction they sum to about zero.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>

#include "freeflight/app/flow_system.hpp"
#include "freeflight/app/grids.hpp"
#include "freeflight/config/derived.hpp"
#include "freeflight/config/loader.hpp"

using namespace freeflight;

namespace {

/// A sphere (radius 0.5) in a box with a far field, flow impulsively started at u = 1: coarse grids.
config::CaseConfig sphere_in_box(bool correction) {
  const std::string text = fmt::format(R"(
case: {{name: sphere_in_box, type: flow}}
fluid: {{reynolds: 100}}
time: {{dt: 0.1, steps: 3}}
flow: {{beta: 10, cfl_tau: 50, max_subiterations: 40, residual_drop: 1.0e-12, divergence_tolerance: 1.0e-12,
        initial_velocity: [1.0, 0.0, 0.0], mass_correction: {}}}
grid:
  blocks:
    - name: box
      generator: cartesian
      dims: [31, 25, 25]
      cartesian: {{extent_min: [-4.0, -4.0, -4.0], extent_max: [6.0, 4.0, 4.0],
                  uniform_min: [-1.0, -1.0, -1.0], uniform_max: [1.5, 1.0, 1.0], max_stretch_ratio: 1.25}}
      boundaries:
        imin: {{type: farfield}}
        imax: {{type: farfield}}
        jmin: {{type: farfield}}
        jmax: {{type: farfield}}
        kmin: {{type: farfield}}
        kmax: {{type: farfield}}
    - name: sphere
      generator: sphere
      dims: [25, 15, 11]
      sphere: {{radius: 0.5, outer_radius: 1.4, wall_spacing: 0.02}}
      boundaries:
        imin: {{type: periodic}}
        imax: {{type: periodic}}
        jmin: {{type: axis}}
        jmax: {{type: axis}}
        kmin: {{type: wall}}
        kmax: {{type: overset}}
)",
                                       correction ? "true" : "false");
  return config::load_case({"sphere_in_box.yaml", text}, {});
}

struct Outcome {
  double relative_residual = 0.0;  ///< the system's, at the end of the last step
  double imbalance = 0.0;          ///< |sum R_p| / sum |R_p| over the sphere block's solved points
  double drag = 0.0;               ///< the wall's F_x
};

Outcome run(bool correction) {
  const config::CaseConfig c = sphere_in_box(correction);
  const config::Derived d = config::derive(c);
  const auto blocks = app::build_grids(c, d, "");
  app::FlowSystem f(c, blocks, app::flow_params(*c.flow, d.reynolds));
  f.connect("at the start");
  f.initialize([](flow::BlockSolver& s) { s.initialize(flow::State(0.0, 1.0, 0.0, 0.0), 0.0); });
  Outcome o;
  for (int n = 1; n <= 3; ++n) o.relative_residual = f.step(0.1, 0.1 * n).relative_residual;
  const flow::BlockSolver& s = f.block_solver(1);
  double net = 0.0, gross = 0.0;
  for (std::size_t p = 0; p < f.block(1).size(); ++p)
    if (s.solved(p)) net += s.residual()[0][p], gross += std::abs(s.residual()[0][p]);
  o.imbalance = std::abs(net) / gross;
  o.drag = f.wall_forces(flow::Vec3::Zero())[0].force().x();
  std::printf("mass correction %s: relative residual %.3e, sphere block |sum R_p| / sum |R_p| = %.3f, F_x = %.5f\n",
              correction ? "on" : "off", o.relative_residual, o.imbalance, o.drag);
  return o;
}

}  // namespace

TEST(MassCorrection, TheEnclosedBlocksContinuityResidualsSumToZero) {
  const Outcome off = run(false), on = run(true);
  // Without the correction the sphere block's continuity residuals nearly all take one sign (measured
  // |sum| / sum |.| = 0.976); with it they cancel (measured 0.012). The drag moves by 0.36%: the
  // correction changes the receivers by the interpolation's mass error only.
  EXPECT_GT(off.imbalance, 0.9);
  EXPECT_LT(on.imbalance, 0.05);
  EXPECT_NEAR(on.drag, off.drag, 0.01 * std::abs(off.drag));
  EXPECT_LT(on.relative_residual, 3e-3);
}
