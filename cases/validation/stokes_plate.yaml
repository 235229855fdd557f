# Stokes' second problem (method.md E.3): a plate at y = 0 oscillating in its own plane with
# u = cos(omega t); the exact periodic state is u(y, t) = exp(-y/delta) cos(omega t - y/delta),
# delta = sqrt(2 nu / omega). Non-dimensional: plate speed 1, omega = 1, nu = 1/Re = 0.01, so
# delta = 0.1414; the domain is 25 delta high with a slip (no-stress) top. 1-D flow in a block periodic
# in x and z (three points thick) and clustered towards the plate.
#
#   freeflight cases/validation/stokes_plate.yaml                 # 6 periods, 200 steps per period
#   scripts/plot_validation.py stokes output/stokes_plate         # amplitude and phase at three depths
#
# The probes at y = delta/2, delta and 2 delta are sampled every step into output/stokes_plate/probes.csv;
# the line `profile` holds u(y) at the end.

case:
  name: stokes_plate
  type: flow
  description: Stokes' oscillating plate, amplitude and phase against the exact solution

fluid:
  reynolds: 100                 # nu = 0.01

time:
  dt: 0.031415926535897934      # 2 pi / 200
  end: 37.69911184307752        # 6 periods

flow:
  beta: 10.0
  cfl_tau: 1000.0
  max_subiterations: 30
  residual_drop: 1.0e-5
  divergence_tolerance: 1.0e-6

grid:
  blocks:
    - name: plate
      generator: cartesian
      dims: [3, 81, 3]
      cartesian:
        extent_min: [0.0, 0.0, 0.0]
        extent_max: [0.1, 3.5355339059327378, 0.1]   # y: 25 delta
        wall_clustering: [0.0, 3.0, 0.0]
      boundaries:
        imin: {type: periodic}
        imax: {type: periodic}
        jmin: {type: wall, velocity: [1.0, 0.0, 0.0], angular_frequency: 1.0}   # the plate
        jmax: {type: slip}
        kmin: {type: periodic}
        kmax: {type: periodic}

output:
  progress_interval_s: 10
  sample_every_steps: 1
  probes:
    - {name: half_delta, point: [0.0, 0.07071067811865475, 0.0]}
    - {name: delta, point: [0.0, 0.1414213562373095, 0.0]}
    - {name: two_delta, point: [0.0, 0.282842712474619, 0.0]}
  lines:
    - {name: profile, start: [0.0, 0.0, 0.0], end: [0.0, 1.0, 0.0], points: 101}
