# Steady flow past a sphere at Re = U D / nu = 100 (method.md E.2): a body-fitted O-grid around the
# sphere (D = 1) overset on a Cartesian box with a uniform core around it. Published: C_D = 1.09
# (Johnson & Patel 1999; Mittal), recirculation length L_s / D = 0.87 behind the sphere.
#
#   freeflight cases/validation/sphere_re100.yaml        # forces in output/sphere_re100/forces.csv
#   scripts/plot_validation.py sphere output/sphere_re100  # C_D, L_s / D, the wake line, PNG
#
# C_D = F_x / (1/2 rho U^2 pi D^2 / 4) with rho = U = D = 1. This grid is coarse enough for the test
# suite; docs/overset.md lists what finer grids give. Blockage (box 12 D wide) and the outflow
# distance (13.5 D) change C_D by a few percent.

case:
  name: sphere_re100
  type: flow
  description: Steady flow past a sphere at Re = 100, overset O-grid on a Cartesian box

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
