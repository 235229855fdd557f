# Torque-free rigid body: the intermediate-axis (Dzhanibekov) flip of method.md B.3, RB-1.
# No gravity, no aerodynamic force. With principal moments I1 < I2 < I3 and a spin mostly about the
# intermediate axis y', the spin flips sign periodically; energy and the global angular momentum stay
# constant. Every value below can be changed from the command line, e.g.
#   freeflight cases/verification/rigid_body_torque_free.yaml --set 'flier.inertia=[1, 2, 3]' \
#       --set 'dynamics.initial.angular_velocity=[0.1, 1.0, 0.0]' --set time.dt=0.005 --set time.end=200 \
#       --set dynamics.substeps=1 --set dynamics.initial.pitch_deg=10
# and the result is in output/rigid_body_torque_free/timeseries.csv (Wy changes sign every half period).

case:
  name: rigid_body_torque_free
  type: rigid_body
  description: Torque-free asymmetric body, intermediate-axis flip (non-dimensional values in SI slots)

flier:
  mass: 1.0                      # kg
  inertia: [1.0, 2.0, 3.0]       # kg m^2, principal moments about x', y', z'
  gravity: 0.0                   # m/s^2: no gravity

dynamics:
  aerodynamics: none             # no fluid, no force, no torque
  substeps: 1                    # RK4 sub-steps per time step
  initial:
    angular_velocity: [0.1, 1.0, 0.0]   # rad/s, body axes: mostly about the intermediate axis
    yaw_deg: 0.0
    pitch_deg: 0.0
    roll_deg: 0.0

time:
  dt: 0.01                       # s
  end: 100.0                     # s: about four flip periods

output:
  timeseries_every_steps: 10
