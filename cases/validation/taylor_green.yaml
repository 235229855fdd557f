# The 2-D Taylor-Green vortex in the periodic box [0, 2 pi]^2 (method.md E.3): u = sin x cos y F(t),
# v = -cos x sin y F(t), F = exp(-2 nu t), so the kinetic energy decays as exp(-4 nu t). Non-dimensional:
# velocity amplitude 1, unit length, nu = 1/Re. The block is three points thick in z and periodic there.
#
#   freeflight cases/validation/taylor_green.yaml                 # 33 x 33, dt = 0.05, to t = 1
#   scripts/plot_validation.py taylor_green output/taylor_green   # decay against exp(-4 nu t), PNG
#
# The decay history is output/taylor_green/flow_history.csv (column kinetic_energy).

case:
  name: taylor_green
  type: flow
  description: 2-D Taylor-Green vortex, energy decay against exp(-4 nu t)

fluid:
  reynolds: 20                  # nu = 0.05

time:
  dt: 0.05
  end: 1.0

flow:
  beta: 10.0
  cfl_tau: 1000.0
  max_subiterations: 200
  residual_drop: 1.0e-5         # sub-iterations converged far below the time error
  divergence_tolerance: 1.0e-6
  initial_condition: taylor_green

grid:
  blocks:
    - name: box
      generator: cartesian
      dims: [33, 33, 3]
      cartesian:
        extent_min: [0.0, 0.0, 0.0]
        extent_max: [6.283185307179586, 6.283185307179586, 0.39269908169872414]   # z: two cells of 2 pi/32
      boundaries:
        imin: {type: periodic}
        imax: {type: periodic}
        jmin: {type: periodic}
        jmax: {type: periodic}
        kmin: {type: periodic}
        kmax: {type: periodic}

output:
  progress_interval_s: 5
  probes:
    - {name: quarter, point: [1.5707963267948966, 0.0, 0.0]}   # u = exp(-2 nu t) here
