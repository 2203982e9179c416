# expect: --jobs: '-1' is not a whole number (decimal digits) from 0 to 4096 (see
# where: none
# exit: 2
# command: sweep
# args: --speed 100:200:50 --jobs -1 -o {tmp}/out
# Whole numbers on the command line are decimal; CLI11's own check printed a range of 300 digits.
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
time: {end: 0.12566370614359174, steps: 2160}
