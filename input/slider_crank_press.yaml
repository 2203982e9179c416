# A slider-crank press: rigid crank 0.05 m turning at a constant 60 rad/s, flexible steel rod
# 0.2 m (d = 8 mm), ram (the slider) 1.2 kg. The process force acts on the ram against its outward
# stroke over the last 60 deg before the outer dead centre (crank angle 0): 0 up to 300 deg, rising
# to -1500 N at 330 deg, held to 355 deg and released by 360 deg (the table repeats every turn). A
# return spring-damper pulls the ram towards the frame at x = -0.1 m: 2000 N/m, 50 N of tension at
# its free length 0.3 m, 5 N s/m. loads.csv holds the drive torque with its parts (inertia, process
# load, spring), the press force, the spring's length and tension, and its potential energy.
# Two crank turns (4 pi / 60 s), 720 steps a turn (the rod's first mode, 2495 rad/s, takes 10 steps a
# period); light mass damping so that the steady state settles.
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
      force: [{angle_deg: [0, 300, 330, 355], values: [0, 0, -1500, -1500]}, 0]
  springs:
    return:
      between: [slider, {ground: [-0.1, 0.0]}]
      stiffness: 2000
      free_length: 0.3
      preload: 50
      damping: 5
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 20.0, rayleigh_stiffness: 0.0}
time: {end: 0.20943951023931953, steps: 1440}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
