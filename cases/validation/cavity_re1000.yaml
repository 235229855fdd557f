# Lid-driven cavity at Re = 1000 (Ghia, Ghia & Shin 1982) on a 97 x 97 grid clustered towards the
# walls (tanh, factor 2): the unit square, lid u = 1 at y = 1, no-slip walls.
# 2-D flow in a block periodic in z and three points thick (two distinct planes). Non-dimensional:
# lid speed, side length and density 1, nu = 1/Re. Steady: pseudo-time iterations only.
#
#   freeflight cases/validation/cavity_re1000.yaml
#   scripts/plot_cavity.py output/cavity_re1000 --re 1000
#
# The centre-line profiles are written to output/cavity_re1000/lines/{u_vertical,v_horizontal}.csv.

case:
  name: cavity_re1000
  type: flow
  description: Lid-driven cavity at Re = 1000, steady, compared with Ghia et al. 1982

fluid:
  reynolds: 1000                # U_lid L / nu

time:
  mode: steady

flow:
  beta: 10.0                    # artificial compressibility
  cfl_tau: 1000.0               # LU-SGS pseudo-time CFL
  steady_max_iterations: 40000
  steady_tolerance: 1.0e-4      # relative drop of the residual L2 norm

grid:
  blocks:
    - name: cavity
      generator: cartesian
      dims: [97, 97, 3]
      cartesian:
        extent_min: [0.0, 0.0, 0.0]
        extent_max: [1.0, 1.0, 0.02]      # z: two cells of 0.01, periodic (plane 3 repeats plane 1)
        wall_clustering: [2.0, 2.0, 0.0]  # finer next to the walls: 0.0054 there, 0.0135 mid-cavity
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
