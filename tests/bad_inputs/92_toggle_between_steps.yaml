# expect: (found between the computed instants t = 3 s and 5 s)
# where: none
# exit: 1
# A change-point (parallelogram) four-bar: all four links collinear at crank angle 180 deg, which
# falls between the computed instants (9 steps of 40 deg from 10 deg: 170, 210).
schema: 1
mechanism:
  type: four_bar
  ground_length: 0.8
  branch: open
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, fibre_distance: 0.004}
  links:
    crank:   {length: 0.3, mass: 0.118, mass_points: 5}
    coupler: {length: 0.8, mass: 0.314, mass_points: 13}
    rocker:  {length: 0.3, mass: 0.235, mass_points: 10}
  drive: {law: constant_speed, theta0_deg: 10, omega: 0.6981317007977318}
model: {form: load, coriolis: false, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 9.0, steps: 9}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
