# expect: central_difference is stable only for omega dt <= 2: the cycle's step T / 1080 at omega = 100 rad/s
# where: file-only
# exit: 2
# command: sweep
# args: --speed 100:200:50 --jobs 1 -o {tmp}/out
# The sweep of 108: its sweep.csv had rho 0, "resonant" and 1e295 at every speed, exit 0.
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
integrator: {type: central_difference}
