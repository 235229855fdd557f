# Free fall of the fruit fly's mass under gravity from rest, with an initial horizontal velocity:
# X(t) = X0 + V0 t + g t^2 / 2, which RK4 integrates exactly (method.md B.3, RB-4).
#   freeflight cases/verification/free_fall.yaml
# writes output/free_fall/timeseries.csv; compare Z with Z0 - 9.80665 t^2 / 2.

case:
  name: free_fall
  type: rigid_body
  description: Ballistic flight of a 0.96 mg body from rest at 2 cm height with 0.1 m/s forward speed

flier:
  mass: 0.96e-6                  # kg (the paper's fruit fly)
  inertia: [7.08e-14, 1.12e-12, 1.10e-12]   # kg m^2
  gravity: 9.80665               # m/s^2

dynamics:
  aerodynamics: none
  substeps: 4
  initial:
    position: [0.0, 0.0, 0.02]   # m
    velocity: [0.1, 0.0, 0.0]    # m/s
    pitch_deg: 45.0

time:
  dt: 1.0e-4                     # s
  end: 0.05                      # s
