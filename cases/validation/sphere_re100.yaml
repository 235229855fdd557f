# Steady flow past a sphere at Re = U D / nu = 100 (method.md E.2): a body-fitted O-grid around the
# sphere (D = 1) to 3 D, so that the recirculation bubble and the near wake lie on it, overset on a
# Cartesian box 30 x 20 x 20 D whose uniform core holds the O-grid. Published: C_D = 1.09 (Johnson &
# Patel 1999; Clift, Grace & Weber's correlation 1.087), L_s / D = 0.87, separation about 127 deg from
# the front stagnation point.
#
#   freeflight cases/validation/sphere_re100.yaml          # forces in output/sphere_re100/forces.csv
#   mpirun -n 2 freeflight cases/validation/sphere_re100.yaml
#   scripts/plot_validation.py sphere output/sphere_re100  # C_D, L_s / D, separation, the wake line, PNG
#
# C_D = F_x / (1/2 rho U^2 pi D^2 / 4) with rho = U = D = 1. Measured (17 Dec 2026, docs/overset.md, the
# middle grid of a three-grid family): C_D = 1.1044 (+1.3% of 1.09), L_s / D = 0.848, separation 127.5 deg;
# 766 iterations, 47 s on 2 ranks (the box in 2 tiles, the sphere grid in 3 along its polar angle), about
# 90 s on one core; the same bits at any rank count.
# sphere_re100_coarse.yaml is the 128k-point grid for demonstrations (C_D +3.9%).

case:
  name: sphere_re100
  type: flow
  description: Steady flow past a sphere at Re = 100, overset O-grid to 3 D on a 30 x 20 x 20 D box

fluid:
  reynolds: 100

time:
  mode: steady

flow:
  beta: 5.0
  cfl_tau: 1000.0                       # steady: 766 iterations to 1e-4 against 918 at 20, the same C_D, L_s, angle
  steady_max_iterations: 3000
  steady_tolerance: 1.0e-4              # C_D and L_s / D as at 1e-5 to the digits above
  initial_velocity: [1.0, 0.0, 0.0]
  mass_correction_rule: receiver_flux   # one converged state (the residual rule's depends on the path by 3% here)
  wall_normal_lines: true               # the sphere grid's radial lines solved whole: half the iterations

grid:
  blocks:
    - name: box
      generator: cartesian
      dims: [61, 51, 51]
      cartesian:                        # inlet 10 D upstream, outlet 20 D downstream, slip sides 10 D away
        extent_min: [-10.0, -10.0, -10.0]
        extent_max: [20.0, 10.0, 10.0]
        uniform_min: [-3.3, -3.3, -3.3]   # core cells about 0.22 D round the sphere grid's outer face
        uniform_max: [4.0, 3.3, 3.3]
        max_stretch_ratio: 1.2
      boundaries:
        imin: {type: inlet, velocity: [1.0, 0.0, 0.0]}
        imax: {type: outlet, pressure: 0.0}
        jmin: {type: slip}
        jmax: {type: slip}
        kmin: {type: slip}
        kmax: {type: slip}
    - name: sphere
      generator: sphere
      dims: [81, 49, 71]                # 4.5 deg cells round the axis, 3.75 along it; 71 radial points to 3 D
      sphere: {radius: 0.5, outer_radius: 3.0, wall_spacing: 0.007}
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
