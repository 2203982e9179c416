# expect: rk4 is stable only for omega dt <= 2.828: the cycle's step T / 16 at omega = 150 rad/s, 0.00261799 s, exceeds its stable step 1.8136e-05 s
# where: file-only
# exit: 2
# command: steady
# args: --steps-per-rev 16 -o {tmp}/out
# rk4 at 16 steps per revolution grows by |R(omega dt)| ~ 1e5 a step: the balancing of the
# one-revolution map looped for ever on its overflowing norms, deaf to SIGTERM.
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
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 0.12566370614359174, steps: 2160}
integrator: {type: rk4}
