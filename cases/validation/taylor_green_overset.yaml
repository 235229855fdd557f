# The 2-D Taylor-Green vortex of taylor_green.yaml computed on two overset blocks: the periodic
# background box and a finer square patch (half the spacing) over its middle, whose outer two layers
# take their values from the background while the background is blanked under the patch and
# interpolated from it in a band around the hole (docs/overset.md). The exact solution is the same:
# u = sin x cos y F, v = -cos x sin y F, F = exp(-2 nu t).
#
#   freeflight cases/validation/taylor_green_overset.yaml
#   freeflight cases/validation/taylor_green_overset.yaml --set grid.blocks[1].motion.angular_velocity=[0,0,0.5]
#                                      # the patch turning about its centre: the connectivity is rebuilt every step
#   scripts/plot_validation.py taylor_green_line output/taylor_green_overset   # the line against the exact u, v
#
# Lines through the patch: output/taylor_green_overset/lines/diagonal.csv (and x_axis.csv).

case:
  name: taylor_green_overset
  type: flow
  description: 2-D Taylor-Green vortex on a periodic box with an overset patch

fluid:
  reynolds: 20                  # nu = 0.05

time:
  dt: 0.05
  end: 1.0

flow:
  beta: 10.0
  cfl_tau: 1000.0
  max_subiterations: 200
  residual_drop: 1.0e-5
  divergence_tolerance: 1.0e-6
  initial_condition: taylor_green

grid:
  blocks:
    - name: box
      generator: cartesian
      dims: [33, 33, 3]
      cartesian:
        extent_min: [0.0, 0.0, 0.0]
        extent_max: [6.283185307179586, 6.283185307179586, 0.39269908169872414]
      boundaries:
        imin: {type: periodic}
        imax: {type: periodic}
        jmin: {type: periodic}
        jmax: {type: periodic}
        kmin: {type: periodic}
        kmax: {type: periodic}
    - name: patch
      generator: cartesian
      dims: [25, 25, 3]
      cartesian:                # spacing 0.0958, points off the background's
        extent_min: [2.0, 2.0, 0.0]
        extent_max: [4.3, 4.3, 0.39269908169872414]
      boundaries:
        imin: {type: overset}
        imax: {type: overset}
        jmin: {type: overset}
        jmax: {type: overset}
        kmin: {type: periodic}
        kmax: {type: periodic}
      motion:
        center: [3.15, 3.15, 0.0]
        angular_velocity: [0.0, 0.0, 0.0]

output:
  progress_interval_s: 5
  lines:
    - {name: diagonal, start: [1.0, 1.2, 0.1], end: [5.3, 5.0, 0.1], points: 87}
    - {name: x_axis, start: [0.3, 3.0, 0.1], end: [6.0, 3.0, 0.1], points: 115}
