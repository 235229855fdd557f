# Lid-driven cavity (Ghia, Ghia & Shin 1982): the unit square, lid u = 1 at y = 1, no-slip walls.
# 2-D flow in a block periodic in z and three points thick (two distinct planes). Non-dimensional:
# lid speed, side length and density 1, nu = 1/Re. Steady: pseudo-time iterations only.
#
#   freeflight cases/validation/cavity.yaml                           # Re = 100 on 65 x 65
#   freeflight cases/validation/cavity.yaml --set fluid.reynolds=1000 # another Reynolds number
#   scripts/plot_cavity.py output/cavity                              # centre lines against Ghia, PNG
#
# The centre-line profiles are written to output/cavity/lines/{u_vertical,v_horizontal}.csv.

case:
  name: cavity
  type: flow
  description: Lid-driven cavity, steady, compared with Ghia et al. 1982

fluid:
  reynolds: 100                 # U_lid L / nu

time:
  mode: steady

flow:
  beta: 10.0                    # artificial compressibility
  cfl_tau: 1000.0               # LU-SGS pseudo-time CFL
  steady_max_iterations: 8000
  steady_tolerance: 2.0e-4      # relative drop of the residual L2 norm

grid:
  blocks:
    - name: cavity
      generator: cartesian
      dims: [65, 65, 3]
      cartesian:
        extent_min: [0.0, 0.0, 0.0]
        extent_max: [1.0, 1.0, 0.03125]   # z: two cells of 1/64, periodic (plane 3 repeats plane 1)
      boundaries:
        imin: {type: wall}
        imax: {type: wall}
        jmin: {type: wall}
        jmax: {type: wall, velocity: [1.0, 0.0, 0.0]}   # the lid
        kmin: {type: periodic}
        kmax: {type: periodic}

output:
  progress_interval_s: 5
  lines:
    - {name: u_vertical, start: [0.5, 0.0, 0.0], end: [0.5, 1.0, 0.0], points: 129}
    - {name: v_horizontal, start: [0.0, 0.5, 0.0], end: [1.0, 0.5, 0.0], points: 129}
