# expect: time.steps: auto needs a fixed-step integrator: dopri5 chooses its own steps
# exit: 2
# command: run
# args: -o {tmp}/out
schema: 1
mechanism:
  type: four_bar
  ground_length: 0.7
  branch: open
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, fibre_distance: 0.004}
  links:
    crank:   {length: 0.3, mass: 0.118, mass_points: 5}
    coupler: {length: 0.8, mass: 0.314, mass_points: 13}
    rocker:  {length: 0.6, mass: 0.235, mass_points: 10}
  drive: {theta0_deg: 30, omega0: 0.1, alpha: 0.85}
model: {form: load, coriolis: false, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 3.0, steps: auto}
integrator: {type: dopri5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
