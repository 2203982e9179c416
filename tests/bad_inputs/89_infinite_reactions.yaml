# expect: the rigid-body loads (drive torque
# where: none
# command: run
# args: --out {tmp}/out
# exit: 1
schema: 1
mechanism:
  type: slider_crank
  offset: 0.0
  branch: right
  material: {E: 2.0e11, density: 7870}
  section: {circle: {diameter: 0.006}}
  links:
    crank: {length: 0.15, rigid: true, mass: 1.7e308}
    rod:   {length: 0.3, mass_points: 21}
  slider: {mass: 0.033377851148064755}
  drive: {law: constant_speed, theta0_deg: 0, omega: 150}
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 0.12566370614359174, steps: 2160}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
