# expect: modal_exponential cannot integrate the steady state's shooting revolutions
# exit: 2
# command: steady
# args: -o {tmp}/out
# It exited 3 (an output that could not be written) with the scheme's internal message.
schema: 1
mechanism:
  type: slider_crank
  offset: 0.0
  branch: right
  material: {E: 2.0e11, density: 7870}
  section: {circle: {diameter: 0.006}}
  links:
    crank: {length: 0.15, rigid: true}
    rod:   {length: 0.3, mass_points: 21}
  slider: {mass: 0.033377851148064755}
  drive: {law: constant_speed, theta0_deg: 0, omega: 150}
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 5.0, rayleigh_stiffness: 0.0}
time: {end: 0.12566370614359174, steps: 2160}
integrator: {type: modal_exponential}
