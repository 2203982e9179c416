# Simeon's flexible slider-crank: rigid crank 0.15 m turning at 150 rad/s from the dead centre, rod
# 0.3 m of 8 x 8 mm steel (E = 2e11 Pa, rho = 7870 kg/m^3: rod mass 0.151104 kg), slider 0.075552 kg
# (half the rod), the rod undeformed at t = 0. Finite-element rod: 8 elements, mid-span at station 5
# of 9. Three crank turns, 720 steps per turn. docs/model.md compares the rod's mid-span deflection
# with lumped_fd (input/slider_crank_simeon.yaml).
schema: 1
mechanism:
  type: slider_crank
  offset: 0.0
  branch: right
  material: {E: 2.0e11, density: 7870}
  section: {rectangle: {width: 0.008, height: 0.008}}
  links:
    crank: {length: 0.15, rigid: true}
    rod:   {length: 0.3, elements: 8}
  slider: {mass: 0.075552}
  drive: {law: constant_speed, theta0_deg: 0, omega: 150}
model: {element: hermite_fe, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 0.12566370614359174, steps: 2160}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
