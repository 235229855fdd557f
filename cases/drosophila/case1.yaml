# Fruit fly (Drosophila melanogaster) hovering, free flight Case 1 of the paper (Maeda, Gao,
# Nishihashi & Liu): the kinematic parameters of the tethered phase are kept for all 12 cycles, so the
# released flier drifts (the paper: about 0.5 c_m in x and z by t/T = 10).
#
# The paper's workflow: run tethered.yaml (cycles 1-5), then restart this case from its t/T = 5
# snapshot so Case 1 and Case 2 start from the same flow:
#   freeflight cases/drosophila/tethered.yaml
#   freeflight cases/drosophila/case1.yaml --restart output/drosophila_tethered/<t/T = 5 snapshot>
# Run from scratch, the case does both phases itself. The grid, flier and kinematics base set are
# those of tethered.yaml (a restart refuses a different grid).
#
# Values are the paper's Tables 1-3 (Maeda et al. 2012; docs/frames.md gives the conventions). SI units except the grid,
# whose lengths are in mean chords c_m. Every key is documented in docs/case-reference.md.

case:
  name: drosophila_case1
  type: flier
  description: Drosophila hover, free flight Case 1 (Table 3), released at t/T = 5

fluid:                          # air
  density: 1.225                # kg/m^3
  kinematic_viscosity: 1.5e-5   # m^2/s

flier:                          # paper Table 2 (c_m, R, f, M from Hedrick et al. 2009)
  mean_chord: 0.80e-3           # m, the reference length
  wing_length: 2.39e-3          # m, R in u_ref = 2 Phi R f
  mass: 0.96e-6                 # kg, whole flier
  inertia: [7.08e-14, 1.12e-12, 1.10e-12]   # kg m^2, about x' (roll), y' (pitch), z' (yaw)
  gravity: 9.80665              # m/s^2
  # Right hinge relative to the body's reference point (the point its shape is drawn about), body axes (x' forward,
  # y' left, z' up): FLUSI's Maeda comparison (-0.07, -0.215, 0.115) wing lengths of 2.47 mm. Not confirmed as Maeda's.
  hinge: [-1.729e-4, -5.3105e-4, 2.8405e-4]  # m
  # The body's own CM: its volume centroid (uniform density, the paper), 0.816 c_m behind and 0.053 c_m below the
  # reference point (scripts/flier_inertia.py); about it the paper's kinematics are pitch-balanced (docs/results.md).
  body_cm: [-6.530e-4, 0.0, -4.25e-5]  # m
  # The wings' mass, for the body oscillation of the free phases (paper eqs. 18-20): light, as a fly's. The grid's
  # 0.06 c_m thick wings at the body's density would be 15.5% of M and roll about x' with 4.7e-13 kg m^2, 6.6x the
  # paper's whole J_x' (7.08e-14; the body alone gives 8.1e-14: scripts/flier_inertia.py). 2 m_w / M = 0.5% taken:
  # oscillating, it costs 0.6% of the lift, 1% would cost 1.2% (the quasi-steady model; docs/results.md, "The set-up").
  wing_mass: 2.4e-9             # kg, one wing
  tethered_body: fixed          # the paper: the body fixed in space until the release at t/T = 5

kinematics:
  frequency: 218.0              # Hz
  waveform: fourier
  fourier:                      # Maeda's hover set (digitised from Fry et al. 2005), radians
    positional: {a: [0.22700, 1.24020, 0.03610, -0.00360], b: [0.0, 0.08880, -0.07000, 0.01250]}
    elevation:  {a: [0.16125, 0.06750, 0.14500, 0.00540], b: [0.0, 0.03670, 0.06840, -0.03390]}
    feathering: {a: [-0.00864, -0.04890, -0.02056, 0.19649], b: [0.0, -1.17586, -0.01216, -0.17590]}
  phase_shift_cycles: 0.0       # this set already begins each cycle at the end of the upstroke (the
                                # positional maximum, t/T = 0.999): the paper's 0.1-cycle shift is built in
  blend_cycles: 0.2             # the tanh transition to new parameters takes the first 0.2 T of a cycle
  schedule:                     # degrees: Case 1 keeps the tethered parameters (paper Table 3), here the CFD trim of
                                # tethered.yaml (the paper's row 132.5, 8.0, 50.0 carries 0.66 W on these grids)
    - {cycles: [1, 12], amplitude: 163.31, mean_positional: 8.61, aspa: 49.16}

