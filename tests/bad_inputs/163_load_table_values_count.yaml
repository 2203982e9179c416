# expect: 3 values for 4 angles
# A table has one value per angle.
schema: 1
mechanism:
  type: slider_crank
  offset: 0.0
  branch: right
  material: {E: 2.0e11, density: 7870}
  section: {circle: {diameter: 0.008}}
  links:
    crank: {length: 0.05, rigid: true}
    rod:   {length: 0.2, mass_points: 15}
  slider: {mass: 1.2}
  drive: {law: constant_speed, theta0_deg: 0, omega: 60}
  loads:
    press:
      at: slider
      force: [{angle_deg: [0, 300, 330, 355], values: [0, 0, -1500]}, 0]
  springs:
    return:
      between: [slider, {ground: [-0.1, 0.0]}]
      stiffness: 2000
      free_length: 0.3
      preload: 50
      damping: 5
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 20.0, rayleigh_stiffness: 0.0}
time: {end: 0.20943951023931953, steps: 720}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
