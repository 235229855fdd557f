# Steady flow past a sphere at Re = U D / nu = 100 on a coarse grid (128k points, about 12 s on one core):
# for demonstrations and the plot scripts' tests. The validated case is sphere_re100.yaml (docs/overset.md).
# Published: C_D = 1.09 (Johnson & Patel 1999), recirculation length L_s / D = 0.87.
#
#   freeflight cases/validation/sphere_re100_coarse.yaml        # forces in output/sphere_re100_coarse/forces.csv
#   scripts/plot_validation.py sphere output/sphere_re100_coarse  # C_D, L_s / D, the wake line, PNG
#
# Measured (17 Dec 2026): C_D = 1.1327 (+3.9%), L_s / D = 0.745, separation 126.9 deg, 587 iterations:
# the sphere grid's angles (7.5 deg cells) and its outer face at 1.5 D (the wake beyond it on the box's
# 0.14 D cells) cost the accuracy; the box's walls 6 D from the axis about 1%.

case:
  name: sphere_re100_coarse
  type: flow
  description: Steady flow past a sphere at Re = 100, overset O-grid on a Cartesian box (coarse)

fluid:
  reynolds: 100

time:
  mode: steady

flow:
  beta: 5.0
  cfl_tau: 20.0
  steady_max_iterations: 3000
  steady_tolerance: 1.0e-5
  initial_velocity: [1.0, 0.0, 0.0]
  mass_correction_rule: receiver_flux   # one converged state (the residual rule's depends on the path by 3% here)
  wall_normal_lines: true               # the sphere grid's radial lines solved whole: half the iterations

grid:
  blocks:
    - name: box
      generator: cartesian
      dims: [61, 41, 41]
      cartesian:
        extent_min: [-6.0, -6.0, -6.0]
        extent_max: [14.0, 6.0, 6.0]
        uniform_min: [-1.1, -1.1, -1.1]
        uniform_max: [2.6, 1.1, 1.1]
        max_stretch_ratio: 1.15
      boundaries:
        imin: {type: inlet, velocity: [1.0, 0.0, 0.0]}
        imax: {type: outlet, pressure: 0.0}
        jmin: {type: slip}
        jmax: {type: slip}
        kmin: {type: slip}
        kmax: {type: slip}
    - name: sphere
      generator: sphere
      dims: [41, 25, 25]
      sphere: {radius: 0.5, outer_radius: 1.5, wall_spacing: 0.01}
      boundaries:
        imin: {type: periodic}
        imax: {type: periodic}
        jmin: {type: axis}
        jmax: {type: axis}
        kmin: {type: wall}
        kmax: {type: overset}

output:
  progress_interval_s: 10
  lines:
    - {name: wake, start: [0.5, 0.0, 0.0], end: [3.5, 0.0, 0.0], points: 301}
