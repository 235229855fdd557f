# A sphere settling under gravity in a closed box of silicone oil: experiment E4 of ten Cate, Nieuwstad,
# Derksen & Van den Akker (2002, Phys. Fluids 14, 4012): sphere D = 15 mm, rho_s = 1120 kg/m^3, fluid
# rho = 960 kg/m^3 and mu = 0.058 Pa s (nu = 6.0417e-5 m^2/s), container 100 x 100 x 160 mm with the
# sphere's bottom released from rest 120 mm above the floor. The measured velocity levels off at 0.1230 m/s
# (tests/validation/data/ten_cate2002_e4_velocity.csv; the paper's u_inf = 0.128 m/s, Re = 31.9, is the
# terminal velocity in an unbounded fluid); the sphere then slows as it nears the floor.
#
#   freeflight cases/validation/settling_sphere.yaml       # timeseries.csv: z, v_z of the sphere's CM
#   scripts/plot_validation.py settling output/settling_sphere
#
# The flow's units: D, u_ref = sqrt((rho_s/rho - 1) g D) = 0.157 m/s, rho. The grid is in D; the
# sphere's O-grid is built about the origin and placed at dynamics.initial.position (SI) at the start.
# The fluid's force on the sphere plus the buoyancy rho V g drive the rigid body (docs/overset.md,
# "A free solid"). The run ends (with a warning) when the O-grid, 1.5 D in radius, would reach the
# floor: at t = 1.05 s, the sphere 1 D above it. Measured on this grid: 0.1196 m/s at most (-2.8% of the
# measured 0.1230; docs/overset.md, "A free solid"), 9 minutes on one core of a shared machine.

case:
  name: settling_sphere
  type: solid
  description: Sphere settling in a closed box (ten Cate et al. 2002, E4)

fluid:
  density: 960.0                  # kg/m^3
  kinematic_viscosity: 6.0417e-5  # m^2/s (mu = 0.058 Pa s)

solid:
  shape: sphere
  diameter: 0.015                 # m: the reference length D
  density: 1120.0                 # kg/m^3
  gravity: 9.81                   # m/s^2

time:
  dt: 0.004                       # s = 0.0418 t_ref; the sphere moves about 0.033 D a step at 0.123 m/s
  end: 1.2                        # s (the O-grid reaches the floor first)

flow:
  max_subiterations: 40
  wall_block_subiterations: 3
  lusgs_relaxation: 0.7
  divergence_tolerance: 1.0e-3

dynamics:
  aerodynamics: cfd
  substeps: 10
  initial:
    position: [0.0, 0.0, 0.1275]  # m: the centre, the sphere's bottom 120 mm above the floor

grid:
  blocks:
    - name: container             # 100 x 100 x 160 mm = 6.667 x 6.667 x 10.667 D, no-slip walls
      generator: cartesian
      dims: [49, 49, 77]
      cartesian:
        extent_min: [-3.3333333, -3.3333333, 0.0]
        extent_max: [3.3333333, 3.3333333, 10.6666667]
      boundaries:
        imin: {type: wall}
        imax: {type: wall}
        jmin: {type: wall}
        jmax: {type: wall}
        kmin: {type: wall}
        kmax: {type: wall}
    - name: sphere
      generator: sphere
      attached_to: body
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
  progress_interval_s: 30
  snapshots: {every_steps: 50, keep: 4}
