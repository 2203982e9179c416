# The seed four-bar (input/vesal_fourbar.yaml) with finite-element links coupled through their
# hinges: the classical KED model beside the seed's. Solid 8 mm steel rods: the seed's I = 2e-10 m^4
# with the area pi d^2/4 = 5.03e-5 m^2 (the seed gives masses, not areas; they agree with it to 0.3 %).
# docs/model.md ("Finite-element links") compares it with the lumped_fd scene.
schema: 1
mechanism:
  type: four_bar
  ground_length: 0.7
  branch: open
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, area: 5.0265e-5, fibre_distance: 0.004}
  links:
    crank:   {length: 0.3, mass: 0.118, elements: 4}
    coupler: {length: 0.8, mass: 0.314, elements: 8}
    rocker:  {length: 0.6, mass: 0.235, elements: 6}
  drive: {theta0_deg: 30, omega0: 0.1, alpha: 0.85}
model: {element: hermite_fe, mass: consistent, crank_root: pinned, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 3.0, steps: 3000}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
