# Stokes' first problem on the fruit-fly wing's own grid: the shipped wing block (Maeda's planform, the
# 0.02 L_w elliptic section, 33 x 35 x 13 points, first spacing 0.005 c_m: paper Table 1) held in a stream
# along its span that starts at t = 0. The axial velocity of an infinitely long cylinder of any section obeys
# the heat equation in the section's plane, so the exact viscous force per unit span is a 2-D diffusion
# problem; scripts/stokes_wing_reference.py solves it for this section (elliptic coordinates, strip sum over
# the span; the root and tip caps left out) at every span station: F = 2.7007, 1.9230, 1.2313, 0.8828,
# 0.6364 rho U^2 c_m^2 at t = 0.01, 0.02, 0.05, 0.1, 0.2 c_m / U (to 1 - F / (mu U P / sqrt(pi nu t)) the
# edges add 2-8%). What it checks: the wall shear that the wing's lift and drag carry, on the fly's grid.
# Non-dimensional: c_m = 1, U = 1, Re = U c_m / nu = 155 (the revolving wing's).
#
#   freeflight cases/validation/stokes_wing.yaml                        # t = 0 to 0.2, ~2 min on 1 core
#   then the viscous force is Fy - Fpy of forces.csv (block 1)
#
# docs/results.md ("Stokes' first problem on the wing") gives the measured numbers: 7.7% above the exact
# force at t = 0.05 with flow.viscous_volume: face (25% with the earlier point_mean), 2-3% of it from the
# one-sided wall gradient of the force sum, the rest the wall-normal resolution (25 points in k: half).

case:
  name: stokes_wing
  type: flow
  description: The shipped wing grid in a spanwise stream started at t = 0 (Stokes' first problem)

fluid:
  reynolds: 155

time:
  dt: 0.002
  end: 0.2

flow:
  initial_velocity: [0.0, 1.0, 0.0]   # the stream everywhere at t = 0+; the wall holds u = 0
  max_subiterations: 60               # 150 gives the same viscous force to 4 digits at t = 0.02 and 0.05 (3x the time)
  residual_drop: 1.0e-5
  divergence_tolerance: 1.0e-4
  lusgs_relaxation: 0.7
  wall_block_subiterations: 4
  anderson_depth: 15

grid:
  blocks:
    - name: box
      generator: cartesian
      dims: [41, 49, 41]
      cartesian:
        extent_min: [-6.0, -5.0, -6.0]
        extent_max: [6.0, 8.0, 6.0]
        uniform_min: [-2.0, -1.5, -1.5]
        uniform_max: [2.0, 4.5, 1.5]
        max_stretch_ratio: 1.2
      boundaries:
        imin: {type: slip}
        imax: {type: slip}
        jmin: {type: inlet, velocity: [0.0, 1.0, 0.0]}
        jmax: {type: outlet, pressure: 0.0}
        kmin: {type: slip}
        kmax: {type: slip}
    - name: wing                        # the wing in its own frame: x chordwise, y root to tip, z normal
      generator: wing
      dims: [33, 35, 13]
      wing: {side: right, thickness: 0.02, outer_distance: 1.0, wall_spacing: 0.005, length: 2.9875}  # R / c_m
      boundaries:
        imin: {type: periodic}
        imax: {type: periodic}
        jmin: {type: axis}
        jmax: {type: axis}
        kmin: {type: wall}
        kmax: {type: overset}