time:
  steps_per_cycle: 400

flow:                           # the sub-iterations (docs/method.md, "The fly's step", "Anderson acceleration")
  max_subiterations: 45         # a step ends at residual_drop 1e-3 and max |div u| <= 1e-3 u_ref/c_m: a median of
  divergence_tolerance: 1.0e-3  # 28.5 sub-iterations over 40 steps at two phases; F within 0.3% of a 100x tighter run
  anderson_depth: 15            # each sub-iteration mixed from the last 15 (the near field's pressure level
  wall_block_subiterations: 4   # crosses the blocks' interfaces slowly); the wall blocks sweep 4 times each
  lusgs_relaxation: 0.7         # the sweeps' radii x 0.7 (2.1% at 50 sub-iterations with 1.0, 1.1% with 0.7)
  tile_points: 8500             # every block in tiles (the background in 27): the tiles away from the wings and body
  far_tiles_every: 2            # sweep every 2nd sub-iteration (every 8th spoils the mixing: 31.5 with every 4th)

dynamics:
  aerodynamics: cfd
  substeps: 10                  # RK4 sub-steps per flow step
  initial:
    position: [-3.872e-4, 0.0, -5.276e-4]  # m: the CM (flier.body_cm turned by the pitch), so that the body's reference
                                # point sits at the global origin, 40 c_m above the background's lower face
    pitch_deg: 50.0             # body angle (paper): with the ASPA of 49.16 deg the stroke plane tilts 0.84 deg

phases:                         # tethered until t/T = 5, then released (the paper's workflow)
  - {name: tethered, mode: tethered, until_cycle: 5}
  - {name: free, mode: free, until_cycle: 12}

grid:                           # paper Table 1; lengths in c_m
  blocks:
    - name: background
      generator: cartesian
      dims: [61, 69, 53]
      cartesian:                # a cube of side 60 c_m, origin centred in x, y and 40 c_m above the bottom
        extent_min: [-30.0, -30.0, -40.0]
        extent_max: [30.0, 30.0, 20.0]
        uniform_min: [-4.0, -5.0, -4.0]   # the flier's blocks stay inside this uniform core
        uniform_max: [4.0, 5.0, 4.0]
        max_stretch_ratio: 1.2
      boundaries:               # zero-gradient velocity at the outer boundary (paper)
        imin: {type: farfield}
        imax: {type: farfield}
        jmin: {type: farfield}
        jmax: {type: farfield}
        kmin: {type: farfield}
        kmax: {type: farfield}
    - name: body
      generator: body
      dims: [33, 33, 9]
      attached_to: body
      body: {shape: maeda, outer_distance: 1.0, wall_spacing: 0.01}
      boundaries:
        imin: {type: periodic}
        imax: {type: periodic}
        jmin: {type: axis}
        jmax: {type: axis}
        kmin: {type: wall}
        kmax: {type: overset}
    - name: right_wing
      generator: wing
      dims: [33, 35, 13]
      attached_to: right_wing
      wing: {side: right, thickness: 0.02, outer_distance: 1.0, wall_spacing: 0.005}
      boundaries:
        imin: {type: periodic}
        imax: {type: periodic}
        jmin: {type: axis}
        jmax: {type: axis}
        kmin: {type: wall}
        kmax: {type: overset}
    - name: left_wing
      generator: wing
      dims: [33, 35, 13]
      attached_to: left_wing
      wing: {side: left, thickness: 0.02, outer_distance: 1.0, wall_spacing: 0.005}
      boundaries:
        imin: {type: periodic}
        imax: {type: periodic}
        jmin: {type: axis}
        jmax: {type: axis}
        kmin: {type: wall}
        kmax: {type: overset}

output:
  snapshots: {every_cycles: 1, keep: 3}
