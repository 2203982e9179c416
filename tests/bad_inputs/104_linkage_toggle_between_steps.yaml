# expect: the linkage passes a toggle position (the loop through joints O1, A, B, O2 is singular) and would change its assembly branch at crank angle 180 deg
# where: none
# exit: 1
# The parallelogram four-bar of 92 drawn as a linkage: its change point at crank angle 180 deg falls
# between the computed instants (9 steps of 40 deg from 10 deg: 170, 210); the linkage's continuation
# between them sees the constraint Jacobian's determinant change sign.
schema: 1
mechanism:
  type: linkage
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, fibre_distance: 0.004}
  points:
    O1: [0.0, 0.0]
    O2: [0.8, 0.0]
    A:  [0.29544232590366243, 0.05209445330007912]
    B:  [1.0954423259036624, 0.05209445330007912]
  links:
    crank:   {points: [O1, A], length: 0.3, mass: 0.118, mass_points: 5}
    coupler: {points: [A, B], length: 0.8, mass: 0.314, mass_points: 13}
    rocker:  {points: [O2, B], length: 0.3, mass: 0.235, mass_points: 10}
  joints:
    O1: {type: revolute, links: [ground, crank]}
    A:  {type: revolute, links: [crank, coupler]}
    B:  {type: revolute, links: [coupler, rocker]}
    O2: {type: revolute, links: [ground, rocker]}
  driven_joint: O1
  drive: {law: constant_speed, theta0_deg: 10, omega: 0.6981317007977318}
model: {form: load, coriolis: false, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 9.0, steps: 9}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
